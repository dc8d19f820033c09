"""the cablesim Python package: loading with the command line's errors, a run
returning the summary that cablesim run writes, the example script.
run by ctest with the build's python folder on PYTHONPATH."""
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

import cablesim

ROOT = pathlib.Path(os.environ["CABLESIM_SOURCE_DIR"])
PAPER = ROOT / "scenarios" / "paper_4uav.yaml"


class LoadScenario(unittest.TestCase):
    def test_loads_with_overrides(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 2, "controller": "geometric"})
        self.assertEqual(s.name, "paper_4uav")
        self.assertEqual(s.duration, 2)
        self.assertEqual(s.controller, "geometric")
        self.assertEqual(s.uavs, 4)
        self.assertIn("type: geometric", s.to_yaml())

    def test_errors_carry_file_line_column_and_key(self):
        text = "name: t\nuavs:\n  - {attach: [1, 0, 0]}\n  - {attach: [-1, 0, 0]}\ncontroller: {type: pid}\n"
        with self.assertRaises(cablesim.ScenarioError) as c:
            cablesim.load_string(text, "bad.yaml")
        e = c.exception
        self.assertEqual((e.file, e.line, e.key), ("bad.yaml", 5, "controller.type"))
        self.assertGreater(e.column, 0)
        self.assertIn("pid", str(e))

    def test_override_errors_name_the_key(self):
        with self.assertRaises(cablesim.ScenarioError) as c:
            cablesim.load_scenario(PAPER, overrides={"load.mass": -1})
        self.assertEqual(c.exception.key, "load.mass")

    def test_missing_file(self):
        with self.assertRaises(cablesim.ScenarioError) as c:
            cablesim.load_scenario(ROOT / "no_such.yaml")
        self.assertEqual(c.exception.line, 0)


class Run(unittest.TestCase):
    def test_summary_is_the_run_folders(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.5, "controller": "geometric"})
        with tempfile.TemporaryDirectory() as tmp:
            d = cablesim.run(s, out_dir=os.path.join(tmp, "py"))
            self.assertEqual(d["status"], "ok")
            self.assertEqual(d["controller"]["name"], "geometric")
            with open(os.path.join(tmp, "py", "summary.json")) as f:
                on_disk = json.load(f)
            self.assertEqual(d["tracking"], on_disk["tracking"])
            # the same scenario through the command line: the same log, byte for byte
            cli = os.path.join(tmp, "cli")
            subprocess.run([cablesim._paths.cablesim_program, "run", str(PAPER), "--no-video", "--out", cli,
                            "--set", "duration=0.5", "--set", "controller=geometric"],
                           check=True, capture_output=True)
            for name in ("log.csv", "qpos.csv"):
                a = pathlib.Path(tmp, "py", name).read_bytes()
                b = pathlib.Path(cli, name).read_bytes()
                self.assertEqual(a, b, name)

    def test_temporary_folder_is_removed(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.05})
        # a private temporary folder, so that other programs' files do not count
        with tempfile.TemporaryDirectory() as tmp:
            saved, tempfile.tempdir = tempfile.tempdir, tmp
            try:
                self.assertEqual(cablesim.run(s)["status"], "ok")
            finally:
                tempfile.tempdir = saved
            self.assertEqual(os.listdir(tmp), [])

    def test_video_is_rendered_into_the_run_folder(self):
        s = cablesim.load_scenario(PAPER, overrides={"duration": 0.2})
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "v")
            self.assertEqual(cablesim.run(s, out_dir=out, video=True)["status"], "ok")
            self.assertGreater(os.path.getsize(os.path.join(out, "video.mp4")), 0)
            cablesim.run(s, out_dir=os.path.join(tmp, "plain"))
            self.assertFalse(os.path.exists(os.path.join(tmp, "plain", "video.mp4")))
        with self.assertRaises(ValueError):
            cablesim.run(s, video=True)


class Examples(unittest.TestCase):
    def test_campaign_example(self):
        with tempfile.TemporaryDirectory() as tmp:
            p = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "compare_campaign.py"),
                                "--runs", "2", "--duration", "0.5", "--out", tmp],
                               capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertTrue(os.path.getsize(os.path.join(tmp, "compare.png")) > 1000)
            self.assertIn("geometric", p.stdout)


if __name__ == "__main__":
    unittest.main()
