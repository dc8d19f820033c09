#!/usr/bin/env python3
"""A campaign's report: one self-contained HTML file (figures embedded as base64 PNG, no network).

usage: report.py CAMPAIGN_DIR OUT.html [--extra EXTRA.json]

CAMPAIGN_DIR is a campaign folder (campaign.json, results/run-NNNNNN.json, runs/run-NNNNNN/).
EXTRA.json (written by cablesim report) adds what only the campaign file knows:
  parameters  [{key, distribution}]   the distributions, in campaign order
  worst       [run, ...]              the worst runs, worst first
  replay      {run: command}          the command that replays each of them
  videos      {run: path}             their videos, relative to OUT.html
  falsify     path                    a falsify.json to report
  campaign_file, sets                 where the campaign came from

Sections: summary, parameters and their ranges, constraint violation rates with Wilson
intervals, histograms of each constraint's worst value and of the margin, the margin against
each parameter (limit drawn), the worst runs, the falsifier, solve time and fallbacks; each a
<section> with an id (summary, parameters, constraints, worst-values, margins, worst-runs,
falsification, timing) that a link can name (report.html#margins).
Every table cell that shows a number of campaign.json carries data-key (its dotted path) and,
for percentages, data-scale. Once the page has loaded, a script marks the body with
data-images="N images, B broken".

Exit status: 0 written, 1 unreadable folder, 2 bad usage.
"""

import argparse
import base64
import glob
import html
import io
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

CONSTRAINTS = ["tension", "thrust", "s_z", "sigma", "distance"]
# each constraint's worst summary fields and the limit each is judged against
WORST_FIELDS = [
    ("constraints.tension_min_N", "tension", 0), ("constraints.tension_max_N", "tension", 1),
    ("constraints.thrust_min_N", "thrust", 0), ("constraints.thrust_max_N", "thrust", 1),
    ("constraints.s_z_max", "s_z_max", None), ("constraints.sigma_max_N", "sigma_max", None),
    ("constraints.distance_min_m", "min_distance", None),
]
LIMIT_STYLE = dict(color="red", linestyle="--", linewidth=1.2)
DPI = 100
WIDTH_IN = 12.0  # 1200 px: one screen at 1280 px

STYLE = """
body { font-family: sans-serif; max-width: 1240px; margin: 0 auto; padding: 0 12px; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; border-bottom: 1px solid #ccc; margin-top: 1.5em; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: right; }
td.l, th.l { text-align: left; } code { font-size: 0.85em; } td code { font-size: 1em; }
table.worst tr.run td { border-top: 2px solid #999; } table.worst tr.replay td { border-top: none; color: #444; }
img { max-width: 100%; display: block; } video { max-width: 600px; }
.bad { color: #b00; font-weight: bold; }
"""

CHECK_SCRIPT = """
<script>
window.addEventListener('load', function () {
  var imgs = document.images, bad = 0;
  for (var i = 0; i < imgs.length; i++) {
    if (!(imgs[i].complete && imgs[i].naturalWidth > 0)) bad++;
  }
  document.body.setAttribute('data-images', imgs.length + ' images, ' + bad + ' broken');
});
</script>
"""


# ------------------------------------------------------------------ data


def read_json(path):
    with open(path) as f:
        return json.load(f)


def read_records(folder):
    records = [read_json(p) for p in sorted(glob.glob(os.path.join(folder, "results", "run-*.json")))]
    return sorted(records, key=lambda r: r["run"])


def metric(r, name):
    v = r.get("metrics", {}).get(name)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan


def get(tree, path):
    """the value at a dotted path of campaign.json, None when absent"""
    for part in path.split("."):
        if not isinstance(tree, dict) or part not in tree:
            return None
        tree = tree[part]
    return tree


def limits_of(folder, records):
    """the limits of the first run's resolved scenario (runs/run-NNNNNN/scenario.yaml, or in a
    folder merged from Slurm tasks tasks/task-i/runs/run-NNNNNN/scenario.yaml)"""
    roots = [folder] + sorted(glob.glob(os.path.join(folder, "tasks", "task-*")))
    for r in records:
        for root in roots:
            path = os.path.join(root, "runs", "run-%06d" % r["run"], "scenario.yaml")
            if os.path.exists(path):
                with open(path) as f:
                    s = yaml.safe_load(f) or {}
                return s.get("limits") or (s.get("nmpc") or {}).get("constraints") or {}
    return {}


def limit_value(limits, key, index):
    v = limits.get(key)
    if index is not None:
        return float(v[index]) if isinstance(v, (list, tuple)) and len(v) == 2 else None
    return None if isinstance(v, bool) or v is None else float(v)


