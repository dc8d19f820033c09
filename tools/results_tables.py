#!/usr/bin/env python3
"""Rewrites the results tables of README.md and docs/speed.md from the result files in results/.

Every table sits between two marker lines:

    <!-- begin table NAME (tools/results_tables.py) -->
    ...
    <!-- end table NAME -->

and is generated from the files that results/README.md lists (the summaries of `cablesim run`,
the step csv files of `bench_nmpc --csv`, the JSON of `bench_qp --benchmark_out`, a campaign's
campaign.json). Usage:

    tools/results_tables.py           rewrite the tables in place
    tools/results_tables.py --check   exit 1 and show the difference if a table is not what the
                                      result files give (the test docs_results_tables)
"""
import argparse
import csv
import difflib
import gzip
import io
import json
import math
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "results"
DOCS = {"README.md": ROOT / "README.md", "docs/speed.md": ROOT / "docs" / "speed.md",
        "docs/campaign.md": ROOT / "docs" / "campaign.md", "docs/calibrate.md": ROOT / "docs" / "calibrate.md"}

PAPER_SCENARIOS = ["paper_2uav", "paper_3uav", "paper_4uav", "paper_4uav_slow", "paper_6uav", "paper_8uav",
                   "paper_10uav"]
BENCH_BLOCK = 50  # bench_nmpc interleaves several horizons in blocks of this many steps


class ResultError(Exception):
    pass


# ---------------------------------------------------------------- reading

def read_json(path):
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        raise ResultError(f"missing result file {path.relative_to(ROOT)}")


def get(d, path, name):
    """the value at a dotted path of a JSON object (a key may itself hold dots, as campaign.json's
    "tracking" keys do: the longest key that matches is taken); a missing key is an error naming
    the file"""
    v, parts = d, path.split(".")
    while parts:
        for n in range(len(parts), 0, -1):
            key = ".".join(parts[:n])
            if isinstance(v, dict) and key in v:
                v, parts = v[key], parts[n:]
                break
        else:
            raise ResultError(f"{name}: no key {path}")
    return v


def read_bench_csv(path):
    """the rows of a bench_nmpc --csv file (plain or gzip), in file order"""
    if not path.exists():
        raise ResultError(f"missing result file {path.relative_to(ROOT)}")
    raw = path.read_bytes()
    text = gzip.decompress(raw).decode() if path.suffix == ".gz" else raw.decode()
    rows = []
    for r in csv.DictReader(io.StringIO(text)):
        rows.append({"uavs": int(r["uavs"]), "nodes": int(r["nodes"]), "rate_hz": int(r["rate_hz"]),
                     "step_ms": float(r["step_ms"]), "prepare_ms": float(r["prepare_ms"]),
                     "feedback_ms": float(r["feedback_ms"]), "iterations": int(r["iterations"]),
                     "restarted": int(r["restarted"])})
    if not rows:
        raise ResultError(f"{path.relative_to(ROOT)}: no steps")
    return rows


def loops(rows):
    """{(uavs, nodes): [rows in step order]}"""
    out = {}
    for r in rows:
        out.setdefault((r["uavs"], r["nodes"]), []).append(r)
    return out


# ---------------------------------------------------------------- statistics

def quantile(values, q):
    """the nearest-rank quantile, as bench_nmpc prints it"""
    v = sorted(values)
    return v[max(0, min(len(v) - 1, math.ceil(q * len(v)) - 1))]


def median(values):
    return quantile(values, 0.5)


