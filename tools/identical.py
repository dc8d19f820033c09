#!/usr/bin/env python3
"""Behaviour check for refactors: every shipped scenario, run by two builds,
gives the same log.csv byte for byte.

  tools/identical.py run CABLESIM OUT_DIR [--only NAME ...]
      runs every scenario under scenarios/ (no video) into OUT_DIR/NAME/
  tools/identical.py compare BASE_DIR NEW_DIR [--rel 1e-9]
      compares the runs of two such folders: log.csv byte for byte; where the
      bytes differ, every number of summary.json within --rel relative.
      exits 1 if any scenario differs beyond that, or is missing.

Use the portable build (-DCABLESIM_NATIVE=OFF) for both sides, so that the
comparison does not depend on the machine's vector instructions.
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def scenarios():
    return sorted(p for p in (ROOT / "scenarios").rglob("*.yaml"))


def run_name(path):
    rel = path.relative_to(ROOT / "scenarios").with_suffix("")
    return "_".join(rel.parts)


def run(args):
    out = pathlib.Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    failed = 0
    for path in scenarios():
        name = run_name(path)
        if args.only and name not in args.only:
            continue
        cmd = [args.cablesim, "run", str(path), "--no-video", "--out", str(out / name)]
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        print(f"{name}: exit {r.returncode}", flush=True)
        # a run may end non-ok by design (a stress scenario that crashes);
        # it fails the check only when it wrote no log
        if not (out / name / "log.csv").exists():
            failed += 1
            sys.stderr.write(r.stderr)
    return 1 if failed else 0


def numbers(node, prefix=""):
    """flatten a JSON tree into {key path: number or string}"""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from numbers(v, f"{prefix}.{k}" if prefix else k)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from numbers(v, f"{prefix}[{i}]")
    else:
        yield prefix, node


def close(a, b, rel):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if math.isnan(a) and math.isnan(b):
            return True
        return abs(a - b) <= rel * max(abs(a), abs(b)) or a == b
    return a == b


# figures that measure this machine's speed, not the run's behaviour
TIMING_KEYS = ("solve_ms", "wall", "time_ms", "_ms.")


def compare_summaries(base, new, rel):
    a = dict(numbers(json.loads(base.read_text())))
    b = dict(numbers(json.loads(new.read_text())))
    bad = []
    for k in sorted(set(a) | set(b)):
        if any(t in k for t in TIMING_KEYS):
            continue
        if k not in a or k not in b or not close(a[k], b[k], rel):
            bad.append(f"    {k}: {a.get(k)} -> {b.get(k)}")
    return bad


def compare(args):
    base, new = pathlib.Path(args.base_dir), pathlib.Path(args.new_dir)
    names = sorted(p.name for p in base.iterdir() if (p / "log.csv").exists())
    if not names:
        print(f"no runs in {base}")
        return 1
    differ = 0
    for name in names:
        a, b = base / name, new / name
        if not (b / "log.csv").exists():
            print(f"{name}: MISSING in {new}")
            differ += 1
            continue
        if (a / "log.csv").read_bytes() == (b / "log.csv").read_bytes():
            print(f"{name}: log.csv identical")
            continue
        bad = compare_summaries(a / "summary.json", b / "summary.json", args.rel)
        if bad:
            differ += 1
            print(f"{name}: DIFFERS (log.csv and summary.json beyond {args.rel:g} relative)")
            print("\n".join(bad[:20]))
        else:
            print(f"{name}: log.csv differs, summary.json within {args.rel:g} relative")
    print(f"{len(names) - differ} of {len(names)} scenarios agree")
    return 1 if differ else 0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("cablesim")
    r.add_argument("out_dir")
    r.add_argument("--only", nargs="*", default=[])
    c = sub.add_parser("compare")
    c.add_argument("base_dir")
    c.add_argument("new_dir")
    c.add_argument("--rel", type=float, default=1e-9)
    args = p.parse_args()
    return run(args) if args.cmd == "run" else compare(args)


if __name__ == "__main__":
    sys.exit(main())
