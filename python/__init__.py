"""cablesim from Python: load a scenario with the command line's checks, run
it and get its summary as a dict, run a campaign.

    import cablesim
    s = cablesim.load_scenario("scenarios/paper_4uav.yaml", overrides={"duration": 2})
    summary = cablesim.run(s)                 # the summary.json of the run, as a dict
    result = cablesim.campaign("campaigns/compare_controllers.yaml", "out/c", jobs=2,
                               overrides={"runs": 4})   # its campaign.json

    sim = cablesim.Simulation(s, out_dir="out/lockstep")   # the lockstep loop
    obs = sim.reset()
    while obs is not None:
        obs = sim.step(command_of(obs))        # float64 (uavs, 12) in position mode
    summary = sim.close()                      # the run folder written
"""
import json
import os
import shutil
import subprocess
import tempfile

from . import _cablesim
from ._cablesim import Scenario, mujoco_version
from ._paths import cablesim_program


class ScenarioError(ValueError):
    """A bad scenario or campaign: the file, line and column (1-based, 0 when
    the file itself is at fault) and the key path it names."""

    def __init__(self, message, file="", line=0, column=0, key=""):
        super().__init__(message)
        self.file, self.line, self.column, self.key = file, line, column, key


_cablesim._set_error_type(ScenarioError)


def load_scenario(path, overrides=None):
    """The scenario of a file, every default filled in and checked;
    overrides: {"key.path": value} as --set gives them. Raises ScenarioError."""
    return _cablesim._load_scenario(os.fspath(path), dict(overrides or {}))


def load_string(text, name="scenario.yaml", overrides=None):
    """The scenario of YAML text (name: what errors call it)."""
    return _cablesim._load_string(text, name, dict(overrides or {}))


def run(scenario, out_dir=None, video=False):
    """Runs the scenario into out_dir (None: a temporary folder, removed
    afterwards) and returns its summary as a dict. video: renders the run's
    video.mp4 into out_dir afterwards, as `cablesim render OUT_DIR` does (it
    needs an out_dir); RuntimeError if the rendering fails."""
    if video and out_dir is None:
        raise ValueError("cablesim.run(video=True) needs an out_dir to write video.mp4 into")
    if out_dir is None:
        with tempfile.TemporaryDirectory(prefix="cablesim_") as tmp:
            return _cablesim._run(scenario, os.path.join(tmp, "run"))
    summary = _cablesim._run(scenario, os.fspath(out_dir))
    if video:
        _render(os.fspath(out_dir))
    return summary


def _render(out_dir):
    p = subprocess.run([cablesim_program, "render", out_dir], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"cablesim render {out_dir} failed ({p.returncode}): {p.stderr.strip()}")


def campaign(path, out_dir, jobs=1, overrides=None):
    """Runs (or resumes) the campaign of a file with the cablesim program and
    returns its campaign.json as a dict; overrides apply to the campaign file.
    Raises ScenarioError for a bad campaign file, RuntimeError otherwise."""
    cmd = [cablesim_program, "campaign", os.fspath(path), "--out", os.fspath(out_dir), "--jobs", str(jobs)]
    for k, v in (overrides or {}).items():
        cmd += ["--set", f"{k}={v if isinstance(v, str) else json.dumps(v)}"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode == 3:
        raise ScenarioError(p.stderr.strip())
    if p.returncode not in (0, 1):
        raise RuntimeError(f"cablesim campaign failed ({p.returncode}): {p.stderr.strip()}")
    with open(os.path.join(out_dir, "campaign.json")) as f:
        return json.load(f)


class Simulation:
    """The lockstep loop: the scenario's run, its controller the caller.

    reset(seed=None) starts a run (closing the one before) and returns the
    observation of its first control tick; step(command) flies the command to
    the next tick (the physics and the inner loops run in C++, without the
    GIL) and returns that tick's observation, or None once the run has ended.
    The ticks, the commands' mode, delay and the reference window are the
    scenario's controller.python settings (info: the controller's info dict).
    A bad command (type, dtype, shape, not finite) raises ValueError and ends
    the run, status crashed. close() writes the run folder (the logs and
    summary of `cablesim run`; video.mp4 with the cablesim program when the
    scenario asks for one, video=None, and out_dir is given) and returns the
    summary as a dict; summary() is close()'s result. out_dir=None: a
    temporary folder, removed by close(). See docs/python.md.
    """

    def __init__(self, scenario, out_dir=None, video=None):
        self._tmp = None if out_dir is not None else tempfile.mkdtemp(prefix="cablesim_")
        self.out_dir = os.fspath(out_dir) if out_dir is not None else os.path.join(self._tmp, "run")
        self._video = scenario.video if video is None else bool(video)
        self._sim = _cablesim._Simulation(scenario, self.out_dir)
        self._info = self._sim.info  # the scenario's, made once
        self._summary = None
        self._started = False

    @property
    def info(self):
        return self._info

    @property
    def done(self):
        """True before reset() and once the run has ended."""
        return self._sim.done

    @property
    def t(self):
        """The time of the current control tick (s)."""
        return self._sim.t

    def reset(self, seed=None):
        """Starts a run (the one before closed: its folder written); seed
        replaces the scenario's. Returns the first tick's observation."""
        if self._started:
            self.close()
        self._summary = None
        self._started = True
        return self._sim.reset(seed)

    def step(self, command):
        """Flies command (float64, (uavs, 12) in position mode, (uavs, 8) in
        attitude mode) to the next tick; its observation, or None at the end."""
        return self._sim.step(command)

    def close(self):
        if self._summary is not None:
            return self._summary
        summary = self._sim.close()
        if summary is None:
            return None
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
        elif self._video:
            _render(self.out_dir)
        self._summary = summary
        return summary

    def summary(self):
        """The summary of the run as a dict (the run closed first)."""
        return self.close()

    def __del__(self):
        # a run never closed still writes its folder; a temporary one is removed
        try:
            self.close()
        except Exception:
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
