#!/usr/bin/env python3
"""The paper's figures of cablesim runs, as PNG files (matplotlib, Agg backend).

usage: plots.py [--solve-time OUT.png] DIR [DIR ...]
       plots.py --bench BENCH.csv OUT.png

A DIR holding log.csv is a run: its figures go to DIR/plots/. A DIR without log.csv is
a set of runs (its subfolders holding log.csv): every run is plotted and the box plot of
NMPC solve time against the number of UAVs goes to DIR/plots/solve_time_vs_uavs.png.
--solve-time OUT.png draws that box plot over all the runs given.
--bench BENCH.csv OUT.png draws the box plots of the full control step and of the feedback
against the number of UAVs from the per-step timings of bench_nmpc --csv.

Figures of a run (each skipped, with a note on stderr, when its columns are missing):
  path_3d.png            3D path of the load CoM and the UAVs, load and cables every second
  load_states.png        load position, attitude, velocity, angular rate, with references
  reference_tracking.png reference against truth per axis: x, y, z and roll, pitch, yaw of the
                         load, each with its error (closed-loop runs: ref_px..ref_qz)
  tension_thrust.png     cable tensions and UAV thrusts, constraint limits dashed red
  interference.png       s_z (cable direction, load frame) and sigma, with their limits
  distances.png          UAV-to-cable distances d_ij with d_min
  uav_attitude.png       UAV roll, pitch, yaw (zyx Euler angles)
  uav_body_rates.png     UAV body rates

Inputs: log.csv (columns t, <body>_px.._wz with world positions, w x y z quaternions, world
velocities and world angular velocities, cable<i>_tension, uav<i>_rotor<k>, ref_px..ref_qz,
uav<i>_thrust, cable<i>_sz, cable<i>_sigma, dist_<i>_<j>, dist_min), nmpc.csv (time_ms, or
prepare_ms + feedback_ms, per solve), scenario.yaml (load shape, com_offset, attach points,
limits (or nmpc.constraints): tension [min, max], thrust [min, max], s_z_max, sigma_max, min_distance;
a constraint that is off is `false`).

Exit status: 0 when every run could be read, 1 otherwise, 2 for bad usage.
"""

import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

# UAV colours: the paper's magenta, purple, green and orange, then more
UAV_COLOURS = ["#d633b8", "#7f3fbf", "#2ca02c", "#ff8c1a",
               "#1f77b4", "#8c564b", "#17becf", "#bcbd22", "#7f7f7f", "#e377c2"]
LOAD_COLOUR = "#d62728"
LIMIT_STYLE = dict(color="red", linestyle="--", linewidth=1.2)
DPI = 120


def note(msg):
    print("plots: " + msg, file=sys.stderr)


def uav_colour(i):
    return UAV_COLOURS[i % len(UAV_COLOURS)]


# ------------------------------------------------------------------ data


def read_csv(path):
    """columns of a numeric CSV with a header row: {name: array}"""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        data = np.zeros((0, len(header)))
    return {name: data[:, i] for i, name in enumerate(header)}


def quat_to_rot(q):
    """rotation matrices (N, 3, 3), body to world, of quaternions (N, 4) w x y z"""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=1),
    ], axis=1)


