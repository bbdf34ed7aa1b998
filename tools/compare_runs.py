#!/usr/bin/env python3
"""Compares two sets of recorded runs seed by seed, with how sure each difference is.

Usage: tools/compare_runs.py A B [--planners P,...] [--scenarios S,...] [--resamples N] [--seed K]
  A and B are bench folders (A/runs/<scenario>/<planner>/<seed>/metrics.json, as `dep bench`
  writes them) or link trees A/<scenario>/<seed>/metrics.json (planner taken from the file), or
  comma-separated lists of them (a later folder's run replaces an earlier one's). Runs are paired
  by scenario, planner and seed; a run in only one of the two sides is left out.

Single runs with people are chaotic: a change can move a scenario's contact total by half while
doing nothing that matters. Per scenario and planner this prints, for B against A:
- the mean time to 95 % coverage over the pairs where both runs reached it, the mean paired
  difference B - A and its 95 % bootstrap interval (pairs resampled with replacement);
- how many runs reached 95 % in each, and how many failed (not `complete`, or coverage below
  0.95);
- dynamic contacts summed in each, and the two-sided p-value of a paired sign-flip permutation
  test on the per-seed differences (exact up to 16 nonzero differences, else --resamples random
  flips): the chance of a difference this large if A and B were the same planner.
A last row per planner pools the contacts of every scenario. Random draws come from --seed, so
the output repeats exactly.
"""
import argparse
import itertools
import json
import random
import sys
from pathlib import Path

EXACT_LIMIT = 16


def load_all(roots):
    runs = {}
    for root in roots.split(","):
        if not Path(root).is_dir():
            sys.exit(f"compare_runs: {root}: not a folder")
        runs.update(load(root))
    return runs


def load(root):
    """{(scenario, planner, seed): metrics} from a bench folder or a link tree."""
    root = Path(root)
    runs = {}
    if (root / "runs").is_dir():
        files = root.glob("runs/*/*/*/metrics.json")
    else:
        files = root.glob("*/*/metrics.json")
    for f in sorted(files):
        try:
            m = json.loads(f.read_text())
        except (OSError, json.JSONDecodeError) as e:
            sys.exit(f"compare_runs: {f}: not a readable metrics.json ({e})")
        for key in ("scenario", "planner", "seed", "status", "coverage_final", "collisions",
                    "time_to_coverage_s"):
            if key not in m:
                sys.exit(f"compare_runs: {f}: field '{key}' missing")
        planner = f.parent.parent.name if (root / "runs").is_dir() else m["planner"]
        runs[(m["scenario"], planner, int(m["seed"]))] = m
    return runs


def t95(m):
    return m["time_to_coverage_s"].get("0.95")


def failed(m):
    return m["status"] != "complete" or m["coverage_final"] < 0.95


def mean(xs):
    return sum(xs) / len(xs)


def bootstrap_interval(diffs, resamples, rng):
    """95 % percentile interval of the mean of `diffs` under resampling with replacement."""
    n = len(diffs)
    means = sorted(mean([diffs[rng.randrange(n)] for _ in range(n)]) for _ in range(resamples))
    return means[int(0.025 * (resamples - 1))], means[int(0.975 * (resamples - 1))]


def sign_flip_p(diffs, resamples, rng):
    """Two-sided p-value of the paired sign-flip test of `diffs` (their sum against 0)."""
    d = [x for x in diffs if x != 0]
    if not d:
        return 1.0
    observed = abs(sum(d))
    if len(d) <= EXACT_LIMIT:
        hits = sum(1 for signs in itertools.product((1, -1), repeat=len(d))
                   if abs(sum(s * x for s, x in zip(signs, d))) >= observed)
        return hits / 2 ** len(d)
    hits = sum(1 for _ in range(resamples)
               if abs(sum(x if rng.random() < 0.5 else -x for x in d)) >= observed)
    return (hits + 1) / (resamples + 1)


def contacts(m):
    return m["collisions"]["dynamic"]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--planners", help="comma-separated; default every planner in both")
    ap.add_argument("--scenarios", help="comma-separated; default every scenario in both")
    ap.add_argument("--resamples", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    if args.resamples < 100:
        sys.exit("compare_runs: --resamples must be at least 100")
    a, b = load_all(args.a), load_all(args.b)
    keys = sorted(set(a) & set(b))
    if args.planners:
        keys = [k for k in keys if k[1] in args.planners.split(",")]
    if args.scenarios:
        keys = [k for k in keys if k[0] in args.scenarios.split(",")]
    if not keys:
        sys.exit("compare_runs: no run is in both folders")
    rng = random.Random(args.seed)
    print(f"A = {args.a}, B = {args.b}; {len(keys)} paired runs")
    print("| scenario | planner | pairs | T95 A | T95 B | B - A [95 % interval] | reached A/B "
          "| failed A/B | contacts A/B | p (contacts) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    groups = {}
    for k in keys:
        groups.setdefault((k[0], k[1]), []).append(k)
    pooled = {}
    for (scenario, planner), ks in sorted(groups.items()):
        both = [(t95(a[k]), t95(b[k])) for k in ks if t95(a[k]) is not None and t95(b[k]) is not None]
        if both:
            diffs = [y - x for x, y in both]
            lo, hi = bootstrap_interval(diffs, args.resamples, rng)
            time_cells = (f"{mean([x for x, _ in both]):.1f} | {mean([y for _, y in both]):.1f} | "
                          f"{mean(diffs):+.1f} [{lo:+.1f}, {hi:+.1f}]")
        else:
            time_cells = "- | - | -"
        cd = [contacts(b[k]) - contacts(a[k]) for k in ks]
        pooled.setdefault(planner, []).extend(cd)
        ca, cb = sum(contacts(a[k]) for k in ks), sum(contacts(b[k]) for k in ks)
        reached = (f"{sum(t95(a[k]) is not None for k in ks)}/"
                   f"{sum(t95(b[k]) is not None for k in ks)}")
        fails = f"{sum(failed(a[k]) for k in ks)}/{sum(failed(b[k]) for k in ks)}"
        print(f"| {scenario} | {planner} | {len(ks)} | {time_cells} | {reached} | {fails} | "
              f"{ca}/{cb} | {sign_flip_p(cd, args.resamples, rng):.3f} |")
    for planner, cd in sorted(pooled.items()):
        ks = [k for k in keys if k[1] == planner]
        ca, cb = sum(contacts(a[k]) for k in ks), sum(contacts(b[k]) for k in ks)
        print(f"| all | {planner} | {len(ks)} | | | | | | {ca}/{cb} | "
              f"{sign_flip_p(cd, args.resamples, rng):.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
