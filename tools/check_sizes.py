#!/usr/bin/env python3
"""Fails when a source file outside tests/ is over 800 lines or one of its
functions is over 80 lines, unless docs/architecture.md names it in its
section "Longer than the rule" (a line `- path` or `- path: function`).

  tools/check_sizes.py [--list N]   check; --list N also prints the N longest functions

Functions are found by their braces: a `{` that ends a signature (a `)`,
possibly followed by const, noexcept, override or an initialiser list) at
namespace or class scope opens one; its length counts the lines from the
signature to the closing brace.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
MAX_FILE, MAX_FUNCTION = 800, 80
FOLDERS = ["common", "platform", "scenarios", "models", "controller", "bridge", "disturbances", "sim",
           "render", "campaign", "app", "bench"]
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|else|do|return)\b")
SCOPE = re.compile(r"^\s*(namespace|struct|class|enum|union|extern)\b")


def strip(line):
    """a line without its comment and string literals"""
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])'", "''", line)
    return line.split("//", 1)[0]


def functions(path):
    """(name, first line, length) of every function defined in path"""
    lines = path.read_text(errors="replace").splitlines()
    out = []
    stack = []  # per open brace: (kind, start line, name)
    header = ""  # the text since the last ; { or }
    header_start = 0
    in_comment = False
    for n, raw in enumerate(lines, 1):
        line = raw
        if in_comment:
            if "*/" not in line:
                continue
            line = line.split("*/", 1)[1]
            in_comment = False
        if "/*" in line and "*/" not in line.split("/*", 1)[1]:
            line, in_comment = line.split("/*", 1)[0], True
        line = strip(line)
        if line.lstrip().startswith("#"):
            continue
        for ch in line:
            if ch == "{":
                in_function = any(k == "function" for k, _, _ in stack)
                h = header.strip()
                is_function = (not in_function and not SCOPE.match(h) and not CONTROL.match(h) and
                               re.search(r"\)\s*(const|noexcept|override|final|->[^{]*|:[^{]*)?\s*$", h) and
                               "=" not in h.split("(", 1)[0])
                name = re.findall(r"([A-Za-z_~][\w:~]*(?:operator\S+)?)\s*\(", h)
                stack.append(("function" if is_function else "block", header_start or n, name[0] if name else "?"))
                header, header_start = "", 0
            elif ch == "}":
                if stack:
                    kind, start, name = stack.pop()
                    if kind == "function":
                        out.append((name, start, n - start + 1))
                header, header_start = "", 0
            elif ch == ";":
                if not any(k == "function" for k, _, _ in stack):
                    header, header_start = "", 0
            else:
                if not header.strip() and not ch.isspace():
                    header_start = n
                header += ch
        header += " "
    return out


def exceptions():
    text = (ROOT / "docs" / "architecture.md").read_text()
    part = text.split("## Longer than the rule", 1)
    if len(part) < 2:
        return set()
    names = set()
    for line in part[1].splitlines():
        if line.startswith("## "):
            break
        m = re.match(r"-\s+`([^`]+)`(?::\s+`([^`]+)`)?", line)
        if m:
            names.add(m.group(1) if not m.group(2) else f"{m.group(1)}: {m.group(2)}")
    return names


def main():
    listing = int(sys.argv[sys.argv.index("--list") + 1]) if "--list" in sys.argv else 0
    allowed = exceptions()
    bad, every = [], []
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix not in (".h", ".cc"):
                continue
            rel = path.relative_to(ROOT).as_posix()
            count = len(path.read_text(errors="replace").splitlines())
            if count > MAX_FILE and rel not in allowed:
                bad.append(f"{rel}: {count} lines (at most {MAX_FILE})")
            for name, start, length in functions(path):
                every.append((length, f"{rel}:{start}: {name}"))
                if length > MAX_FUNCTION and f"{rel}: {name}" not in allowed:
                    bad.append(f"{rel}:{start}: {name} is {length} lines (at most {MAX_FUNCTION})")
    for length, where in sorted(every, reverse=True)[:listing]:
        print(f"{length:5d}  {where}")
    print("\n".join(bad) if bad else "every file and function within the rule")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