def euler_zyx(q):
    """roll, pitch, yaw (rad) of quaternions (N, 4) w x y z; yaw unwrapped"""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1, 1))
    yaw = np.unwrap(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
    return roll, pitch, yaw


class Run:
    """one run folder: its log columns, scenario and constraint limits"""

    def __init__(self, folder):
        self.folder = folder
        self.name = os.path.basename(os.path.normpath(folder))
        self.log = read_csv(os.path.join(folder, "log.csv"))
        self.t = self.log.get("t", np.zeros(0))
        self.n_uavs = 0
        while self.has("uav%d_px" % self.n_uavs):
            self.n_uavs += 1
        self.scenario = {}
        path = os.path.join(folder, "scenario.yaml")
        if os.path.exists(path):
            with open(path) as f:
                self.scenario = yaml.safe_load(f) or {}
        else:
            note("%s: no scenario.yaml: no constraint limits, load drawn as a point" % self.name)
        # the safety limits the truth is judged by (older runs: the NMPC's bounds)
        nmpc = self.scenario.get("nmpc") or {}
        self.constraints = self.scenario.get("limits") or nmpc.get("constraints") or {}
        load = self.scenario.get("load") or {}
        self.com_offset = np.array(load.get("com_offset", [0, 0, 0]), dtype=float)
        shape = load.get("shape") or {}
        self.load_shape = shape.get("type")
        self.load_size = np.array(shape.get("size", [0, 0, 0]), dtype=float)
        uavs = self.scenario.get("uavs") or []
        self.attach = [np.array(u["attach"], dtype=float) for u in uavs if "attach" in u]

    def has(self, *names):
        return all(n in self.log for n in names)

    def stack(self, *names):
        return np.stack([self.log[n] for n in names], axis=1)

    def bounds(self, key):
        """(min, max) of a bounded constraint, None when off or absent"""
        v = self.constraints.get(key)
        if isinstance(v, (list, tuple)) and len(v) == 2:
            return float(v[0]), float(v[1])
        return None

    def value(self, key):
        v = self.constraints.get(key)
        if isinstance(v, bool) or v is None:
            return None
        return float(v)

    def body_rot(self, body):
        return quat_to_rot(self.stack(body + "_qw", body + "_qx", body + "_qy", body + "_qz"))

    def load_com(self):
        """load CoM position (world) and velocity (world)"""
        p = self.stack("load_px", "load_py", "load_pz")
        v = self.stack("load_vx", "load_vy", "load_vz") if self.has("load_vx") else None
        if not self.has("load_qw") or not np.any(self.com_offset):
            return p, v
        c = np.einsum("nij,j->ni", self.body_rot("load"), self.com_offset)
        if v is not None and self.has("load_wx"):
            v = v + np.cross(self.stack("load_wx", "load_wy", "load_wz"), c)
        return p + c, v

    def every_second(self):
        """row indices nearest to t = 0, 1, 2, ... s"""
        if len(self.t) == 0:
            return []
        return sorted({int(np.argmin(np.abs(self.t - s))) for s in range(int(self.t[-1]) + 1)})


def save(fig, run, name):
    return save_to(fig, os.path.join(run.folder, "plots", name))


def save_to(fig, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def skip(run, figure, what):
    note("%s: no %s in log.csv: %s not written" % (run.name, what, figure))


def limit_lines(ax, values):
    for v in values:
        if v is not None and math.isfinite(v):
            ax.axhline(v, **LIMIT_STYLE)


# ------------------------------------------------------------------ figures


def load_outline(run, p, R):
    """edges (list of (2, 3) arrays) of the load's shape at pose p, R (world)"""
    size = run.load_size
    if run.load_shape == "box" and np.all(size > 0):
        h = 0.5 * size
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
        edges = [(a, b) for a in range(8) for b in range(a + 1, 8)
                 if bin(a ^ b).count("1") == 1]
        w = p + corners @ R.T
        return [np.array([w[a], w[b]]) for a, b in edges]
    if run.load_shape in ("cylinder", "sphere") and size[0] > 0:
        r = 0.5 * size[0]
        s = np.linspace(0, 2 * np.pi, 33)
        ring = np.stack([r * np.cos(s), r * np.sin(s), 0 * s], axis=1)
        out = []
        if run.load_shape == "cylinder":
            for z in (-0.5 * size[2], 0.5 * size[2]):
                out.append(p + (ring + [0, 0, z]) @ R.T)
        else:
            for perm in ([0, 1, 2], [0, 2, 1], [2, 0, 1]):
                out.append(p + ring[:, perm] @ R.T)
        return out
    return []


def fig_path_3d(run):
    if not run.has("load_px", "load_py", "load_pz"):
        return skip(run, "path_3d.png", "load_px..load_pz")
    com, _ = run.load_com()
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    ax.plot(com[:, 0], com[:, 1], com[:, 2], color=LOAD_COLOUR, linewidth=2, label="load CoM")
    uav = [run.stack("uav%d_px" % i, "uav%d_py" % i, "uav%d_pz" % i) for i in range(run.n_uavs)]
    for i, p in enumerate(uav):
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=uav_colour(i), linewidth=1.2, label="UAV %d" % (i + 1))
    # the load and its cables every second
    origin = run.stack("load_px", "load_py", "load_pz")
    R = run.body_rot("load") if run.has("load_qw") else None
    for k in run.every_second():
        Rk = R[k] if R is not None else np.eye(3)
        for e in load_outline(run, origin[k], Rk):
            ax.plot(e[:, 0], e[:, 1], e[:, 2], color="0.3", linewidth=0.8)
        for i, p in enumerate(uav):
            a = origin[k] + Rk @ run.attach[i] if i < len(run.attach) else origin[k]
            ax.plot([p[k, 0], a[0]], [p[k, 1], a[1]], [p[k, 2], a[2]], color="0.45",
                    linestyle="--", linewidth=0.7)
    pts = np.concatenate([com] + uav)
    lo, hi = np.nanmin(pts, axis=0), np.nanmax(pts, axis=0)
    centre, half = 0.5 * (lo + hi), 0.5 * max(np.max(hi - lo), 1.0)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))  # equal scales: shapes undistorted
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("3D path of the load and the UAVs (load every second)")
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    return save(fig, run, "path_3d.png")


