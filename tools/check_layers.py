#!/usr/bin/env python3
"""Fails when a library depends on one it may not.

The allowed dependencies are the table of docs/architecture.md (section
"Libraries and their dependencies"): one row per library with its folder and
the libraries it may use. A library's dependencies are read from its sources
(every `#include "folder/..."` of another library's folder) and from its
CMakeLists.txt (every `cablesim_<name>` it links). Run from anywhere:

  tools/check_layers.py [ROOT]   exit 0, or 1 with every forbidden edge listed
                                 (ROOT: a source tree, default this one)
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent).resolve()
TABLE_HEADING = "## Libraries and their dependencies"


def allowed_graph():
    """{library: (folder, set of allowed libraries)} from docs/architecture.md"""
    text = (ROOT / "docs" / "architecture.md").read_text()
    if TABLE_HEADING not in text:
        sys.exit(f"docs/architecture.md has no section '{TABLE_HEADING}'")
    section = text.split(TABLE_HEADING, 1)[1]
    graph = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not cells[0].startswith("`"):
            if graph and not line.strip():
                break
            continue
        name = cells[0].strip("`")
        folder = cells[1].strip("`").rstrip("/")
        deps = {d.strip().strip("`") for d in cells[2].split(",") if d.strip() not in ("", "—", "-")}
        graph[name] = (folder, deps)
    return graph


def owner(folder_of, path):
    """the library whose folder holds path (the deepest one)"""
    best = None
    for lib, folder in folder_of.items():
        if path == folder or path.startswith(folder + "/"):
            if best is None or len(folder) > len(folder_of[best]):
                best = lib
    return best


def used(lib, folder, folder_of, libs):
    """the libraries lib uses, with one place each, from includes and CMake"""
    found = {}
    base = ROOT / folder
    nested = [f for f in folder_of.values() if f != folder and f.startswith(folder + "/")]
    for src in sorted(base.rglob("*")):
        rel = src.relative_to(ROOT).as_posix()
        if src.suffix not in (".h", ".cc", ".txt") or any(rel.startswith(n + "/") for n in nested):
            continue
        for n, line in enumerate(src.read_text(errors="replace").splitlines(), 1):
            m = re.match(r'\s*#include "([^"]+)"', line)
            if m:
                other = owner(folder_of, m.group(1).rsplit("/", 1)[0]) if "/" in m.group(1) else None
                if other is None and "/" in m.group(1):
                    other = m.group(1).split("/", 1)[0]  # a folder that is no library (tests/, ...)
                if other and other != lib:
                    found.setdefault(other, f"{rel}:{n}")
            if src.name == "CMakeLists.txt" and "target_link_libraries" in line:
                for dep in re.findall(r"cablesim_([a-z_]+)", line.split("target_link_libraries", 1)[1]):
                    if dep in libs and dep != lib:
                        found.setdefault(dep, f"{rel}:{n}")
    return found


def main():
    graph = allowed_graph()
    folder_of = {lib: folder for lib, (folder, _) in graph.items()}
    libs = set(graph)
    bad = []
    for lib, (folder, allowed) in sorted(graph.items()):
        if not (ROOT / folder).is_dir():
            bad.append(f"{lib}: folder {folder}/ does not exist")
            continue
        for dep, where in sorted(used(lib, folder, folder_of, libs).items()):
            if dep not in allowed:
                bad.append(f"{where}: {lib} -> {dep} is not an allowed edge (docs/architecture.md)")
    # every library folder of the build is in the table
    for cm in sorted(ROOT.glob("*/CMakeLists.txt")) + sorted(ROOT.glob("*/*/CMakeLists.txt")):
        rel = cm.parent.relative_to(ROOT).as_posix()
        if rel.startswith("tests") or "add_library(" not in cm.read_text():
            continue
        if rel not in folder_of.values():
            bad.append(f"{rel}/CMakeLists.txt: a library folder missing from docs/architecture.md")
    print("\n".join(bad) if bad else f"{len(graph)} libraries, every dependency allowed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