def loop_stats(rs):
    period = 1e3 / rs[0]["rate_hz"]
    late = [k for k, r in enumerate(rs) if r["step_ms"] > period]
    return {
        "steps": len(rs),
        "step_med": median([r["step_ms"] for r in rs]),
        "step_p99": quantile([r["step_ms"] for r in rs], 0.99),
        "prep_med": median([r["prepare_ms"] for r in rs]),
        "fb_med": median([r["feedback_ms"] for r in rs]),
        "fb_p99": quantile([r["feedback_ms"] for r in rs], 0.99),
        "newton": sum(r["iterations"] for r in rs) / len(rs),
        "restarted": sum(r["restarted"] for r in rs) / len(rs),
        "late": len(late) / len(rs),
        "late_count": len(late),
        "late_restarted": sum(rs[k]["restarted"] for k in late),
        "restart_count": sum(r["restarted"] for r in rs),
        "restart_newton": (min([r["iterations"] for r in rs if r["restarted"]] or [0]),
                           max([r["iterations"] for r in rs if r["restarted"]] or [0])),
        "late_newton": sum(1 for k in late if not rs[k]["restarted"] and rs[k]["iterations"] > 1),
        "late_one": sum(1 for k in late if not rs[k]["restarted"] and rs[k]["iterations"] == 1),
        "last_restart_s": max([(k + 1) / rs[0]["rate_hz"] for k, r in enumerate(rs) if r["restarted"]] or [None]),
        "last_late_s": (late[-1] + 1) / rs[0]["rate_hz"] if late else None,
        "one_med": median([r["step_ms"] for r in rs if r["iterations"] == 1 and not r["restarted"]] or [math.nan]),
    }


def paired_ratio(a, b):
    """median over the blocks of the ratio of b's block median to a's"""
    ratios = []
    for k in range(0, min(len(a), len(b)), BENCH_BLOCK):
        ratios.append(median([r["step_ms"] for r in b[k:k + BENCH_BLOCK]]) /
                      median([r["step_ms"] for r in a[k:k + BENCH_BLOCK]]))
    return median(ratios)


# ---------------------------------------------------------------- formatting

def f(x, digits):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    s = f"{x:.{digits}f}"
    return s.replace("-", "−")


def sig(x, digits=3):
    """x with `digits` significant digits (no exponent)"""
    if x is None:
        return "–"
    if x == 0:
        return "0"
    d = max(0, digits - 1 - int(math.floor(math.log10(abs(x)))))
    return f(x, d)


def pct(x, digits=1):
    return f(100 * x, digits) + " %"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return lines


# ---------------------------------------------------------------- tables

def closed_loop():
    rows = []
    for name in PAPER_SCENARIOS:
        path = RESULTS / "closed_loop" / f"{name}.json"
        s = read_json(path)
        n = str(path.relative_to(ROOT))
        g = lambda p: get(s, p, n)  # noqa: E731
        slack = int(g("constraints.slack_events"))
        rows.append([
            f"`{name}`", g("status"),
            f"{sig(g('tracking.position_error_m.t5'))} / {sig(g('tracking.position_error_m.t10'))} / "
            f"{sig(g('tracking.position_error_m.final'))}",
            f"{sig(g('tracking.attitude_error_deg.t5'))} / {sig(g('tracking.attitude_error_deg.t10'))} / "
            f"{sig(g('tracking.attitude_error_deg.final'))}",
            f"{f(g('tracking.max_speed_horizontal'), 2)} / {f(g('tracking.max_speed_vertical'), 2)}",
            f"{f(g('constraints.tension_min_N'), 2)} / {f(g('constraints.tension_max_N'), 1)}",
            f(g("constraints.thrust_max_N"), 2),
            f"{f(g('constraints.s_z_max'), 3)} / {f(g('constraints.sigma_max_N'), 2)}",
            f(g("constraints.distance_min_m"), 3),
            f(g("constraints.margin_min"), 4),
            "none" if slack == 0 else f"{slack} ({f(1e3 * g('constraints.slack_longest_s'), 0)} ms, "
                                      f"{sig(1e6 * g('constraints.slack_depth_max_m'), 2)} µm)",
            f"{int(g('nmpc.solves'))} / {int(g('nmpc.fallbacks'))}",
        ])
    return table(["scenario", "status", "position error 5 s / 10 s / end (m)", "attitude error 5 s / 10 s / end (°)",
                  "peak speed h / v (m/s)", "tension min / max (N)", "thrust max (N)", "s_z / sigma max (N)",
                  "distance min (m)", "margin min", "slack events (longest, depth)", "NMPC solves / fallbacks"],
                 rows)


