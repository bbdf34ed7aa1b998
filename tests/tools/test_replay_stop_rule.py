#!/usr/bin/env python3
"""tools/replay_stop_rule.py on fixture runs: the census stop at another threshold, the reveal
stop from the recorded growth (at the recorded settings and at others), the upper bound on the
growth, and the runs a replay cannot extend past their recorded end marked inexact."""
import json
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

from markdown_rows import row  # beside this test

TOOL = (Path(sys.argv.pop(1)) if len(sys.argv) > 1
        else Path(__file__).parents[2] / "tools/replay_stop_rule.py")

REGION = 10000


def stats(known_fraction, grown=None):
    """An iteration's census figures: the closed and the open census alike, nothing sealed."""
    unknown = round((1.0 - known_fraction) * REGION)
    s = {"region": REGION, "region_unknown": unknown, "open_region": REGION,
         "open_region_unknown": unknown, "sealed": 0, "sealed_free": 0}
    if grown is not None:
        s["reveal_grown"] = grown * REGION
    return s


def write_run(root, iterations, end_s, coverage, reveal=(0.955, 0.01, 0.03)):
    """iterations: [(time_s, known fraction, grown fraction or None)], each charged 0.5 s."""
    d = Path(root) / "hall" / "1"
    d.mkdir(parents=True)
    params = {"complete_known_fraction": 0.959, "reveal_known_fraction": reveal[0],
              "reveal_growth": reveal[1], "reveal_growth_max": reveal[2]}
    (d / "metrics.json").write_text(json.dumps({
        "status": "complete", "exploration_time_s": end_s, "duration_s": end_s,
        "params": {"dep": params}, "collision_events": []}))
    calls = [{"time_s": t, "replan": False, "charged_s": 0.5, "stats": stats(f, g)}
             for t, f, g in iterations]
    (d / "timing.json").write_text(json.dumps({"plan_calls": calls}))
    (d / "coverage.csv").write_text(
        "time_s,coverage,explored_volume_m3\n" + "".join(f"{t},{c},0\n" for t, c in coverage))


def run(root, *args):
    r = subprocess.run([sys.executable, str(TOOL), str(root), *args], capture_output=True,
                       text=True)
    if r.returncode != 0:
        raise AssertionError(r.stdout + r.stderr)
    # late > 60 s, coverage < 0.95, lowest coverage, static, dynamic, inexact, mean time s
    return row(r.stdout, "hall")[1:]


# Coverage 0.90 at 100 s, 0.955 at 200 s, 0.966 at 300 s (a jump), 0.970 at 400 s.
COVERAGE = [(0, 0.1), (100, 0.90), (200, 0.955), (300, 0.966), (400, 0.970)]
# The estimate trails by a few tenths; the map grew 2 % in the window before 300 s, 0.5 % before
# 200 s, 6 % before 100 s. The recorded run ended by the reveal stop at 300 s.
ITERATIONS = [(100, 0.90, 0.06), (200, 0.953, 0.005), (300, 0.957, 0.02)]


class Replay(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        write_run(self.tmp.name, ITERATIONS, 300.5, COVERAGE)

    def tearDown(self):
        self.tmp.cleanup()

    def test_the_recorded_settings_give_the_recorded_end(self):
        # Ends at 300.5 s: the last 1 % began at 300 s (0.956 first reached there), 0.5 s late.
        self.assertEqual(run(self.tmp.name, "--threshold", "0.959"),
                         ["0", "0", "0.966", "0", "0", "0", "300"])

    def test_a_lower_growth_bar_stops_at_the_earlier_iteration(self):
        # 0.5 % at 200 s is enough for a bar of 0.4 %, and 0.953 for an estimate bar of 0.95.
        self.assertEqual(run(self.tmp.name, "--threshold", "0.959", "--reveal", "0.95",
                             "--reveal-growth", "0.004"),
                         ["0", "0", "0.955", "0", "0", "0", "200"])

    def test_a_lower_census_threshold_stops_without_the_reveal(self):
        self.assertEqual(run(self.tmp.name, "--threshold", "0.95", "--reveal", "0"),
                         ["0", "0", "0.955", "0", "0", "0", "200"])

    def test_a_replay_that_would_fly_past_the_recorded_end_is_inexact(self):
        # Without the reveal stop, or with a bound below the 2 % at 300 s, nothing fires by the
        # recorded end: the run keeps it, marked inexact.
        for args in (["--reveal", "0"], ["--reveal-growth-max", "0.015"]):
            self.assertEqual(run(self.tmp.name, "--threshold", "0.959", *args),
                             ["0", "0", "0.966", "0", "0", "1", "300"], args)

    def test_runs_recorded_without_the_reveal_stop_replay_the_census_stop_alone(self):
        root = Path(self.tmp.name) / "old"
        # Flown on to the census stop at 400 s.
        write_run(root, [(t, f, None) for t, f, _ in ITERATIONS] + [(400, 0.960, None)], 400.5,
                  COVERAGE, reveal=(0.0, 0.0, 0.0))
        self.assertEqual(run(root, "--threshold", "0.959"),
                         ["1", "0", "0.970", "0", "0", "0", "400"])
        # Asking for the reveal stop finds no recorded growth: the same.
        self.assertEqual(run(root, "--threshold", "0.959", "--reveal", "0.955",
                             "--reveal-growth", "0.01", "--reveal-growth-max", "0.03"),
                         ["1", "0", "0.970", "0", "0", "0", "400"])


if __name__ == "__main__":
    unittest.main()
