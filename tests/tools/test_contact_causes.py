#!/usr/bin/env python3
"""tools/contact_causes.py on fixture runs: one contact of each class, the per-scenario table,
the per-contact rows, the dodge time against values worked out by hand, where the robot looked
and how fast it flew (from a trajectory.csv), and bad input."""
import json
import math
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

TOOL = Path(sys.argv.pop(1)) if len(sys.argv) > 1 else Path(__file__).parents[2] / "tools/contact_causes.py"
sys.path.insert(0, str(TOOL.parent))
import contact_causes  # noqa: E402
from markdown_rows import row  # noqa: E402  (beside this test)


def contact(t, first_seen, tracked, in_view):
    return {"time_s": t, "walker": 0, "walker_name": "w", "robot_position": [1, 2, 3],
            "walker_position": [1.5, 2, 0], "tracked_before": tracked, "first_seen_s": first_seen,
            "last_tracked_s": None, "last_in_view_s": in_view}


def write_run(root, scenario, seed, contacts):
    d = Path(root) / scenario / str(seed)
    d.mkdir(parents=True)
    (d / "metrics.json").write_text(json.dumps({"dynamic_collision_causes": contacts}))


def write_trajectory(root, scenario, seed, rows):
    header = "time_s,x_m,y_m,z_m,yaw_rad,vx_mps,vy_mps,vz_mps\n"
    lines = "".join(",".join(str(v) for v in r) + "\n" for r in rows)
    (Path(root) / scenario / str(seed) / "trajectory.csv").write_text(header + lines)


def run(*args):
    return subprocess.run([sys.executable, str(TOOL), *map(str, args)], capture_output=True,
                          text=True)


class DodgeTime(unittest.TestCase):
    def test_ramp_then_cruise(self):
        # 0.6 s to reach 0.3 m/s over 0.09 m, then 0.41 m at 0.3 m/s.
        self.assertAlmostEqual(contact_causes.dodge_time(0.5, 0.3, 0.5), 0.6 + 0.41 / 0.3)

    def test_short_gap_accelerates_and_brakes(self):
        self.assertAlmostEqual(contact_causes.dodge_time(0.1, 0.3, 0.5), 2 * (0.1 / 0.5) ** 0.5)


class Bearing(unittest.TestCase):
    def test_wraps_across_pi(self):
        # Yaw 3.0 rad, the walker at -3.0 rad from the robot: 0.283 rad apart, not 6.0.
        walker = [math.cos(-3.0), math.sin(-3.0), 0.0]
        self.assertAlmostEqual(contact_causes.bearing_deg([0, 0, 1], walker, 3.0),
                               math.degrees(2 * math.pi - 6.0))

    def test_classes(self):
        self.assertEqual(contact_causes.view_class(60.0), "in front")
        self.assertEqual(contact_causes.view_class(110.0), "to the side")
        self.assertEqual(contact_causes.view_class(110.1), "behind")
        self.assertEqual(contact_causes.speed_class(0.04, 0.3), "at rest")
        self.assertEqual(contact_causes.speed_class(0.2, 0.3), "slow")
        self.assertEqual(contact_causes.speed_class(0.24, 0.3), "at speed")


