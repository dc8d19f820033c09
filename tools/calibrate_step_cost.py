#!/usr/bin/env python3
"""The per-unit times of nmpc::StepCostModel (controller/nmpc/step_cost.cc)
from a bench_nmpc --csv file: for every team size at N = 20, a least-squares
fit of the thread CPU time of each phase to its counted work,

  preparation = prepare + linearisations x linearization + Newton systems x newton
  feedback    = feedback + linearisations x linearization + Newton systems x newton

(both phases share the per-unit times; the preparation's fixed part is
not fitted but 0: every preparation linearises the horizon once, so its
fixed part is not told apart from the linearisation's time), refitted twice without the steps whose
residual exceeds 4 median absolute residuals of its phase (a step preempted by the machine).
Prints the table's rows in microseconds.

  tools/calibrate_step_cost.py BENCH.csv
"""
import csv
import sys


def solve(a, b):
    """least squares of a x = b by the normal equations (Gauss-Jordan)"""
    n = len(a[0])
    m = [[sum(r[i] * r[j] for r in a) for j in range(n)] + [sum(r[i] * y for r, y in zip(a, b))]
         for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c and m[c][c] != 0:
                f = m[r][c] / m[c][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [m[i][n] / m[i][i] if m[i][i] != 0 else 0.0 for i in range(n)]


def fit(rows):
    """(feedback, linearization, newton) in ms, and the rows dropped"""
    a, b = [], []
    for r in rows:
        a.append([0, int(r["prepare_linearizations"]), int(r["prepare_newton"])])
        b.append(float(r["prepare_cpu_ms"]))
        a.append([1, int(r["feedback_linearizations"]), int(r["feedback_newton"])])
        b.append(float(r["feedback_cpu_ms"]))
    keep = list(range(len(a)))
    for _ in range(3):
        x = solve([a[i] for i in keep], [b[i] for i in keep])
        res = [abs(sum(c * v for c, v in zip(a[i], x)) - b[i]) for i in range(len(a))]
        # the median absolute residual of each phase (even rows: preparations)
        mad = [sorted(res[p::2])[len(res[p::2]) // 2] for p in (0, 1)]
        keep = [i for i in range(len(a)) if res[i] <= 4 * mad[i % 2] + 1e-6]
    return x, len(a) - len(keep)


def main():
    rows = [r for r in csv.DictReader(open(sys.argv[1])) if r.get("feedback_newton") is not None]
    print("// uavs: linearization, newton, prepare, feedback (us); dropped rows")
    for n in sorted({int(r["uavs"]) for r in rows}):
        rs = [r for r in rows if int(r["uavs"]) == n and int(r["nodes"]) == 20]
        if not rs:
            continue
        (af, lin, newton), dropped = fit(rs)
        print(f"    {{{1e3 * lin:.1f}, {1e3 * newton:.1f}, 0.0, {1e3 * af:.1f}}},  // {n} UAVs, {dropped} dropped")


if __name__ == "__main__":
    main()
