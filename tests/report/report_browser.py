#!/usr/bin/env python3
"""The campaign report in a real browser: a tiny campaign, its report with one video, opened
in headless Chromium. Every image must load (the page's own script marks the body), every
number of a table must be campaign.json's, nothing may come from the network, every section
has its id (report.html#worst-runs) and every worst run its replay command, and a
screenshot of the first screen stays in the output folder.

usage: report_browser.py CABLESIM CAMPAIGN_FILE OUT_DIR
"""

import html.parser
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--window-size=1280,1000"]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, timeout=300):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout)
    if p.returncode != 0:
        fail("%s exited %d:\n%s" % (" ".join(cmd), p.returncode, p.stdout))
    return p.stdout


def chromium(*args):
    exe = shutil.which("chromium")
    if not exe:
        fail("chromium is not installed (tools/setup.sh installs it)")
    profile = tempfile.mkdtemp(prefix="cablesim_chromium_")
    try:
        p = subprocess.run([exe] + CHROMIUM_FLAGS + ["--user-data-dir=" + profile] + list(args),
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    if p.returncode != 0:
        fail("chromium exited %d:\n%s" % (p.returncode, p.stderr[-2000:]))
    return p.stdout


class Cells(html.parser.HTMLParser):
    """every <td data-key=...>: (key, scale, text); and the body's attributes"""

    def __init__(self):
        super().__init__()
        self.cells, self.body, self.current = [], {}, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "body":
            self.body = a
        if tag == "td" and "data-key" in a:
            self.current = [a["data-key"], float(a.get("data-scale", "1")), ""]

    def handle_data(self, data):
        if self.current is not None:
            self.current[2] += data

    def handle_endtag(self, tag):
        if tag == "td" and self.current is not None:
            self.cells.append(tuple(self.current))
            self.current = None


def value_at(doc, key):
    for part in key.split("."):
        doc = doc[part]
    return doc


def check_cell(doc, key, scale, text):
    want = value_at(doc, key)
    text = text.strip()
    if want is None:
        if text != "\u2014":
            fail("%s: campaign.json has null, the table shows '%s'" % (key, text))
        return
    got = float(text) / scale
    if not math.isclose(got, want, rel_tol=1e-3, abs_tol=1e-9):
        fail("%s: campaign.json has %r, the table shows '%s'" % (key, want, text))


def check_tables(doc, dom):
    cells = Cells()
    cells.feed(dom)
    for key, scale, text in cells.cells:
        check_cell(doc, key, scale, text)
    keys = {c[0] for c in cells.cells}
    needed = ["runs", "finished", "missing", "success.rate", "nmpc.fallbacks.total"]
    for c in ("tension", "thrust", "s_z", "sigma", "distance"):
        needed += ["constraints.%s.violated.%s" % (c, f) for f in ("count", "of", "rate", "ci95_low", "ci95_high")]
    missing = [k for k in needed if k not in keys]
    if missing:
        fail("the tables lack " + ", ".join(missing))
    return cells


def main(cablesim, campaign_file, out):
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    folder = os.path.join(out, "campaign")
    run([cablesim, "campaign", campaign_file, "--out", folder, "--jobs", "2"])
    report = os.path.join(out, "report.html")
    log = run([cablesim, "report", folder, "--out", report, "--videos", "1"])
    text = open(report).read()
    if re.search(r"(src|href)=\"(https?:)?//", text):
        fail("the report loads something from the network")
    sections = ["summary", "parameters", "constraints", "worst-values", "margins", "worst-runs", "falsification",
                "timing"]
    lacking = [s for s in sections if '<section id="%s">' % s not in text]
    if lacking:
        fail("the report lacks the sections " + ", ".join(lacking))
    if text.count('<tr class="run">') != 4 or text.count('<tr class="replay">') != 4:
        fail("the worst runs table should hold the 4 runs, each with its replay command")
    n_images = text.count("<img ")
    videos = re.findall(r'<video [^>]*src="([^"]+)"', text)
    if n_images < 3 or len(videos) != 1 or not os.path.getsize(os.path.join(out, videos[0])):
        fail("expected at least 3 images and 1 video, found %d and %s" % (n_images, videos))
    url = "file://" + os.path.abspath(report)
    cells = check_tables(json.load(open(os.path.join(folder, "campaign.json"))),
                         chromium("--virtual-time-budget=5000", "--dump-dom", url))
    if cells.body.get("data-images") != "%d images, 0 broken" % n_images:
        fail("images in the browser: %r, expected %d images, 0 broken" % (cells.body.get("data-images"), n_images))
    shot = os.path.join(out, "screenshot.png")
    chromium("--screenshot=" + shot, url)
    if not os.path.exists(shot) or open(shot, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
        fail("no screenshot written")
    print("%s; report %d kB, %d images loaded, %d table numbers checked, screenshot %s"
          % (log.strip().splitlines()[-1], os.path.getsize(report) // 1024, n_images, len(cells.cells), shot))
    print("report checked in the browser")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        print(__doc__)
        sys.exit(2)
    main(*sys.argv[1:])
