#!/usr/bin/env python3
"""Replays DEP's coverage-estimate stop on recorded `dep explore` runs.

Usage: tools/replay_stop_rule.py DIR [--threshold F] [--dark-fraction D] [--stat NAME] [--runs]
  DIR holds DIR/<scenario>/<seed>/{metrics.json,timing.json,coverage.csv}, as written by
  scripts/explore-targets.sh or `dep explore --out DIR/<scenario>/<seed>`.

Every DEP iteration records its census of the map in timing.json (`region`, `region_unknown`,
`open_region`, `open_region_unknown`, `sealed`, `sealed_free`; docs/explore.md). The known
fraction is DEP's: the open census's, or the closed one's where at most D of what the closing
sealed off is known free. A stop changes nothing before it fires, so ending each run at the first
iteration whose known fraction reaches the threshold gives exactly
what a run with that threshold would have done, as long as it fires no later than the recorded
end. Runs that ended at the recorded threshold without the replayed one firing are marked
"inexact" (a lower threshold than the recorded one is always exact). --stat NAME reads
NAME / NAME_unknown instead (other census variants recorded by an experimental build).

The reveal stop (docs/dep-planner.md, "The reveal stop") is replayed too, from the growth
each iteration recorded over the run's own `reveal_window_s` (`reveal_grown`): --reveal F,
--reveal-growth G and --reveal-growth-max H default to the recorded run's parameters, and
--reveal 0 turns it off. Runs recorded before it, or with it off, have no `reveal_grown`; only the
census stop is replayed there.

Per scenario it prints the runs missing the late-completion bar (status complete within 60 s
of the last 1 % of coverage growth), those below 0.95 coverage, the lowest coverage, collisions
before the stop and the mean exploration time; --runs adds one row per run.
"""
import argparse
import csv
import json
import sys
from pathlib import Path


def fraction(stats, name):
    region = stats.get(name)
    if not region:
        return None
    return 1.0 - stats[name + "_unknown"] / region


def estimate(stats, name, dark_fraction):
    """DEP's estimate and the region it is of: the open census, or the closed one where what it
    sealed off is dark and it reads higher."""
    closed = fraction(stats, name)
    if closed is None or "open_region" not in stats:
        return closed, stats.get(name)  # a run recorded before the open census
    open_ = fraction(stats, "open_region") or 0.0
    dark = stats["sealed_free"] <= dark_fraction * stats["sealed"]
    if dark and closed > open_:
        return closed, stats[name]
    return open_, stats["open_region"]


def known_fraction(stats, name, dark_fraction):
    return estimate(stats, name, dark_fraction)[0]


def revealed(stats, name, dark_fraction, reveal):
    """True if the reveal stop (fraction, growth, growth_max) fires on this iteration's stats."""
    grown = stats.get("reveal_grown")
    f_min, g_min, g_max = reveal
    f, region = estimate(stats, name, dark_fraction)
    if grown is None or not f_min or f is None or f < f_min:
        return False
    return g_min * region <= grown <= g_max * region


def replay(run_dir, threshold, name, recorded_threshold, dark_fraction, reveal=(0.0, 0.0, 0.0),
           recorded_reveal=(0.0, 0.0, 0.0)):
    metrics = json.load(open(run_dir / "metrics.json"))
    calls = json.load(open(run_dir / "timing.json"))["plan_calls"]
    coverage = [(float(r["time_s"]), float(r["coverage"]))
                for r in csv.DictReader(open(run_dir / "coverage.csv"))]
    end = metrics["exploration_time_s"]
    if end is None:
        end = metrics["duration_s"]
    status = metrics["status"]
    iterations = [c for c in calls if not c["replan"]]
    stop = None
    for c in iterations:
        f = known_fraction(c["stats"], name, dark_fraction)
        if f is not None and (f >= threshold or revealed(c["stats"], name, dark_fraction, reveal)):
            stop = c["time_s"] + c["charged_s"]
            break
    inexact = False
    if stop is not None and stop <= end + 1e-6:
        end, status = stop, "complete"
    elif status == "complete" and iterations:
        last = iterations[-1]["stats"]
        f = known_fraction(last, "region", dark_fraction)
        inexact = f is not None and ((recorded_threshold > 0 and f >= recorded_threshold) or
                                     revealed(last, "region", dark_fraction, recorded_reveal))
    flown = [(t, c) for t, c in coverage if t <= end + 1e-9] or [(0.0, 0.0)]
    final = flown[-1][1]
    last_growth = next(t for t, c in flown if c >= final - 0.01)
    late = end - last_growth if status == "complete" else float("inf")
    events = [e for e in metrics["collision_events"] if e["time_s"] <= end]
    return {
        "coverage": final,
        "late_s": late,
        "static": sum(e["kind"] == "static" for e in events),
        "dynamic": sum(e["kind"] == "dynamic" for e in events),
        "inexact": inexact,
        "time_s": end,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--threshold", type=float, default=0.955)
    ap.add_argument("--stat", default="region")
    ap.add_argument("--dark-fraction", type=float, default=0.01)
    ap.add_argument("--reveal", type=float, default=None)
    ap.add_argument("--reveal-growth", type=float, default=None)
    ap.add_argument("--reveal-growth-max", type=float, default=None)
    ap.add_argument("--runs", action="store_true")
    args = ap.parse_args()
    root = Path(args.dir)
    table = {}
    for m in sorted(root.glob("*/*/metrics.json")):
        run_dir = m.parent
        dep_params = json.load(open(m)).get("params", {}).get("dep", {})
        recorded = dep_params.get("complete_known_fraction", 0.0)
        keys = ("reveal_known_fraction", "reveal_growth", "reveal_growth_max")
        recorded_reveal = tuple(float(dep_params.get(key, 0.0)) for key in keys)
        reveal = tuple(r if a is None else a for r, a in zip(
            recorded_reveal, (args.reveal, args.reveal_growth, args.reveal_growth_max)))
        r = replay(run_dir, args.threshold, args.stat, float(recorded), args.dark_fraction, reveal,
                   recorded_reveal)
        table.setdefault(run_dir.parent.name, []).append((run_dir.name, r))
        if args.runs:
            print(f"{run_dir.parent.name} {run_dir.name}: coverage {r['coverage']:.3f}, late "
                  f"{r['late_s']:.0f} s, collisions {r['static']}/{r['dynamic']}, end "
                  f"{r['time_s']:.0f} s{' (inexact)' if r['inexact'] else ''}")
    if not table:
        sys.exit(f"no runs under {root}")
    print("| scenario | runs | late > 60 s | coverage < 0.95 | lowest coverage | static | dynamic "
          "| inexact | mean time s |")
    print("|---|---|---|---|---|---|---|---|---|")
    total = [0] * 6
    for scenario, runs in sorted(table.items()):
        rs = [r for _, r in runs]
        row = [len(rs), sum(r["late_s"] > 60 for r in rs), sum(r["coverage"] < 0.95 for r in rs),
               sum(r["static"] for r in rs), sum(r["dynamic"] for r in rs),
               sum(r["inexact"] for r in rs)]
        total = [a + b for a, b in zip(total, row)]
        print(f"| {scenario} | {row[0]} | {row[1]} | {row[2]} | "
              f"{min(r['coverage'] for r in rs):.3f} | {row[3]} | {row[4]} | {row[5]} | "
              f"{sum(r['time_s'] for r in rs) / len(rs):.0f} |")
    print(f"| total | {total[0]} | {total[1]} | {total[2]} | | {total[3]} | {total[4]} | "
          f"{total[5]} | |")


if __name__ == "__main__":
    main()
