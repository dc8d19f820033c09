"""the lockstep loop (cablesim.Simulation) and Python controllers named in a
scenario: the same log both ways, byte for byte; bad commands ending the run
with status crashed and the logs kept; the PD example. run by ctest with the
build's python folder on PYTHONPATH."""
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import cablesim

ROOT = pathlib.Path(os.environ["CABLESIM_SOURCE_DIR"])
PAPER = ROOT / "scenarios" / "paper_4uav.yaml"
HERE = pathlib.Path(__file__).resolve().parent
EXAMPLES = ROOT / "examples" / "python"
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(EXAMPLES))

import controllers  # noqa: E402
import pd_controller  # noqa: E402


def python_controller(module, cls, path, **extra):
    return {"type": "python", "module": module, "class": cls, "path": str(path), **extra}


def cli_run(out, *sets):
    """cablesim run of the paper scenario; its exit status"""
    cmd = [cablesim._paths.cablesim_program, "run", str(PAPER), "--no-video", "--small-pages", "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    return subprocess.run(cmd, capture_output=True, text=True).returncode


def summary_of(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def log_rows(out):
    return len(pathlib.Path(out, "log.csv").read_text().splitlines()) - 1


class Observation(unittest.TestCase):
    def test_shapes_dtypes_and_the_reference_window(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.1, "controller": python_controller(
            "controllers", "Hold", HERE, rate=50, preview=5, preview_dt=0.2)})
        with cablesim.Simulation(s) as sim:
            self.assertEqual(sim.info["rate"], 50)
            self.assertEqual(sim.info["columns"], 12)
            self.assertEqual(sim.info["attach"].shape, (4, 3))
            obs = sim.reset()
            self.assertEqual(obs["t"], 0.0)
            self.assertEqual(obs["step"], 0)
            for k, shape in [("load_p", (3,)), ("load_q", (4,)), ("load_v", (3,)), ("load_omega", (3,)),
                             ("cable_s", (4, 3)), ("cable_r", (4, 3)), ("cable_rdot", (4, 3)), ("uav_p", (4, 3)),
                             ("uav_v", (4, 3)), ("uav_q", (4, 4)), ("uav_omega", (4, 3)), ("ref_t", (5,)),
                             ("ref_p", (5, 3)), ("ref_q", (5, 4)), ("ref_v", (5, 3)), ("ref_a", (5, 3)),
                             ("ref_w", (5, 3)), ("ref_wdot", (5, 3))]:
                self.assertEqual(obs[k].shape, shape, k)
                self.assertEqual(obs[k].dtype, np.float64, k)
            np.testing.assert_allclose(obs["ref_t"], [0, 0.2, 0.4, 0.6, 0.8])
            np.testing.assert_allclose(obs["ref_p"][0], [10, 3, 5])  # the paper's set point
            np.testing.assert_allclose(np.linalg.norm(obs["cable_s"], axis=1), 1, atol=1e-9)
            ctl = controllers.Hold(sim.info)
            times = []
            while obs is not None:
                times.append(obs["t"])
                obs = sim.step(ctl.step(obs))
            np.testing.assert_allclose(times, [0, 0.02, 0.04, 0.06, 0.08, 0.1], atol=1e-12)
            self.assertTrue(sim.done)
            self.assertEqual(sim.close()["status"], "ok")

    def test_steps_need_a_run(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.02})
        sim = cablesim.Simulation(s)
        with self.assertRaises(RuntimeError):
            sim.step(np.zeros((4, 12)))
        ctl = controllers.Hold(sim.info)
        obs = sim.reset()
        while obs is not None:
            obs = sim.step(ctl.step(obs))
        with self.assertRaises(RuntimeError):
            sim.step(np.zeros((4, 12)))
        self.assertEqual(sim.close()["status"], "ok")


class Folder(unittest.TestCase):
    def test_close_writes_the_folder_and_the_video_the_scenario_asks_for(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.2, "video.enabled": True})
        with tempfile.TemporaryDirectory() as tmp:
            for video, name in ((None, "asked"), (False, "refused")):
                out = os.path.join(tmp, name)
                with cablesim.Simulation(s, out_dir=out, video=video) as sim:
                    ctl = controllers.Hold(sim.info)
                    obs = sim.reset(seed=7)
                    while obs is not None:
                        obs = sim.step(ctl.step(obs))
                files = set(os.listdir(out))
                self.assertLessEqual({"scenario.yaml", "model.xml", "log.csv", "qpos.csv", "summary.json"}, files)
                self.assertEqual("video.mp4" in files, video is None, name)
                self.assertIn("seed: 7", pathlib.Path(out, "scenario.yaml").read_text())

    def test_a_temporary_folder_is_removed(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.05})
        sim = cablesim.Simulation(s)
        folder = os.path.dirname(sim.out_dir)
        ctl = controllers.Hold(sim.info)
        obs = sim.reset()
        while obs is not None:
            obs = sim.step(ctl.step(obs))
        self.assertEqual(sim.close()["status"], "ok")
        self.assertFalse(os.path.exists(folder))


