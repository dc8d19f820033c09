#!/usr/bin/env python3
"""The layer check passes on the tree and fails on a planted forbidden edge."""
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHECK = ROOT / "tools" / "check_layers.py"


def check(root):
    return subprocess.run([sys.executable, str(CHECK), str(root)], capture_output=True, text=True)


def main():
    ok = check(ROOT)
    if ok.returncode != 0:
        print(ok.stdout, ok.stderr)
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        copy = pathlib.Path(tmp) / "tree"
        shutil.copytree(ROOT, copy, ignore=shutil.ignore_patterns(".git", "build*", "out"))
        # the format layer reaching up into the NMPC it configures
        victim = copy / "scenarios" / "keys.h"
        victim.write_text(victim.read_text().replace('#include "scenarios/scenario.h"',
                                                     '#include "scenarios/scenario.h"\n#include "controller/nmpc/params.h"'))
        bad = check(copy)
        if bad.returncode == 0 or "scenarios -> nmpc" not in bad.stdout:
            print("a planted include of the NMPC in scenarios/ was not caught:", bad.stdout)
            return 1
        # and a link line
        cm = copy / "disturbances" / "CMakeLists.txt"
        cm.write_text(cm.read_text().replace("cablesim_bridge", "cablesim_bridge cablesim_nmpc", 1))
        victim.write_text(victim.read_text().replace('#include "controller/nmpc/params.h"\n', ""))
        bad = check(copy)
        if bad.returncode == 0 or "disturbances -> nmpc" not in bad.stdout:
            print("a planted link of the NMPC in disturbances/ was not caught:", bad.stdout)
            return 1
    print("layer check: passes on the tree, catches planted edges")
    return 0


if __name__ == "__main__":
    sys.exit(main())
