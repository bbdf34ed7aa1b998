#!/usr/bin/env python3
"""tools/compare_runs.py on fixture runs: pairing by seed, the paired statistics against values
worked out by hand, the exact sign-flip p-value against full enumeration, and bad input."""
import itertools
import json
import random
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

TOOL = Path(sys.argv.pop(1)) if len(sys.argv) > 1 else Path(__file__).parents[2] / "tools/compare_runs.py"
sys.path.insert(0, str(TOOL.parent))
import compare_runs  # noqa: E402


def write_run(root, scenario, planner, seed, t95, contacts, status="complete", coverage=0.96):
    d = Path(root) / "runs" / scenario / planner / str(seed)
    d.mkdir(parents=True)
    (d / "metrics.json").write_text(json.dumps({
        "scenario": scenario, "planner": "dep", "seed": seed, "status": status,
        "coverage_final": coverage, "collisions": {"static": 0, "dynamic": contacts},
        "time_to_coverage_s": {"0.95": t95}}))


def run(*args):
    return subprocess.run([sys.executable, str(TOOL), *map(str, args)], capture_output=True,
                          text=True)


def row(out, scenario, planner):
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells[:2] == [scenario, planner]:
            return cells
    raise AssertionError(f"no row {scenario} {planner} in:\n{out}")


class SignFlip(unittest.TestCase):
    def test_exact_matches_enumeration(self):
        rng = random.Random(3)
        for d in ([3, -1, 2, 0, 1], [1, 1, 1, 1], [5], [2, -2], [0, 0]):
            nz = [x for x in d if x != 0]
            if nz:
                obs = abs(sum(nz))
                flips = list(itertools.product((1, -1), repeat=len(nz)))
                want = sum(abs(sum(s * x for s, x in zip(f, nz))) >= obs for f in flips) / len(flips)
            else:
                want = 1.0
            self.assertAlmostEqual(compare_runs.sign_flip_p(d, 1000, rng), want)

    def test_all_one_way_is_unlikely_by_chance(self):
        # Ten seeds each one contact better: only the two all-same-sign flips reach |10|.
        self.assertAlmostEqual(compare_runs.sign_flip_p([-1] * 10, 1000, random.Random(1)),
                               2 / 2 ** 10)
        # Twenty nonzero differences go to random flips: close to the exact 2 / 2^20, never 0.
        p = compare_runs.sign_flip_p([-1] * 20, 2000, random.Random(1))
        self.assertGreater(p, 0.0)
        self.assertLess(p, 0.005)

    def test_bootstrap_interval_holds_the_mean(self):
        lo, hi = compare_runs.bootstrap_interval([1.0, 2.0, 3.0, 10.0], 2000, random.Random(2))
        self.assertLessEqual(lo, 4.0)
        self.assertGreaterEqual(hi, 4.0)
        self.assertGreaterEqual(lo, 1.0)
        self.assertLessEqual(hi, 10.0)
        self.assertEqual(compare_runs.bootstrap_interval([5.0] * 3, 500, random.Random(2)),
                         (5.0, 5.0))


class Tool(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.a = Path(self.tmp.name) / "a"
        self.b = Path(self.tmp.name) / "b"
        # Seeds 1-4 in both; seed 5 only in A (left out). B is 10 s faster on each seed and
        # has one contact fewer on seeds 1-3; seed 4 of B never reached 95 % and is stuck.
        for seed, (ta, ca) in enumerate([(100, 2), (110, 1), (120, 1), (130, 0), (140, 9)], 1):
            write_run(self.a, "hall", "dep", seed, ta, ca)
        for seed, (tb, cb) in enumerate([(90, 1), (100, 0), (110, 0)], 1):
            write_run(self.b, "hall", "dep", seed, tb, cb)
        write_run(self.b, "hall", "dep", 4, None, 0, status="stuck", coverage=0.4)

    def tearDown(self):
        self.tmp.cleanup()

    def test_pairs_and_statistics(self):
        r = run(self.a, self.b)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("4 paired runs", r.stdout)
        cells = row(r.stdout, "hall", "dep")
        self.assertEqual(cells[2], "4")
        self.assertEqual(cells[3], "110.0")  # A over the three pairs that both reached 95 %
        self.assertEqual(cells[4], "100.0")
        self.assertEqual(cells[5], "-10.0 [-10.0, -10.0]")
        self.assertEqual(cells[6], "4/3")
        self.assertEqual(cells[7], "0/1")
        self.assertEqual(cells[8], "4/1")
        self.assertEqual(cells[9], "0.250")  # three -1s: 2 of 8 flips reach |3|
        self.assertEqual(row(r.stdout, "all", "dep")[8], "4/1")

    def test_repeats_exactly(self):
        self.assertEqual(run(self.a, self.b).stdout, run(self.a, self.b).stdout)

    def test_comma_separated_folders_and_filters(self):
        c = Path(self.tmp.name) / "c"
        write_run(c, "hall", "dep", 5, 150, 9)
        r = run(self.a, f"{self.b},{c}", "--scenarios", "hall")
        self.assertIn("5 paired runs", r.stdout)
        self.assertNotEqual(run(self.a, self.b, "--planners", "aep").returncode, 0)

    def test_bad_input(self):
        r = run(self.a, Path(self.tmp.name) / "missing")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("not a folder", r.stderr)
        bad = Path(self.tmp.name) / "bad" / "runs" / "hall" / "dep" / "1"
        bad.mkdir(parents=True)
        (bad / "metrics.json").write_text("{not json")
        r = run(self.a, bad.parents[3])
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("metrics.json", r.stderr)
        (bad / "metrics.json").write_text(json.dumps({"scenario": "hall"}))
        r = run(self.a, bad.parents[3])
        self.assertIn("field 'planner' missing", r.stderr)
        self.assertNotEqual(run(self.a, self.b, "--resamples", "5").returncode, 0)


if __name__ == "__main__":
    unittest.main()