def fig_load_states(run):
    need = ["load_p%s" % c for c in "xyz"] + ["load_q%s" % c for c in "wxyz"] + \
           ["load_v%s" % c for c in "xyz"] + ["load_w%s" % c for c in "xyz"]
    if not run.has(*need):
        return skip(run, "load_states.png", "load pose and velocity columns")
    com, vel = run.load_com()
    q = run.stack("load_qw", "load_qx", "load_qy", "load_qz")
    R = run.body_rot("load")
    w_load = np.einsum("nji,nj->ni", R, run.stack("load_wx", "load_wy", "load_wz"))
    has_ref = run.has("ref_px", "ref_py", "ref_pz", "ref_qw", "ref_qx", "ref_qy", "ref_qz")
    if not has_ref:
        note("%s: no ref_px..ref_qz in log.csv: load_states.png without references" % run.name)
    fig, axes = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    colours = ["C0", "C1", "C2", "C3"]
    for j, c in enumerate("xyz"):
        axes[0].plot(run.t, com[:, j], color=colours[j], label=c)
        if has_ref:
            axes[0].plot(run.t, run.log["ref_p" + c], color=colours[j], linestyle="--")
    axes[0].set_ylabel("position [m]")
    if has_ref:
        qr = run.stack("ref_qw", "ref_qx", "ref_qy", "ref_qz")
        # q and -q are one attitude: show the reference on the load's side
        qr = qr * np.sign(np.sum(qr * q, axis=1, keepdims=True) + 1e-12)
    for j, c in enumerate("wxyz"):
        axes[1].plot(run.t, q[:, j], color=colours[j], label="q" + c)
        if has_ref:
            axes[1].plot(run.t, qr[:, j], color=colours[j], linestyle="--")
    axes[1].set_ylabel("attitude (quaternion)")
    for j, c in enumerate("xyz"):
        axes[2].plot(run.t, vel[:, j], color=colours[j], label="v" + c)
    axes[2].set_ylabel("velocity [m/s]")
    for j, c in enumerate("xyz"):
        axes[3].plot(run.t, w_load[:, j], color=colours[j], label="$\\omega_%s$" % c)
    axes[3].set_ylabel("angular rate, load frame [rad/s]")
    axes[3].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=4)
    axes[0].set_title("load states (dashed: reference)")
    fig.tight_layout()
    return save(fig, run, "load_states.png")