TRACKING_SCENARIOS = ["track_waypoints_6uav", "track_figure_eight"]


def tracking():
    rows = []
    for name in TRACKING_SCENARIOS:
        path = RESULTS / "tracking" / f"{name}.json"
        s = read_json(path)
        n = str(path.relative_to(ROOT))
        g = lambda p: get(s, p, n)  # noqa: E731
        m = "tracking.moving."
        after = s["tracking"]["moving"].get("after_stop_position_max_m")
        rows.append([
            f"`{name}`", g("status"),
            f"{f(1e3 * g(m + 'position_rms_m'), 1)} / {f(1e3 * g(m + 'position_max_m'), 1)}",
            f"{f(g(m + 'attitude_rms_deg'), 3)} / {f(g(m + 'attitude_max_deg'), 3)}",
            f(g(m + "lag_s"), 3),
            "never stops" if after is None else f(1e3 * after, 1),
            f"{int(g('nmpc.solves'))} / {int(g('nmpc.fallbacks'))}",
        ])
    return table(["scenario", "status", "position error while moving, RMS / max (mm)",
                  "attitude error while moving, RMS / max (°)", "lag (s)", "after the last waypoint, max (mm)",
                  "NMPC solves / fallbacks"], rows)


def bench_sizes():
    d = RESULTS / "bench_nmpc"
    r1 = {k[0]: loop_stats(v) for k, v in loops(read_bench_csv(d / "sizes_run1.csv.gz")).items()}
    r2 = {k[0]: loop_stats(v) for k, v in loops(read_bench_csv(d / "sizes_run2.csv.gz")).items()}
    if sorted(r1) != sorted(r2):
        raise ResultError("bench_nmpc/sizes_run1 and sizes_run2 hold different team sizes")
    return r1, r2


def nmpc_speed(sizes=None):
    r1, r2 = bench_sizes()
    rows = []
    for n in sorted(r1):
        if sizes and n not in sizes:
            continue
        a, b = r1[n], r2[n]
        rows.append([str(n), f"{f(a['step_med'], 2)} / {f(b['step_med'], 2)}", f(a["step_p99"], 1),
                     f(a["prep_med"], 2), f"{f(a['fb_med'], 3)} / {f(b['fb_med'], 3)}", f(a["fb_p99"], 3),
                     f(a["newton"], 2), pct(a["restarted"]), f"{pct(a['late'])} / {pct(b['late'])}"])
    return table(["UAVs", "step median, run 1 / 2", "step p99", "preparation median", "feedback median, run 1 / 2",
                  "feedback p99", "Newton systems per step", "restarted steps", "late steps, run 1 / 2"], rows)


def late_steps():
    r1, r2 = bench_sizes()
    rows = []
    for n in sorted(r1):
        a, b = r1[n], r2[n]
        both = lambda key: f"{a[key]} / {b[key]}"  # noqa: E731
        rows.append([str(n), f"{both('restart_count')} ({a['restart_newton'][0]}–{a['restart_newton'][1]})",
                     f(a["last_restart_s"], 2), both("late_count"),
                     both("late_restarted"), both("late_newton"), both("late_one"),
                     f"{f(a['one_med'], 2)} / {f(b['one_med'], 2)}"])
    return table(["UAVs", "restarted steps (their Newton systems)", "last restart at (s)", "late steps", "late: restarted",
                  "late: 2 or more Newton systems", "late: one Newton system", "one-Newton step median (ms)"], rows)