class AttitudeMode(unittest.TestCase):
    def test_thrust_attitude_and_rate_commands(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.5, "controller": python_controller(
            "controllers", "LevelHover", HERE, mode="attitude")})
        with cablesim.Simulation(s) as sim:
            self.assertEqual(sim.info["columns"], 8)
            ctl = controllers.LevelHover(sim.info)
            obs = sim.reset()
            while obs is not None:
                last = obs
                obs = sim.step(ctl.step(obs))
            # level UAVs holding the team's weight: the load barely moves in 0.5 s
            self.assertLess(np.linalg.norm(last["load_v"]), 0.5)
            np.testing.assert_allclose(np.abs(last["uav_q"][:, 0]), 1, atol=1e-2)
            self.assertEqual(sim.close()["status"], "ok")

    def test_a_position_command_is_refused(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.5, "controller": python_controller(
            "controllers", "LevelHover", HERE, mode="attitude")})
        with cablesim.Simulation(s) as sim:
            sim.reset()
            with self.assertRaises(ValueError) as c:
                sim.step(np.zeros((4, 12)))
            self.assertIn("shape is (4, 12), expected a float64 array of shape (4, 8)", str(c.exception))
            self.assertEqual(sim.close()["status"], "crashed")


class MeasuredTiming(unittest.TestCase):
    def test_the_python_step_is_charged_to_the_clock(self):
        # a computer a thousand times slower: the PD's step of some 0.1 ms
        # then takes tens of simulated ms, and its commands come later
        ctl = json.dumps(python_controller("pd_controller", "PdController", EXAMPLES))
        with tempfile.TemporaryDirectory() as tmp:
            ideal, slow = os.path.join(tmp, "ideal"), os.path.join(tmp, "slow")
            self.assertEqual(cli_run(ideal, "duration=1", "controller=" + ctl), 0)
            cli_run(slow, "duration=1", "controller=" + ctl, "timing.mode=measured", "timing.cpu_scale=1000")
            self.assertNotEqual(pathlib.Path(ideal, "log.csv").read_bytes(), pathlib.Path(slow, "log.csv").read_bytes())
            self.assertGreater(summary_of(slow)["controller"]["step_cpu_ms"]["median"], 0)
            # the computation is on the simulated clock only when measured
            self.assertEqual(summary_of(ideal)["timing"]["compute_ms"]["median"], 0)
            self.assertGreater(summary_of(slow)["timing"]["compute_ms"]["median"], 1.0)


class SameLogBothWays(unittest.TestCase):
    def test_lockstep_matches_cablesim_run(self):
        overrides = {"duration": 2, "video.enabled": False}
        ctl = python_controller("pd_controller", "PdController", EXAMPLES)
        with tempfile.TemporaryDirectory() as tmp:
            lock = os.path.join(tmp, "lockstep")
            s = cablesim.load_scenario(PAPER, overrides={**overrides, "controller": ctl})
            summary = pd_controller.fly(s, lock)
            self.assertEqual(summary["status"], "ok")
            self.assertEqual(summary["controller"]["name"], "python")
            cli = os.path.join(tmp, "cli")
            self.assertEqual(cli_run(cli, "duration=2", "controller=" + json.dumps(ctl)), 0)
            inproc = os.path.join(tmp, "inproc")
            self.assertEqual(cablesim.run(s, out_dir=inproc)["status"], "ok")
            for name in ("log.csv", "qpos.csv"):
                a = pathlib.Path(lock, name).read_bytes()
                self.assertEqual(a, pathlib.Path(cli, name).read_bytes(), name)
                self.assertEqual(a, pathlib.Path(inproc, name).read_bytes(), name)
            # and the log is not that of another controller
            other = os.path.join(tmp, "hold")
            self.assertEqual(cli_run(other, "duration=2", "controller=" + json.dumps(
                python_controller("controllers", "Hold", HERE))), 0)
            self.assertNotEqual(pathlib.Path(lock, "log.csv").read_bytes(), pathlib.Path(other, "log.csv").read_bytes())