def fig_reference_tracking(run):
    need = ["load_p%s" % c for c in "xyz"] + ["load_q%s" % c for c in "wxyz"] + \
           ["ref_p%s" % c for c in "xyz"] + ["ref_q%s" % c for c in "wxyz"]
    if not run.has(*need):
        return skip(run, "reference_tracking.png", "load pose or ref_px..ref_qz")
    com, _ = run.load_com()
    pr = run.stack("ref_px", "ref_py", "ref_pz")
    # zyx angles in degrees; yaw of both unwrapped, the reference's moved by whole
    # turns next to the load's
    att = np.degrees(np.stack(euler_zyx(run.stack("load_qw", "load_qx", "load_qy", "load_qz")), axis=1))
    atr = np.degrees(np.stack(euler_zyx(run.stack("ref_qw", "ref_qx", "ref_qy", "ref_qz")), axis=1))
    if len(att):
        atr[:, 2] += 360.0 * np.round((att[0, 2] - atr[0, 2]) / 360.0)
    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    rows = [(com, pr, "xyz", "%s [m]", "load position"),
            (att, atr, ("roll", "pitch", "yaw"), "%s [deg]", "load attitude (zyx)")]
    for col, (truth, ref, names, unit, title) in enumerate(rows):
        for j, name in enumerate(names):
            ax = axes[j, col]
            ax.plot(run.t, truth[:, j], color="C0", label="truth")
            ax.plot(run.t, ref[:, j], color="k", linestyle="--", label="reference")
            ax.set_ylabel(unit % name)
            # the error (truth - reference) on a second axis
            ex = ax.twinx()
            ex.plot(run.t, truth[:, j] - ref[:, j], color="C3", linewidth=0.8, label="error")
            ex.set_ylabel(unit % "error", color="C3")
            ex.tick_params(axis="y", colors="C3")
            ax.grid(True, alpha=0.3)
        axes[0, col].set_title(title)
        axes[2, col].set_xlabel("t [s]")
    axes[0, 0].legend(loc="upper left", fontsize=8)
    fig.suptitle("%s: reference (dashed) against truth, error in red" % run.name)
    fig.tight_layout()
    return save(fig, run, "reference_tracking.png")


def fig_tension_thrust(run):
    tension = ["cable%d_tension" % i for i in range(run.n_uavs)]
    if run.n_uavs == 0 or not run.has(*tension):
        return skip(run, "tension_thrust.png", "cable<i>_tension")
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for i in range(run.n_uavs):
        axes[0].plot(run.t, run.log[tension[i]], color=uav_colour(i), label="cable %d" % (i + 1))
    limit_lines(axes[0], run.bounds("tension") or [])
    axes[0].set_ylabel("tension [N]")
    thrust_cols = ["uav%d_thrust" % i for i in range(run.n_uavs)]
    if run.has(*thrust_cols):
        thrust = [run.log[c] for c in thrust_cols]
    else:
        note("%s: no uav<i>_thrust in log.csv: thrust = sum of rotor thrusts" % run.name)
        thrust = [sum(run.log.get("uav%d_rotor%d" % (i, k), 0 * run.t) for k in range(4))
                  for i in range(run.n_uavs)]
    for i, f in enumerate(thrust):
        axes[1].plot(run.t, f, color=uav_colour(i), label="UAV %d" % (i + 1))
    limit_lines(axes[1], run.bounds("thrust") or [])
    axes[1].set_ylabel("collective thrust [N]")
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=min(run.n_uavs, 5))
    axes[0].set_title("cable tensions and UAV thrusts (dashed red: constraints)")
    fig.tight_layout()
    return save(fig, run, "tension_thrust.png")


def fig_interference(run):
    sz = ["cable%d_sz" % i for i in range(run.n_uavs)]
    sigma = ["cable%d_sigma" % i for i in range(run.n_uavs)]
    if run.n_uavs == 0 or not run.has(*(sz + sigma)):
        return skip(run, "interference.png", "cable<i>_sz and cable<i>_sigma")
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for i in range(run.n_uavs):
        axes[0].plot(run.t, run.log[sz[i]], color=uav_colour(i), label="cable %d" % (i + 1))
        axes[1].plot(run.t, run.log[sigma[i]], color=uav_colour(i), label="UAV %d" % (i + 1))
    limit_lines(axes[0], [run.value("s_z_max")])
    limit_lines(axes[1], [run.value("sigma_max")])
    axes[0].set_ylabel("$s^L_{i,z}$")
    axes[1].set_ylabel("$\\sigma_i$ [N]")
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=min(run.n_uavs, 5))
    axes[0].set_title("cable-load and cable-UAV interference (dashed red: constraints)")
    fig.tight_layout()
    return save(fig, run, "interference.png")