def phase_rows(name, sizes=None):
    """per size of a bench_nmpc --csv file in results/bench_nmpc/ (its steps in
    flight order): the step over the first 2 s of the manoeuvre and over the rest"""
    rows = []
    for (n, _nodes), rs in sorted(loops(read_bench_csv(RESULTS / "bench_nmpc" / name)).items()):
        if sizes and n not in sizes:
            continue
        first = 2 * rs[0]["rate_hz"]
        period = 1e3 / rs[0]["rate_hz"]
        cells = [str(n)]
        for part in (rs[:first], rs[first:]):
            v = [r["step_ms"] for r in part]
            late = sum(x > period for x in v) / len(v)
            cells += [f"{f(median(v), 2)} / {f(quantile(v, 0.99), 1)} / {f(max(v), 1)}", pct(late)]
        rows.append(cells)
    return rows


PHASE_HEADER = ["first 2 s: median / p99 / max (ms)", "late, first 2 s",
                "after 2 s: median / p99 / max (ms)", "late, after 2 s"]


def flight_phases(name):
    return table(["UAVs"] + PHASE_HEADER, phase_rows(name))


def flight_phases_summary():
    """today's restarts (run 1 of the sizes) against the per-step budget of 9 ms
    on the modelled clock (bench_nmpc --budget 9 --budget-clock modelled)"""
    rows = [["unbounded"] + r for r in phase_rows("sizes_run1.csv.gz", (2, 4, 10))]
    rows += [["budget 9 ms"] + r for r in phase_rows("budget_modelled.csv.gz", (2, 4, 10))]
    return table(["work per step", "UAVs"] + PHASE_HEADER, rows)


def horizon_ratio():
    rows = []
    for build in ("portable", "native"):
        ls = loops(read_bench_csv(RESULTS / "bench_nmpc" / f"horizons_{build}.csv.gz"))
        for n in sorted({k[0] for k in ls}):
            if (n, 20) not in ls or (n, 40) not in ls:
                raise ResultError(f"bench_nmpc/horizons_{build}: {n} UAVs lacks N = 20 or N = 40")
            a, b = loop_stats(ls[(n, 20)]), loop_stats(ls[(n, 40)])
            rows.append([build, str(n), f(a["step_med"], 2), f(b["step_med"], 2), f(a["step_p99"], 1),
                         f(a["fb_med"], 3), f(b["step_med"] / a["step_med"], 3),
                         f(paired_ratio(ls[(n, 20)], ls[(n, 40)]), 3)])
    return table(["build", "UAVs", "step median N = 20", "N = 40", "step p99 N = 20", "feedback median N = 20",
                  "ratio N = 40 / N = 20", "paired ratio"], rows)


def qp_speed():
    path = RESULTS / "bench_qp.json"
    j = read_json(path)
    med = {}
    for b in get(j, "benchmarks", str(path.relative_to(ROOT))):
        if b.get("aggregate_name") != "median":
            continue
        m = re.match(r"BM_Qp(Cold|Warm)/(\d+)/([01])", b["run_name"])
        if not m:
            continue
        if b.get("time_unit") != "ms":
            raise ResultError(f"{path.name}: {b['name']} is not in ms")
        med[(m.group(1), int(m.group(2)), int(m.group(3)))] = b
    sizes = sorted({k[1] for k in med})
    if not sizes:
        raise ResultError(f"{path.name}: no median aggregates (run with --benchmark_repetitions)")
    rows = []
    for n in sizes:
        c = med[("Cold", n, 1)]
        rows.append([str(n), f"{int(c['nx'])}, {int(c['nu'])}, {int(c['ng'])}",
                     f"{f(med[('Cold', n, 0)]['real_time'], 2)} / {f(c['real_time'], 2)}",
                     f"{f(med[('Warm', n, 0)]['real_time'], 2)} / {f(med[('Warm', n, 1)]['real_time'], 2)}",
                     f"{f(c['ipm_iters'], 1)} / {f(med[('Warm', n, 1)]['ipm_iters'], 1)}"])
    return table(["UAVs", "nx, nu, ng per stage", "cold start, dense / structured (ms)",
                  "warm start, dense / structured (ms)", "iterations cold / warm"], rows)


