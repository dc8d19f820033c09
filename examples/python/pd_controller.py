"""A PD controller of the load's pose written in Python, flown two ways.

Each UAV holds a point above its cable's attach point on the reference pose
(its cable tilted outward by `tilt`), the reference itself approached through
a critically damped filter (natural frequency `wn`, so that a set point far
away is reached without saturating the rotors); the load's position error
adds a PD term to every UAV's acceleration, and each UAV's cable force is fed
forward (its share of the load's weight along its measured cable). The UAVs'
inner loops fly the commands in position mode.

As a scenario's controller (cablesim run, campaigns, videos):

    controller: {type: python, module: pd_controller, class: PdController,
                 path: ../examples/python}

Through the lockstep loop, from the repository's top folder:

    PYTHONPATH=build/python python3 examples/python/pd_controller.py scenarios/paper_4uav.yaml --out out/pd
"""
import argparse
import math
import sys

import numpy as np


def quat_rot(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def slerp(a, b, s):
    """the rotation a fraction s of the way from a to b (unit quaternions, w x y z)"""
    if np.dot(a, b) < 0:
        b = -b
    d = min(1.0, float(np.dot(a, b)))
    theta = math.acos(d)
    if theta < 1e-9:
        return b.copy()
    q = (math.sin((1 - s) * theta) * a + math.sin(s * theta) * b) / math.sin(theta)
    return q / np.linalg.norm(q)


class PdController:
    def __init__(self, info, wn=0.9, attitude_tau=1.5, kp=1.0, kd=1.5, tilt=math.radians(20)):
        self.n = info["uavs"]
        self.dt = 1.0 / info["rate"]
        self.attach = np.asarray(info["attach"])          # load frame, from the CoM (m)
        self.length = np.asarray(info["cable_length"])    # m
        self.share = info["load_mass"] * -info["gravity"][2] / self.n   # N, each cable's share of the weight
        self.wn, self.tau, self.kp, self.kd, self.tilt = wn, attitude_tau, kp, kd, tilt
        self.p = self.v = self.q = None

    def step(self, obs):
        if self.p is None:
            # the filter starts where the load is, at rest
            self.p, self.v, self.q = obs["load_p"].copy(), np.zeros(3), obs["load_q"].copy()
        # the filtered reference: position through a critically damped filter, attitude by slerp
        a = self.wn ** 2 * (obs["ref_p"][0] - self.p) - 2 * self.wn * self.v
        self.v = self.v + a * self.dt
        self.p = self.p + self.v * self.dt
        self.q = slerp(self.q, obs["ref_q"][0], 1 - math.exp(-self.dt / self.tau))
        # the load's PD on the filtered position, shared by every UAV
        a_load = a + self.kp * (self.p - obs["load_p"]) + self.kd * (self.v - obs["load_v"])
        R = quat_rot(self.q)
        cmd = np.zeros((self.n, 12))
        for i in range(self.n):
            arm = R @ self.attach[i]
            out = np.array([arm[0], arm[1], 0.0])
            out = out / np.linalg.norm(out) if np.linalg.norm(out) > 1e-9 else out
            up = math.cos(self.tilt) * np.array([0.0, 0.0, 1.0]) + math.sin(self.tilt) * out
            cmd[i, 0:3] = self.p + arm + self.length[i] * up
            cmd[i, 3:6] = self.v
            cmd[i, 6:9] = a_load
            s = obs["cable_s"][i]
            cmd[i, 9:12] = self.share / max(0.3, -s[2]) * s
        return cmd


def fly(scenario, out_dir=None, controller=None):
    """Flies the scenario through the lockstep loop with the PD controller;
    returns the run's summary."""
    import cablesim
    sim = cablesim.Simulation(scenario, out_dir=out_dir)
    ctl = controller or PdController(sim.info)
    obs = sim.reset()
    while obs is not None:
        obs = sim.step(ctl.step(obs))
    return sim.close()


def main():
    import cablesim
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenario")
    ap.add_argument("--out", default=None, help="run folder (default: a temporary one)")
    ap.add_argument("--set", action="append", default=[], help="key.path=value, as cablesim run --set")
    a = ap.parse_args()
    overrides = dict(kv.split("=", 1) for kv in a.set)
    s = cablesim.load_scenario(a.scenario, overrides=overrides)
    summary = fly(s, a.out)
    e = summary["tracking"]
    print(f"{s.name}: {summary['status']}, tracking {json_short(e)}")
    return 0 if summary["status"] == "ok" else 1


def json_short(e):
    return ", ".join(f"{k}: {v}" for k, v in e.items() if not isinstance(v, dict))


if __name__ == "__main__":
    sys.exit(main())
