#!/usr/bin/env python3
"""tools/check_explore_targets.py on fixture runs: the late-completion bar worked out by hand,
coverage and collision misses, plan and replan times from metrics.json or, where it has none,
from timing.json, wall times from wall.json or timing.json, and the exit status."""
import json
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

from markdown_rows import row  # beside this test

TOOL = (Path(sys.argv.pop(1)) if len(sys.argv) > 1
        else Path(__file__).parents[2] / "tools/check_explore_targets.py")


def write_run(root, scenario, seed, coverage, end_s, status="complete", static=0, dynamic=0,
              plan=None, replan=None, timing=None, wall=None):
    """coverage: [(time_s, coverage)]; plan/replan: metrics.json's {median, p95} (None: nulls);
    timing: timing.json's fields; wall: wall.json's wall_s."""
    d = Path(root) / scenario / str(seed)
    d.mkdir(parents=True)
    nulls = {"median": None, "p95": None, "max": None}
    (d / "metrics.json").write_text(json.dumps({
        "status": status, "exploration_time_s": end_s, "coverage_final": coverage[-1][1],
        "collisions": {"static": static, "dynamic": dynamic},
        "plan_time_ms": plan or nulls, "replan_time_ms": replan or nulls}))
    (d / "coverage.csv").write_text(
        "time_s,coverage,known_m3\n" + "".join(f"{t},{c},0\n" for t, c in coverage))
    if timing is not None:
        (d / "timing.json").write_text(json.dumps(timing))
    if wall is not None:
        (d / "wall.json").write_text(json.dumps({"wall_s": wall}))


def run(root):
    return subprocess.run([sys.executable, str(TOOL), str(root)], capture_output=True, text=True)


class Targets(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_run_that_ends_soon_after_its_last_per_cent_meets_every_target(self):
        # Final 0.97, first at 0.96 or more at 100 s, ends at 150 s: 50 s late.
        write_run(self.tmp.name, "hall", 1, [(0, 0.1), (100, 0.961), (140, 0.97)], 150.0,
                  plan={"median": 12.0, "p95": 20.0}, replan={"median": 1.5, "p95": 2.0},
                  wall=9.5)
        r = run(self.tmp.name)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(row(r.stdout, "hall"), ["1", "0.970/0.970", "1/1", "50.0", "0", "0",
                                                 "12.0/20.0", "1.50", "9.5"])

    def test_late_low_and_colliding_runs_are_misses(self):
        root = self.tmp.name
        write_run(root, "hall", 1, [(0, 0.1), (100, 0.97)], 161.0)          # 61 s late
        write_run(root, "hall", 2, [(0, 0.1), (100, 0.949)], 110.0)         # below 0.95
        write_run(root, "hall", 3, [(0, 0.1), (100, 0.97)], 3600.0, status="time_limit")
        write_run(root, "yard", 1, [(0, 0.1), (100, 0.97)], 120.0, dynamic=2)
        r = run(root)
        self.assertEqual(r.returncode, 1)
        self.assertIn("misses: seeds 1,2,3", r.stdout)
        self.assertEqual(row(r.stdout, "hall")[3], "3500.0")  # the time-limit run's 3500 s
        yard = row(r.stdout, "yard")
        self.assertEqual(yard[5], "2")
        self.assertNotIn("misses", yard[-1])

    def test_times_come_from_timing_json_where_metrics_has_none(self):
        # A --deterministic run: metrics.json's times are null, timing.json has the measured ones.
        write_run(self.tmp.name, "hall", 1, [(0, 0.1), (100, 0.97)], 120.0, timing={
            "plan_time_ms": {"count": 9, "median": 14.7, "p95": 26.2, "max": 30.0},
            "replan_time_ms": {"count": 0, "median": None, "p95": None, "max": None},
            "wall_time_s": 40.6})
        write_run(self.tmp.name, "hall", 2, [(0, 0.1), (100, 0.97)], 120.0, timing={
            "plan_time_ms": {"count": 9, "median": 11.0, "p95": 31.0, "max": 35.0},
            "replan_time_ms": {"count": 2, "median": 0.4, "p95": 0.5, "max": 0.5},
            "wall_time_s": 12.0}, wall=13.0)
        r = run(self.tmp.name)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        # Worst run of each: plan median 14.7, p95 31.0; replan 0.40; wall 40.6 (wall.json's 13.0
        # wins over timing.json's 12.0 for seed 2).
        self.assertEqual(row(r.stdout, "hall")[6:], ["14.7/31.0", "0.40", "40.6"])

    def test_runs_without_times_print_dashes(self):
        write_run(self.tmp.name, "hall", 1, [(0, 0.1), (100, 0.97)], 120.0)
        r = run(self.tmp.name)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(row(r.stdout, "hall")[6:], ["-/-", "-", "-"])


if __name__ == "__main__":
    unittest.main()