def campaign():
    path = RESULTS / "campaign" / "paper_robustness.json"
    c = read_json(path)
    n = str(path.relative_to(ROOT))
    g = lambda p: get(c, p, n)  # noqa: E731

    def rate(p):
        r = g(p)
        if r["rate"] is None:
            return f"{r['count']} / {r['of']}"
        return f"{r['count']} / {r['of']} ({pct(r['ci95_low'])} to {pct(r['ci95_high'])})"

    def dist(p, digits, unit=""):
        d = g(p)
        return f"{f(d['p50'], digits)}{unit} ({f(d['p95'], digits)}{unit})"

    def worst(c_, side, digits, unit):
        w = g(f"constraints.{c_}.{side}")
        return f"worst {f(w['value'], digits)}{unit} (run {w['run']})"

    rows = [
        ["runs ending `ok` (no crash, no divergence)", rate("ended_ok")],
        ["runs keeping every paper limit", rate("success")],
        ["tension below its limit", f"{rate('constraints.tension.violated')}, {worst('tension', 'worst_low', 2, ' N')}"],
        ["thrust outside its limits", f"{rate('constraints.thrust.violated')}, {worst('thrust', 'worst_high', 1, ' N')}"],
        ["s_z limit violated", f"{rate('constraints.s_z.violated')}, {worst('s_z', 'worst_high', 3, '')}"],
        ["sigma limit violated", f"{rate('constraints.sigma.violated')}, {worst('sigma', 'worst_high', 2, ' N')}"],
        ["UAV-to-cable distance violated",
         f"{rate('constraints.distance.violated')}, {worst('distance', 'worst_low', 3, ' m')}"],
        ["position error at 5 s / 10 s, median (p95)",
         f"{dist('tracking.position_error_m.t5', 3, ' m')} / {dist('tracking.position_error_m.t10', 3, ' m')}"],
        ["attitude error at 10 s, median (p95)", dist("tracking.attitude_error_deg.t10", 2, "°")],
        ["NMPC solves / fallbacks (runs with one)",
         f"{int(g('nmpc.solves'))} / {int(g('nmpc.fallbacks.total'))} ({int(g('nmpc.fallbacks.runs_with_fallbacks'))})"],
        ["NMPC solve time per run, median of the medians (p95)", dist("timing.solve_time_ms_median", 2, " ms")],
    ]
    return table(["figure", "result"], rows)


def compare_controllers():
    """the controllers through the same draws: campaign.json's "by" each
    controller of campaigns/compare_controllers.yaml"""
    path = RESULTS / "campaign" / "compare_controllers.json"
    n = str(path.relative_to(ROOT))
    by = get(read_json(path), "by.controller", n)
    rows = []
    for name, v in by.items():
        g = lambda p: get(v, p, n)  # noqa: E731
        rate = lambda p: f"{g(p)['count']} / {g(p)['of']} ({pct(g(p)['ci95_low'])} to {pct(g(p)['ci95_high'])})"  # noqa: E731
        rows.append([f"`{name.split(',')[0].replace('{type: ', '')}`", rate("success"),
                     " / ".join(str(g(f"constraints.{c}.violated")["count"]) for c in ("tension", "thrust", "s_z", "sigma", "distance")),
                     f"{f(g('tracking.position_error_m.t10')['p50'], 3)} m, {f(g('tracking.attitude_error_deg.t10')['p50'], 2)}°",
                     f"{f(g('timing.step_cpu_ms_median')['p50'], 4)} ms"])
    return table(["controller", "runs keeping every limit", "runs crossing tension / thrust / s_z / sigma / distance",
                  "error at 10 s, median", "step CPU time, median of the medians"], rows)