class Where(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        root = self.tmp.name
        write_run(root, "hall", 1, [
            {**contact(10.2, 5.0, False, 6.0), "robot_position": [0, 0, 1],
             "walker_position": [-1, 0.1, 0]},    # behind (174 deg), at 0.3 m/s
            {**contact(20.0, 5.0, False, 6.0), "robot_position": [0, 0, 1],
             "walker_position": [1, 0, 0]},       # to the side (90 deg, yaw pi/2), at 0.1 m/s
            {**contact(35.0, 5.0, False, 6.0), "robot_position": [0, 0, 1],
             "walker_position": [1, 0.5, 0]},     # in front (27 deg), at rest
        ])
        write_trajectory(root, "hall", 1, [
            [0.0, 0, 0, 1, 0.0, 0.0, 0.0, 0.0],
            [10.0, 0, 0, 1, 0.0, 0.3, 0.0, 0.0],
            [20.0, 0, 0, 1, math.pi / 2, 0.0, 0.1, 0.0],
            [30.0, 0, 0, 1, 0.0, 0.0, 0.0, 0.0],
        ])
        write_run(root, "yard", 1, [contact(100.0, None, False, None)])  # no trajectory.csv

    def tearDown(self):
        self.tmp.cleanup()

    def test_table(self):
        r = run(self.tmp.name)
        self.assertEqual(r.returncode, 0, r.stderr)
        second = r.stdout.split("\n\n")[1]
        header = [c.strip() for c in second.splitlines()[0].strip("|").split("|")]
        self.assertEqual(header, ["scenario", "in front", "to the side", "behind", "at rest",
                                  "slow", "at speed", "no trajectory"])
        self.assertEqual(row(second, "hall"), ["1", "1", "1", "1", "1", "1", "0"])
        self.assertEqual(row(second, "yard"), ["0", "0", "0", "0", "0", "0", "1"])
        self.assertEqual(row(second, "total"), ["1", "1", "1", "1", "1", "1", "1"])

    def test_rows(self):
        r = run(self.tmp.name, "--runs")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("hall 1 t 10.2 s: lost from view; w at (-1.00, 0.10, 0.00), robot at "
                      "(0.00, 0.00, 1.00); first seen 5.2 s before; robot at 0.30 m/s, walker "
                      "174 deg off the camera axis", r.stdout)
        self.assertIn("robot at 0.10 m/s, walker 90 deg off the camera axis", r.stdout)
        self.assertIn("robot at 0.00 m/s, walker 27 deg off the camera axis", r.stdout)


class Classes(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        root = self.tmp.name
        # The dodge time at the defaults is 1.97 s.
        write_run(root, "hall", 1, [
            contact(100.0, None, False, None),   # never seen
            contact(100.0, 99.0, True, 100.0),   # seen too late: 1 s before
            contact(200.0, 150.0, False, 160.0),  # lost from view
        ])
        write_run(root, "hall", 2, [
            contact(50.0, 40.0, True, 46.0),     # tracked, out of view for 4 s
            contact(80.0, 70.0, True, 79.5),     # tracked, in view 0.5 s before
            contact(90.0, 80.0, True, None),     # tracked, never in view: out of view
        ])
        write_run(root, "yard", 1, [])

    def tearDown(self):
        self.tmp.cleanup()

    def test_table(self):
        r = run(self.tmp.name)
        self.assertEqual(r.returncode, 0, r.stderr)
        header = [c.strip() for c in r.stdout.splitlines()[1].strip("|").split("|")]
        self.assertEqual(header, ["scenario", "runs", "never seen", "seen too late",
                                  "lost from view", "tracked out of view", "tracked", "total"])
        self.assertEqual(row(r.stdout, "hall"), ["2", "1", "1", "1", "2", "1", "6"])
        self.assertEqual(row(r.stdout, "yard"), ["1", "0", "0", "0", "0", "0", "0"])
        self.assertEqual(row(r.stdout, "total"), ["3", "1", "1", "1", "2", "1", "6"])
        self.assertIn("dodge time 1.97 s", r.stdout)

    def test_rows(self):
        r = run(self.tmp.name, "--runs")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = [l for l in r.stdout.splitlines() if l.startswith("hall ")]
        self.assertEqual(len(lines), 6)
        self.assertIn("hall 1 t 100.0 s: never seen; w at (1.50, 2.00, 0.00), robot at "
                      "(1.00, 2.00, 3.00); first seen - s before", lines)
        self.assertIn("hall 2 t 50.0 s: tracked out of view; w at (1.50, 2.00, 0.00), robot at "
                      "(1.00, 2.00, 3.00); first seen 10.0 s before", lines)

    def test_a_slower_robot_needs_longer(self):
        # At 0.1 m/s the dodge time is 5.1 s: the 4 s out of view are within it, the sighting 10 s
        # before is still long enough.
        r = run(self.tmp.name, "--speed", 0.1)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(row(r.stdout, "hall"), ["2", "1", "1", "1", "1", "2", "6"])

    def test_bad_input(self):
        self.assertNotEqual(run(self.tmp.name, "--speed", 0).returncode, 0)
        self.assertNotEqual(run(self.tmp.name, "--gap", -1).returncode, 0)
        with tempfile.TemporaryDirectory() as empty:
            r = run(empty)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("no runs", r.stderr)


if __name__ == "__main__":
    unittest.main()
