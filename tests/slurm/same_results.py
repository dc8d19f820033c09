#!/usr/bin/env python3
"""exit 0 when two campaign folders hold the same results byte for byte, apart from what
measures the machine: campaign.json up to its timing section, results.csv without the
machine columns, every record without the machine metrics. usage: same_results.py A B"""
import csv
import io
import os
import re
import sys

MACHINE = re.compile(r"^(wall_time|real_time_factor|nmpc\.time_ms\..*|controller\.step_cpu_ms\..*|timing\.cpu_ms\..*|memory\..*)$")


def aggregate(d):
    text = open(os.path.join(d, "campaign.json")).read()
    return text[:text.index('"timing"')]


def table(d):
    rows = list(csv.reader(open(os.path.join(d, "results.csv"), newline="")))
    keep = [i for i, name in enumerate(rows[0]) if not MACHINE.match(name)]
    out = io.StringIO()
    csv.writer(out).writerows([[r[i] for i in keep] for r in rows])
    return out.getvalue()


def records(d):
    folder = os.path.join(d, "results")
    out = {}
    for name in sorted(os.listdir(folder)):
        lines = open(os.path.join(folder, name)).read().splitlines()
        out[name] = "\n".join(l for l in lines if not MACHINE.match(l.strip().split('"')[1] if '"' in l else ""))
    return out


def main(a, b):
    for what, f in (("campaign.json", aggregate), ("results.csv", table), ("records", records)):
        if f(a) != f(b):
            print("%s differs between %s and %s" % (what, a, b))
            return 1
    print("same results: %s and %s (%d records)" % (a, b, len(records(a))))
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