def as_number(text):
    try:
        v = float(text)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


# ------------------------------------------------------------------ html pieces


def esc(s):
    return html.escape(str(s))


def fmt(v):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "&mdash;"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)) and float(v).is_integer() and abs(v) < 1e15:
        return "%d" % v
    if isinstance(v, (int, float)):
        return "%.4g" % v
    return esc(v)


def cell(doc, key, scale=1):
    """a table cell holding campaign.json's value at key (times scale)"""
    v = get(doc, key)
    shown = v * scale if isinstance(v, (int, float)) and not isinstance(v, bool) else v
    attr = ' data-scale="%g"' % scale if scale != 1 else ""
    return '<td data-key="%s"%s>%s</td>' % (esc(key), attr, fmt(shown))


def table(header, rows, left=1):
    """rows of already formatted <td> strings; the first `left` columns align left"""
    th = "".join('<th class="l">%s</th>' % esc(h) if i < left else "<th>%s</th>" % esc(h)
                 for i, h in enumerate(header))
    body = "".join("<tr>%s</tr>" % "".join(r) for r in rows)
    return "<table><tr>%s</tr>%s</table>" % (th, body)


def td(v, left=False):
    return '<td class="l">%s</td>' % v if left else "<td>%s</td>" % v


def png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    plt.close(fig)
    return '<img alt="figure" src="data:image/png;base64,%s">' % base64.b64encode(buf.getvalue()).decode()


# ------------------------------------------------------------------ sections


def section_summary(doc, extra):
    rows = [[td("planned runs", True), cell(doc, "runs")], [td("finished", True), cell(doc, "finished")],
            [td("missing", True), cell(doc, "missing")]]
    for s in ("ok", "crashed", "diverged", "error"):
        rows.append([td("status " + s, True), cell(doc, "status." + s)])
    out = "<h2>Summary</h2>"
    if extra.get("campaign_file"):
        sets = "".join(" --set " + esc(s) for s in extra.get("sets", []))
        out += "<p>campaign file <code>%s</code>%s</p>" % (esc(extra["campaign_file"]), sets)
    out += table(["", "runs"], rows)
    rate_rows = []
    for key, label in (("success", "ok, no constraint violated"), ("ended_ok", "ended ok")):
        rate_rows.append([td(label, True), cell(doc, key + ".count"), cell(doc, key + ".of"),
                          cell(doc, key + ".rate", 100), cell(doc, key + ".ci95_low", 100),
                          cell(doc, key + ".ci95_high", 100)])
    return out + table(["", "count", "of", "rate %", "95 % low %", "95 % high %"], rate_rows)


def parameter_range(records, key):
    values = [r.get("parameters", {}).get(key) for r in records]
    values = [v for v in values if v is not None]
    numbers = [as_number(v) for v in values]
    if values and all(n is not None for n in numbers):
        return fmt(min(numbers)), fmt(max(numbers)), len(set(values))
    distinct = sorted(set(values))
    return esc(", ".join(distinct[:6]) + (" ..." if len(distinct) > 6 else "")), "", len(distinct)


def section_parameters(records, extra):
    keys = [p["key"] for p in extra.get("parameters", [])]
    for r in records:
        keys += [k for k in r.get("parameters", {}) if k not in keys]
    dists = {p["key"]: p["distribution"] for p in extra.get("parameters", [])}
    rows = []
    for k in keys:
        lo, hi, n = parameter_range(records, k)
        rows.append([td("<code>%s</code>" % esc(k), True), td(esc(dists.get(k, "")), True), td(lo), td(hi), td(n)])
    if not rows:
        return "<h2>Parameters</h2><p>none: every run is the base scenario with its own seed</p>"
    return "<h2>Parameters</h2>" + table(["key", "distribution", "drawn min (or values)", "drawn max", "distinct"],
                                         rows, left=2)


def section_constraints(doc):
    rows = []
    for c in ["any_violated"] + CONSTRAINTS:
        base = "constraints.any_violated" if c == "any_violated" else "constraints.%s.violated" % c
        row = [td(esc(c), True), cell(doc, base + ".count"), cell(doc, base + ".of"), cell(doc, base + ".rate", 100),
               cell(doc, base + ".ci95_low", 100), cell(doc, base + ".ci95_high", 100)]
        for w in ("worst_low", "worst_high"):
            found = get(doc, "constraints.%s.%s" % (c, w)) is not None
            row.append(cell(doc, "constraints.%s.%s.value" % (c, w)) if found else td(""))
            row.append(cell(doc, "constraints.%s.%s.run" % (c, w)) if found else td(""))
        rows.append(row)
    header = ["constraint", "violated", "of", "rate %", "95 % low %", "95 % high %",
              "worst low", "run", "worst high", "run"]
    return "<h2>Constraints</h2><p>violation rates with their Wilson 95 % intervals</p>" + table(header, rows)


