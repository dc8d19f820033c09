"""Python controllers for the tests: one holding every UAV where it is (the
constant command of the lockstep bench too), and bad ones, each going wrong
at its fourth step (step 3): raising, returning NaN, the wrong shape, the
wrong dtype, a list."""
import numpy as np


class Hold:
    """every UAV commanded to where it was at the first step"""

    def __init__(self, info):
        self.n = info["uavs"]
        self.cmd = None

    def step(self, obs):
        if self.cmd is None:
            self.cmd = np.zeros((self.n, 12))
            self.cmd[:, 0:3] = obs["uav_p"]
        return self.cmd


class _Bad(Hold):
    def step(self, obs):
        cmd = super().step(obs)
        return self.wrong(cmd) if obs["step"] == 3 else cmd


class Raises(_Bad):
    def wrong(self, cmd):
        raise RuntimeError("the controller gave up")


class Nan(_Bad):
    def wrong(self, cmd):
        c = cmd.copy()
        c[2, 4] = np.nan
        return c


class WrongShape(_Bad):
    def wrong(self, cmd):
        return cmd[:, :9]


class WrongDtype(_Bad):
    def wrong(self, cmd):
        return cmd.astype(np.float32)


class List(_Bad):
    def wrong(self, cmd):
        return cmd.tolist()


class LevelHover:
    """attitude mode: every UAV level, with the thrust of its weight and its share of the load's"""

    def __init__(self, info):
        g = -info["gravity"][2]
        share = info["load_mass"] / info["uavs"]
        self.cmd = np.zeros((info["uavs"], 8))
        self.cmd[:, 0] = (np.asarray(info["uav_mass"]) + share) * g
        self.cmd[:, 1] = 1.0  # q = (1, 0, 0, 0)

    def step(self, obs):
        return self.cmd