BAD = {"Raises": "raised RuntimeError: the controller gave up", "Nan": "not finite",
       "WrongShape": "shape is (4, 9)", "WrongDtype": "dtype is float32", "List": "is a list"}


class BadControllers(unittest.TestCase):
    def test_through_cablesim_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            for cls, what in BAD.items():
                out = os.path.join(tmp, cls)
                ctl = python_controller("controllers", cls, HERE)
                self.assertEqual(cli_run(out, "duration=0.5", "controller=" + json.dumps(ctl)), 1, cls)
                d = summary_of(out)
                self.assertEqual(d["status"], "crashed", cls)
                self.assertIn(f"controller 'controllers.{cls}' step 3", d["reason"])
                self.assertIn(what, d["reason"])
                self.assertIn("at t = 0.03", d["reason"])
                self.assertEqual(log_rows(out), 3, cls)  # t = 0, 0.01, 0.02 kept

    def test_through_the_lockstep_loop(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.5, "video.enabled": False})
        with tempfile.TemporaryDirectory() as tmp:
            for cls, what in BAD.items():
                if cls == "Raises":
                    continue  # the caller's own exception: see test_an_exception_in_the_loop
                out = os.path.join(tmp, cls)
                sim = cablesim.Simulation(s, out_dir=out)
                ctl = getattr(controllers, cls)(sim.info)
                obs = sim.reset()
                with self.assertRaises(ValueError) as c:
                    while obs is not None:
                        obs = sim.step(ctl.step(obs))
                self.assertIn("step 3", str(c.exception))
                self.assertIn(what, str(c.exception))
                with self.assertRaises(RuntimeError):
                    sim.step(np.zeros((4, 12)))
                d = sim.close()
                self.assertEqual(d["status"], "crashed")
                self.assertIn("the lockstep controller step 3", d["reason"])
                self.assertEqual(summary_of(out)["status"], "crashed")
                self.assertEqual(log_rows(out), 3, cls)

    def test_an_exception_in_the_loop(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.5, "video.enabled": False})
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "raised")
            with self.assertRaises(RuntimeError):
                with cablesim.Simulation(s, out_dir=out) as sim:
                    ctl = controllers.Raises(sim.info)
                    obs = sim.reset()
                    while obs is not None:
                        obs = sim.step(ctl.step(obs))
            # the folder is written, the run ended where it was
            self.assertEqual(summary_of(out)["status"], "interrupted")
            self.assertEqual(log_rows(out), 3)

    def test_a_module_that_is_not_there(self):
        with tempfile.TemporaryDirectory() as tmp:
            ctl = python_controller("no_such_module", "C", HERE)
            cmd = [cablesim._paths.cablesim_program, "run", str(PAPER), "--no-video", "--out", tmp + "/x",
                   "--set", "controller=" + json.dumps(ctl)]
            p = subprocess.run(cmd, capture_output=True, text=True)
            self.assertEqual(p.returncode, 4)
            self.assertIn("'no_such_module.C'", p.stderr)
            self.assertIn("No module named", p.stderr)


class Campaign(unittest.TestCase):
    def test_a_campaign_of_a_python_controller(self):
        with tempfile.TemporaryDirectory() as tmp:
            ctl = json.dumps(python_controller("pd_controller", "PdController", EXAMPLES))
            path = pathlib.Path(tmp, "c.yaml")
            path.write_text(f"name: c\nscenario: {PAPER}\nruns: 2\nseed: 3\nset:\n  duration: 0.5\n"
                            f"  video.enabled: false\n  controller: {ctl}\n"
                            "parameters:\n  load.mass: {uniform: [-0.3, 0.3], relative: true}\n")
            d = cablesim.campaign(path, os.path.join(tmp, "out"), jobs=1)
            self.assertEqual(d["finished"], 2)
            self.assertEqual(d["ended_ok"]["count"], 2)


class Example(unittest.TestCase):
    def test_pd_example_flies_the_paper_manoeuvre(self):
        with tempfile.TemporaryDirectory() as tmp:
            p = subprocess.run([sys.executable, str(EXAMPLES / "pd_controller.py"), str(PAPER), "--out", tmp + "/pd",
                                "--set", "video.enabled=false"], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            d = summary_of(tmp + "/pd")
            self.assertEqual(d["status"], "ok")
            # it gets there: within half a metre and 20 degrees at the end
            self.assertLess(d["tracking"]["position_error_m"]["final"], 0.5)
            self.assertLess(d["tracking"]["attitude_error_deg"]["final"], 20)


if __name__ == "__main__":
    unittest.main()
