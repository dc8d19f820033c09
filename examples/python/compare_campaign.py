#!/usr/bin/env python3
"""A small comparison campaign from Python: the NMPC and the cooperative
geometric controller on the paper's manoeuvre through the same sampled
disturbances (campaigns/compare_controllers.yaml, fewer runs), each one's
violation rate printed and its runs' position error at the end plotted.

    PYTHONPATH=build/python python3 examples/python/compare_campaign.py --runs 10 --out out/compare_py
"""
import argparse
import csv
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import cablesim  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10, help="runs per controller")
    ap.add_argument("--duration", type=float, default=10, help="simulated s per run")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="out/compare_py")
    a = ap.parse_args()
    result = cablesim.campaign(ROOT / "campaigns" / "compare_controllers.yaml", a.out, jobs=a.jobs,
                               overrides={"runs": 2 * a.runs, "set.duration": a.duration})
    errors = {}
    with open(os.path.join(a.out, "results.csv")) as f:
        for row in csv.DictReader(f):
            name = "nmpc" if row["controller"] == "nmpc" else "geometric"
            errors.setdefault(name, []).append(float(row["tracking.position_error_m.final"]))
    for value, agg in result["by"]["controller"].items():
        name = "nmpc" if value == "nmpc" else "geometric"
        v = agg["constraints"]["any_violated"]
        print(f"{name}: a limit crossed in {v['count']} of {v['of']} runs "
              f"({100 * v['ci95_low']:.0f} % to {100 * v['ci95_high']:.0f} %)")
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.boxplot([errors[k] for k in sorted(errors)], labels=sorted(errors))
    ax.set_ylabel("position error at the end (m)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "compare.png"), dpi=100)


if __name__ == "__main__":
    main()