def timing_measured():
    """closed loops with the NMPC's measured computation on the simulated clock
    (results/timing/NAME_measured_xS.json: timing.cpu_scale S)"""
    rows = []
    for name in ("paper_4uav", "paper_10uav"):
        for scale in (1, 10):
            path = RESULTS / "timing" / f"{name}_measured_x{scale}.json"
            s = read_json(path)
            n = str(path.relative_to(ROOT))
            g = lambda p: get(s, p, n)  # noqa: E731
            status = g("status") if g("status") == "ok" else f"{g('status')} at {f(g('simulated_time'), 2)} s"
            rows.append([f"`{name}`", f"×{scale}", status, f(g("timing.effective_rate_hz"), 1),
                         str(int(g("timing.overruns"))),
                         f"{f(g('timing.compute_ms.median'), 2)} / {f(g('timing.compute_ms.p99'), 1)}",
                         f(g("constraints.margin_min"), 3)])
    return table(["scenario", "cpu_scale", "status", "effective rate (Hz)", "overruns",
                  "computation per step, median / p99 (ms)", "margin min"], rows)


def calibration():
    """the iterations of `cablesim calibrate` on the robustness campaign (its calibration.csv)"""
    path = RESULTS / "calibrate" / "paper_robustness.csv"
    try:
        rows_in = list(csv.DictReader(io.StringIO(path.read_text())))
    except FileNotFoundError:
        raise ResultError(f"missing result file {path.relative_to(ROOT)}")
    fams = ["tension", "thrust", "s_z", "sigma", "distance"]
    rows = []
    for r in rows_in:
        try:
            backoffs = " / ".join(sig(float(r[f"backoff_{k}"])) for k in fams)
            worst = " / ".join(sig(float(r[f"worst_{k}"])) for k in fams)
            kept = f"{r['kept']} / {r['runs']} (Wilson low {pct(float(r['wilson_low']))})"
            rows.append([r["iteration"], backoffs, kept, worst, f(float(r["time_to_20pct_median_s"]), 2)])
        except KeyError as e:
            raise ResultError(f"{path.relative_to(ROOT)}: no column {e}")
    return table(["iteration", "back-offs tension / thrust / s_z / sigma / distance", "runs keeping every limit",
                  "worst margins", "time to 20 %, median (s)"], rows)


TABLES = {"closed_loop": closed_loop, "calibration": calibration, "tracking": tracking, "nmpc_speed": nmpc_speed,
          "nmpc_speed_summary": lambda: nmpc_speed(sizes=(2, 4, 10)), "late_steps": late_steps,
          "horizon_ratio": horizon_ratio, "qp_speed": qp_speed, "campaign": campaign,
          "nmpc_phases": lambda: flight_phases("sizes_run1.csv.gz"),
          "nmpc_phases_summary": flight_phases_summary,
          "nmpc_phases_budget": lambda: flight_phases("budget_modelled.csv.gz"), "compare_controllers": compare_controllers,
          "timing_measured": timing_measured}

BEGIN = re.compile(r"^<!-- begin table (\w+) \(tools/results_tables\.py\) -->$")


def rewrite(text, name, cache):
    """text with every table between markers regenerated"""
    out, lines, i = [], text.split("\n"), 0
    while i < len(lines):
        out.append(lines[i])
        m = BEGIN.match(lines[i])
        i += 1
        if not m:
            continue
        t = m.group(1)
        if t not in TABLES:
            raise ResultError(f"{name}: unknown table {t}")
        end = f"<!-- end table {t} -->"
        try:
            j = lines.index(end, i)
        except ValueError:
            raise ResultError(f"{name}: table {t} has no line {end}")
        if t not in cache:
            cache[t] = TABLES[t]()
        out += cache[t] + [end]
        i = j + 1
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help="only compare; exit 1 if a table is stale")
    args = ap.parse_args()
    cache, stale = {}, False
    try:
        for name, path in DOCS.items():
            old = path.read_text()
            new = rewrite(old, name, cache)
            if not any(BEGIN.match(line) for line in old.split("\n")):
                raise ResultError(f"{name}: no table markers")
            if new == old:
                continue
            if args.check:
                stale = True
                sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), new.splitlines(True), name,
                                                           name + " (from results/)"))
            else:
                path.write_text(new)
                print(f"{name}: tables rewritten")
    except ResultError as e:
        print(f"results_tables.py: {e}", file=sys.stderr)
        return 2
    if stale:
        print("results_tables.py: tables differ from results/: run tools/results_tables.py", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