def histogram(ax, values, title, limit):
    v = np.array([x for x in values if math.isfinite(x)])
    if len(v):
        ax.hist(v, bins=min(30, max(5, len(v) // 4)), color="#4c72b0")
    if limit is not None:
        ax.axvline(limit, **LIMIT_STYLE)
    ax.set_title("%s (%d runs)" % (title, len(v)), fontsize=9)
    ax.tick_params(labelsize=8)


def section_histograms(records, limits):
    fields = [("constraints.margin_min", "margin (all constraints)", 0.0)]
    fields += [(f, f.split(".", 1)[1], limit_value(limits, key, i)) for f, key, i in WORST_FIELDS]
    fields = [f for f in fields if any(math.isfinite(metric(r, f[0])) for r in records)]
    if not fields:
        return "<h2>Worst values</h2><p>no run reports its constraints</p>"
    cols = 4
    rows = (len(fields) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(WIDTH_IN, 2.6 * rows), squeeze=False)
    for ax, (name, title, limit) in zip(axes.flat, fields):
        histogram(ax, [metric(r, name) for r in records], title, limit)
    for ax in list(axes.flat)[len(fields):]:
        ax.axis("off")
    fig.tight_layout()
    return ("<h2>Worst values</h2><p>each run's worst value of each constrained quantity, "
            "its limit dashed red (margin: negative is violated)</p>" + png(fig))


def scatter(ax, records, key):
    texts = [r.get("parameters", {}).get(key) for r in records]
    numbers = [as_number(t) for t in texts]
    m = np.array([metric(r, "constraints.margin_min") for r in records])
    if all(n is not None for n in numbers):
        x = np.array(numbers, dtype=float)
    else:
        levels = sorted(set(t for t in texts if t is not None))
        x = np.array([levels.index(t) if t is not None else math.nan for t in texts], dtype=float)
        ax.set_xticks(range(len(levels)))
        ax.set_xticklabels([t[:12] for t in levels], fontsize=7)
    ok = m >= 0
    ax.scatter(x[ok], m[ok], s=10, color="#4c72b0", label="kept")
    ax.scatter(x[~ok], m[~ok], s=10, color="#c44e52", label="violated")
    ax.axhline(0.0, **LIMIT_STYLE)
    ax.set_title(key, fontsize=9)
    ax.tick_params(labelsize=8)


def section_scatters(records):
    keys = []
    for r in records:
        keys += [k for k in r.get("parameters", {}) if k not in keys]
    have = [r for r in records if math.isfinite(metric(r, "constraints.margin_min"))]
    if not keys or not have:
        return "<h2>Margin against the parameters</h2><p>nothing to draw</p>"
    cols = min(3, len(keys))
    rows = (len(keys) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(WIDTH_IN, 3.0 * rows), squeeze=False)
    for ax, key in zip(axes.flat, keys):
        scatter(ax, have, key)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    axes.flat[0].set_ylabel("margin")
    axes.flat[0].legend(fontsize=7)
    fig.tight_layout()
    return ("<h2>Margin against the parameters</h2><p>each run's margin (negative: a constraint violated), "
            "the limit dashed red</p>" + png(fig))


def section_worst(records, extra):
    """one row per run with a column per parameter, and under it the command that replays it:
    ten runs of five parameters fit one screen at 1280 px"""
    by_run = {r["run"]: r for r in records}
    worst = [k for k in extra.get("worst", []) if k in by_run]
    if not worst:
        return "<h2>Worst runs</h2><p>no finished run</p>"
    keys = []
    for k in worst:
        keys += [p for p in by_run[k].get("parameters", {}) if p not in keys]
    # a long key may break after its dots
    head = "".join("<th>%s</th>" % esc(p).replace(".", ".<wbr>") for p in keys)
    rows = ['<tr><th class="l">rank</th><th>run</th><th class="l">status</th><th>margin</th>%s</tr>' % head]
    for rank, k in enumerate(worst, 1):
        r = by_run[k]
        status = esc(r["status"]) + (": " + esc(r["reason"]) if r.get("reason") else "")
        values = [r.get("parameters", {}).get(p, "") for p in keys]
        params = "".join(td(esc(v), as_number(v) is None) for v in values)
        rows.append('<tr class="run">%s%s%s%s%s</tr>' % (td(rank, True), td(k), td(status, True),
                                                         td(fmt(metric(r, "constraints.margin_min"))), params))
        cmd = extra.get("replay", {}).get(str(k), "")
        if cmd:
            rows.append('<tr class="replay"><td></td><td class="l" colspan="%d"><code>%s</code></td></tr>'
                        % (3 + len(keys), esc(cmd)))
    out = ("<h2>Worst runs</h2><p>by margin (a run that did not end ok counts as -1 at most), "
           "each with the command that replays it</p>")
    out += '<table class="worst">%s</table>' % "".join(rows)
    for k, path in sorted(extra.get("videos", {}).items(), key=lambda kv: worst.index(int(kv[0]))
                          if int(kv[0]) in worst else 0):
        out += '<p>run %s</p><video controls preload="metadata" src="%s"></video>' % (esc(k), esc(path))
    return out


def falsify_rows(f):
    rows = []
    for phase in ("search", "random"):
        p = f.get(phase) or {}
        params = "<br>".join("%s = %s" % (esc(k), esc(v)) for k, v in (p.get("parameters") or {}).items())
        rows.append([td(phase, True), td(fmt(p.get("margin"))), td(fmt(p.get("run"))), td(esc(p.get("status", "")), True),
                     td(fmt(p.get("simulations"))), td(fmt(p.get("violating"))), td(params, True)])
    return rows


def section_falsify(extra):
    path = extra.get("falsify")
    if not path or not os.path.exists(path):
        return "<h2>Falsification</h2><p>no falsification of this campaign (cablesim falsify FILE)</p>"
    f = read_json(path)
    header = ["phase", "worst margin", "run", "status", "simulations", "violating", "parameters"]
    return ("<h2>Falsification</h2><p>from <code>%s</code></p>" % esc(path) +
            table(header, falsify_rows(f)))


def section_timing(doc, records):
    rows = [[td("NMPC solves", True), cell(doc, "nmpc.solves")],
            [td("fallbacks", True), cell(doc, "nmpc.fallbacks.total")],
            [td("runs with fallbacks", True), cell(doc, "nmpc.fallbacks.runs_with_fallbacks")]]
    out = "<h2>Solve time and fallbacks</h2>" + table(["", "total"], rows)
    dist = []
    for k in ("solve_time_ms_median", "solve_time_ms_p99", "solve_time_ms_max", "wall_time", "real_time_factor"):
        base = "timing." + k
        dist.append([td(esc(k), True)] + [cell(doc, base + "." + s) for s in ("n", "p50", "p95", "max", "max_run")])
    out += table(["per run", "n", "median", "p95", "max", "run of max"], dist)
    p99 = [metric(r, "nmpc.time_ms.p99") for r in records]
    fb = [metric(r, "nmpc.fallbacks") for r in records]
    if any(math.isfinite(x) for x in p99):
        fig, axes = plt.subplots(1, 2, figsize=(WIDTH_IN, 2.8), squeeze=False)
        histogram(axes[0][0], p99, "solve time p99 per run (ms)", None)
        histogram(axes[0][1], fb, "fallbacks per run", None)
        fig.tight_layout()
        out += png(fig)
    return out


def page(folder, extra):
    doc = read_json(os.path.join(folder, "campaign.json"))
    records = read_records(folder)
    limits = limits_of(folder, records)
    body = "<h1>Campaign %s</h1><p>fingerprint <code>%s</code></p>" % (esc(doc.get("campaign", "")),
                                                                    esc(doc.get("fingerprint", "")))
    sections = [("summary", section_summary(doc, extra)), ("parameters", section_parameters(records, extra)),
                ("constraints", section_constraints(doc)), ("worst-values", section_histograms(records, limits)),
                ("margins", section_scatters(records)), ("worst-runs", section_worst(records, extra)),
                ("falsification", section_falsify(extra)), ("timing", section_timing(doc, records))]
    body += "".join('<section id="%s">%s</section>' % s for s in sections)
    return ('<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>cablesim campaign %s</title>'
            "<style>%s</style>%s</head><body>%s</body></html>\n"
            % (esc(doc.get("campaign", "")), STYLE, CHECK_SCRIPT, body))


def main(argv):
    parser = argparse.ArgumentParser(description="a campaign's report as one HTML file")
    parser.add_argument("folder")
    parser.add_argument("out")
    parser.add_argument("--extra", default="")
    args = parser.parse_args(argv)
    if not os.path.exists(os.path.join(args.folder, "campaign.json")):
        print("report: %s: no campaign.json (not a campaign folder)" % args.folder, file=sys.stderr)
        return 1
    extra = read_json(args.extra) if args.extra else {}
    text = page(args.folder, extra)
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
