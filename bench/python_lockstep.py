"""The Python lockstep loop's cost: what stepping a run from Python adds per
control step over the same loop stepped from C++, both with one constant
command (every UAV held where it starts), in interleaved pairs; and the PD
controller of examples/python/pd_controller.py against real time.

    PYTHONPATH=build/python python3 bench/python_lockstep.py [--pairs 5] [--duration 5]

Per control step (wall time from a tick to the next: 10 physics steps of the
paper's 4-UAV scenario at 1 kHz, the inner loops, the logs; for Python also
the observation and the command crossing): median and p90 of every pair's
steps; the overhead is Python's minus C++'s, per pair, then its median.
Timings are not asserted anywhere (docs/python.md quotes a run).
"""
import argparse
import os
import pathlib
import statistics
import sys
import tempfile
import time

import numpy as np

import cablesim

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples" / "python"))
import pd_controller  # noqa: E402


def quantile(xs, q):
    return float(np.quantile(np.asarray(xs), q))


def python_times(s, out, command):
    """per control step of the lockstep loop stepped from Python (s)"""
    sim = cablesim.Simulation(s, out_dir=out)
    obs = sim.reset()
    times = []
    while obs is not None:
        t0 = time.perf_counter()
        obs = sim.step(command)
        times.append(time.perf_counter() - t0)
    sim.close()
    return times


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--duration", type=float, default=5.0)
    a = ap.parse_args()
    paper = ROOT / "scenarios" / "paper_4uav.yaml"
    s = cablesim.load_scenario(paper, overrides={"duration": a.duration, "video.enabled": False})
    with tempfile.TemporaryDirectory() as tmp:
        # the constant command: every UAV where it starts
        first = cablesim.Simulation(s, out_dir=os.path.join(tmp, "first"))
        obs = first.reset()
        command = np.zeros((s.uavs, 12))
        command[:, 0:3] = obs["uav_p"]
        first.close()
        rows = []
        for k in range(a.pairs):
            cpp = cablesim._cablesim._constant_command_times(s, os.path.join(tmp, f"cpp{k}"), command)
            py = python_times(s, os.path.join(tmp, f"py{k}"), command)
            rows.append((statistics.median(cpp), quantile(cpp, 0.9), statistics.median(py), quantile(py, 0.9)))
        print("constant command, per control step (µs): C++ median / p90, Python median / p90, overhead median / p90")
        for c50, c90, p50, p90 in rows:
            print(f"  {c50 * 1e6:8.1f} / {c90 * 1e6:8.1f}   {p50 * 1e6:8.1f} / {p90 * 1e6:8.1f}   "
                  f"{(p50 - c50) * 1e6:7.1f} / {(p90 - c90) * 1e6:7.1f}")
        med = [statistics.median(r[k] for r in rows) for k in range(4)]
        print(f"medians of the {a.pairs} pairs (µs): C++ {med[0] * 1e6:.1f} / {med[1] * 1e6:.1f}, "
              f"Python {med[2] * 1e6:.1f} / {med[3] * 1e6:.1f}")
        over50 = statistics.median(p50 - c50 for c50, _, p50, _ in rows)
        over90 = statistics.median(p90 - c90 for _, c90, _, p90 in rows)
        print(f"overhead of the Python loop per step, median of {a.pairs} pairs: median {over50 * 1e6:.1f} µs, "
              f"p90 {over90 * 1e6:.1f} µs")

        # the PD controller through the lockstep loop, the whole paper manoeuvre
        full = cablesim.load_scenario(paper, overrides={"video.enabled": False})
        sim = cablesim.Simulation(full, out_dir=os.path.join(tmp, "pd"))
        ctl = pd_controller.PdController(sim.info)
        wall0 = time.perf_counter()
        obs = sim.reset()
        ticks, ctl_times = [], []
        while obs is not None:
            t0 = time.perf_counter()
            cmd = ctl.step(obs)
            t1 = time.perf_counter()
            obs = sim.step(cmd)
            ticks.append(time.perf_counter() - t0)
            ctl_times.append(t1 - t0)
        wall = time.perf_counter() - wall0
        summary = sim.close()
        period = 1.0 / sim.info["rate"]
        print(f"PD controller, 100 Hz, 1 kHz physics, 4 UAVs, {full.duration:.0f} s simulated in {wall:.2f} s "
              f"({full.duration / wall:.1f} x real time), status {summary['status']}")
        print(f"  per control step (period {period * 1e3:.0f} ms): median {statistics.median(ticks) * 1e3:.3f} ms, "
              f"p90 {quantile(ticks, 0.9) * 1e3:.3f} ms; the controller's step alone: median "
              f"{statistics.median(ctl_times) * 1e6:.0f} µs, p90 {quantile(ctl_times, 0.9) * 1e6:.0f} µs")


if __name__ == "__main__":
    main()