def fig_distances(run):
    pairs = [(i, j) for i in range(run.n_uavs) for j in range(run.n_uavs)
             if i != j and run.has("dist_%d_%d" % (i, j))]
    if not pairs and not run.has("dist_min"):
        return skip(run, "distances.png", "dist_<i>_<j> or dist_min")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, j in pairs:
        ax.plot(run.t, run.log["dist_%d_%d" % (i, j)], color=uav_colour(i), linewidth=1,
                label="UAV %d to cable %d" % (i + 1, j + 1))
    if not pairs:
        ax.plot(run.t, run.log["dist_min"], color="k", label="smallest")
    limit_lines(ax, [run.value("min_distance")])
    ax.set_ylabel("UAV-to-cable distance [m]")
    ax.set_xlabel("t [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=6, ncol=max(1, run.n_uavs - 1))
    ax.set_title("distances between UAVs and the other cables (dashed red: $d_{min}$)")
    fig.tight_layout()
    return save(fig, run, "distances.png")


def uav_quats(run):
    cols = [["uav%d_q%s" % (i, c) for c in "wxyz"] for i in range(run.n_uavs)]
    if run.n_uavs == 0 or not all(run.has(*c) for c in cols):
        return None
    return [run.stack(*c) for c in cols]


def fig_uav_attitude(run):
    quats = uav_quats(run)
    if quats is None:
        return skip(run, "uav_attitude.png", "uav<i>_qw..qz")
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for i, q in enumerate(quats):
        for ax, angle in zip(axes, euler_zyx(q)):
            ax.plot(run.t, np.degrees(angle), color=uav_colour(i), label="UAV %d" % (i + 1))
    for ax, name in zip(axes, ["roll", "pitch", "yaw"]):
        ax.set_ylabel(name + " [deg]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=min(run.n_uavs, 5))
    axes[2].set_xlabel("t [s]")
    axes[0].set_title("UAV attitudes (zyx Euler angles)")
    fig.tight_layout()
    return save(fig, run, "uav_attitude.png")


def fig_uav_body_rates(run):
    quats = uav_quats(run)
    rates = [["uav%d_w%s" % (i, c) for c in "xyz"] for i in range(run.n_uavs)]
    if quats is None or not all(run.has(*r) for r in rates):
        return skip(run, "uav_body_rates.png", "uav<i>_qw..qz and uav<i>_wx..wz")
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for i, q in enumerate(quats):
        body = np.einsum("nji,nj->ni", quat_to_rot(q), run.stack(*rates[i]))
        for j, ax in enumerate(axes):
            ax.plot(run.t, body[:, j], color=uav_colour(i), label="UAV %d" % (i + 1))
    for ax, name in zip(axes, ["$\\omega_x$", "$\\omega_y$", "$\\omega_z$"]):
        ax.set_ylabel(name + " body [rad/s]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=min(run.n_uavs, 5))
    axes[2].set_xlabel("t [s]")
    axes[0].set_title("UAV body rates")
    fig.tight_layout()
    return save(fig, run, "uav_body_rates.png")


RUN_FIGURES = [fig_path_3d, fig_load_states, fig_reference_tracking, fig_tension_thrust,
               fig_interference, fig_distances, fig_uav_attitude, fig_uav_body_rates]


def solve_times(run):
    """NMPC solve times of a run (ms), None without nmpc.csv"""
    path = os.path.join(run.folder, "nmpc.csv")
    if not os.path.exists(path):
        return None
    log = read_csv(path)
    if "time_ms" in log:
        return log["time_ms"]
    if "prepare_ms" in log and "feedback_ms" in log:
        return log["prepare_ms"] + log["feedback_ms"]
    note("%s: nmpc.csv has no time_ms (or prepare_ms and feedback_ms)" % run.name)
    return None


def box_plot_by_uavs(ax, by_n, ylabel, title):
    """box plot of {number of UAVs: times (ms)} on a log axis"""
    counts = sorted(by_n)
    ax.boxplot([by_n[n] for n in counts], labels=[str(n) for n in counts],
               showfliers=True, flierprops=dict(markersize=2))
    ax.set_yscale("log")
    ax.set_xlabel("number of UAVs")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", axis="y", alpha=0.3)
    ax.set_title(title)


def fig_bench(csv_path, path):
    """full step and feedback time against the number of UAVs (bench_nmpc --csv)"""
    log = read_csv(csv_path)
    missing = [c for c in ("uavs", "nodes", "step_ms", "feedback_ms") if c not in log]
    if missing:
        note("%s: no column %s" % (csv_path, ", ".join(missing)))
        return None
    if not len(log["uavs"]):
        note("%s: no timed steps" % csv_path)
        return None
    nodes = sorted(set(int(v) for v in log["nodes"]))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, col, what in ((axes[0], "step_ms", "full control step"),
                          (axes[1], "feedback_ms", "feedback (measurement to command)")):
        by_n = {int(n): log[col][log["uavs"] == n] for n in sorted(set(log["uavs"]))}
        box_plot_by_uavs(ax, by_n, what + " [ms]",
                         "NMPC %s, N = %s" % (what.split(" (")[0], "/".join(map(str, nodes))))
    # the deadline of a real-time loop: the control period
    rates = sorted(set(float(v) for v in log["rate_hz"])) if "rate_hz" in log else []
    if len(rates) == 1 and rates[0] > 0:
        period = 1e3 / rates[0]
        axes[0].axhline(period, ls="--", lw=1, color="tab:red",
                        label="control period, %g ms" % period)
        axes[0].legend(loc="upper left")
    fig.tight_layout()
    return save_to(fig, path)


def fig_solve_time(runs, path):
    by_n = {}
    for run in runs:
        ms = solve_times(run)
        if ms is None:
            note("%s: no NMPC solve times: left out of %s" % (run.name, os.path.basename(path)))
            continue
        ms = ms[np.isfinite(ms) & (ms > 0)]
        if len(ms):
            by_n.setdefault(run.n_uavs, []).append(ms)
    if not by_n:
        note("no run has NMPC solve times: %s not written" % path)
        return None
    fig, ax = plt.subplots(figsize=(7, 4.5))
    box_plot_by_uavs(ax, {n: np.concatenate(v) for n, v in by_n.items()}, "NMPC solve time [ms]",
                     "NMPC solve time against the number of UAVs")
    fig.tight_layout()
    return save_to(fig, path)


# ------------------------------------------------------------------ main


def plot_run(folder):
    """every figure of one run; the Run, or None if it cannot be read"""
    try:
        run = Run(folder)
    except (OSError, ValueError, yaml.YAMLError) as e:
        note("%s: cannot read the run: %s" % (folder, e))
        return None
    for figure in RUN_FIGURES:
        figure(run)
    return run


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--solve-time", metavar="OUT.png",
                        help="box plot of NMPC solve time against the number of UAVs over all runs")
    parser.add_argument("--bench", nargs=2, metavar=("BENCH.csv", "OUT.png"),
                        help="step and feedback times of bench_nmpc --csv against the number of UAVs")
    parser.add_argument("dirs", nargs="*", metavar="DIR", help="run folder or folder of runs")
    args = parser.parse_args(argv)
    if args.bench:
        if args.dirs or args.solve_time:
            parser.error("--bench takes no run folders")
        try:
            return 0 if fig_bench(*args.bench) else 1
        except (OSError, ValueError) as e:
            note("%s: %s" % (args.bench[0], e))
            return 1
    if not args.dirs:
        parser.error("no run folder given")
    ok = True
    every_run = []
    for d in args.dirs:
        if os.path.exists(os.path.join(d, "log.csv")):
            run = plot_run(d)
            ok = ok and run is not None
            every_run += [run] if run else []
            continue
        subs = sorted(os.path.join(d, s) for s in os.listdir(d)) if os.path.isdir(d) else []
        subs = [s for s in subs if os.path.exists(os.path.join(s, "log.csv"))]
        if not subs:
            note("%s: neither a run (no log.csv) nor a folder of runs" % d)
            ok = False
            continue
        runs = [plot_run(s) for s in subs]
        ok = ok and all(r is not None for r in runs)
        runs = [r for r in runs if r is not None]
        every_run += runs
        fig_solve_time(runs, os.path.join(d, "plots", "solve_time_vs_uavs.png"))
    if args.solve_time:
        fig_solve_time(every_run, args.solve_time)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
