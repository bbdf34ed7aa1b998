#!/usr/bin/env python3
"""Replays DEP's stop rules, in flight and at iterations, on recorded `dep explore` runs.

Usage: tools/replay_flight_stops.py DIR [--at-iterations F] [--in-flight F] [--min-trip-left S]
                                        [--slow-known F --slow-window S --slow-growth F] [--runs]
  DIR holds DIR/<scenario>/<seed>/{metrics.json,timing.json,coverage.csv}. Record them with the
  census stop off and the in-flight check on, so every rule can fire where it would:
    dep explore SCENARIO --seed N --deterministic --max-time 3600 --out DIR/SCENARIO/N \\
        --set dep.complete_known_fraction=1 --set session.complete_check_period_s=2

A run ends at the first event that fires:
  - an iteration (timing.json plan_calls, replan false) whose estimate reaches --at-iterations;
  - an in-flight check (timing.json complete_checks) whose estimate reaches --in-flight, while the
    trip has at least --min-trip-left seconds to go (until the next iteration);
  - either, when the estimate reaches --slow-known and the map (explored_volume_m3 in
    coverage.csv) grew by less than --slow-growth times the census region over the last
    --slow-window seconds (DEP's slow-growth stop).
The estimate is DEP's: the open census, or the closed one where at most 1 % of what the closing
sealed off is known free (census_dark_fraction). No rule changes what the planner does before it
fires, so the replay is what a run with those rules would do, plus the 0.05 s charge. A run that
no rule stops ends as recorded (status and time). A miss is coverage below 0.95 or an end later
than 60 s after coverage first reached its final value minus 0.01.
"""
import argparse
import bisect
import csv
import json
import sys
from pathlib import Path

DARK_FRACTION = 0.01
CHARGE_S = 0.05


def estimate(s):
    closed = 1.0 - s["region_unknown"] / s["region"]
    open_ = 1.0 - s["open_region_unknown"] / s["open_region"]
    dark = s["sealed_free"] <= DARK_FRACTION * s["sealed"]
    return (closed, s["region"]) if dark and closed > open_ else (open_, s["open_region"])


def replay(run, args):
    metrics = json.loads((run / "metrics.json").read_text())
    timing = json.loads((run / "timing.json").read_text())
    with open(run / "coverage.csv") as f:
        rows = list(csv.DictReader(f))
    ts = [float(r["time_s"]) for r in rows]
    cov = [float(r["coverage"]) for r in rows]
    vol = [float(r["explored_volume_m3"]) for r in rows]
    plans = [c for c in timing["plan_calls"] if not c["replan"]]
    plan_times = [c["time_s"] for c in plans]
    events = [(c["time_s"], 0, c) for c in plans]
    events += [(c["time_s"], 1, c) for c in timing.get("complete_checks", [])]
    events.sort(key=lambda e: (e[0], e[1]))
    end = metrics["exploration_time_s"]
    end = ts[-1] if end is None else end
    stop, why = end, metrics["status"]
    for t, in_flight, call in events:
        if t > end:
            break
        s = call.get("stats", {})
        if not s.get("region") or not s.get("open_region"):
            continue
        known, region = estimate(s)
        slow = False
        if args.slow_known is not None and known >= args.slow_known:
            i = bisect.bisect_right(ts, t) - 1
            j = bisect.bisect_right(ts, t - args.slow_window) - 1
            if j >= 0 and i >= 0:
                voxel_m3 = vol[i] / s["known_voxels"]
                slow = (vol[i] - vol[j]) / voxel_m3 < args.slow_growth * region
        if in_flight:
            k = bisect.bisect_right(plan_times, t)
            left = plan_times[k] - t if k < len(plan_times) else float("inf")
            hit = args.in_flight is not None and known >= args.in_flight and left >= args.min_trip_left
        else:
            hit = args.at_iterations is not None and known >= args.at_iterations
        if hit or slow:
            stop = t + CHARGE_S
            why = ("in flight" if in_flight else "iteration") + (" (slow)" if slow and not hit else "")
            break
    k = bisect.bisect_right(ts, stop) - 1
    final = cov[k]
    t_last = next(ts[a] for a in range(k + 1) if cov[a] >= final - 0.01)
    complete = why != metrics["status"] or metrics["status"] == "complete"
    late = stop - t_last if complete else float("inf")
    return stop, final, late, why


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", type=Path)
    ap.add_argument("--at-iterations", type=float, default=0.955)
    ap.add_argument("--in-flight", type=float, default=None)
    ap.add_argument("--min-trip-left", type=float, default=0.0)
    ap.add_argument("--slow-known", type=float, default=None)
    ap.add_argument("--slow-window", type=float, default=20.0)
    ap.add_argument("--slow-growth", type=float, default=0.003)
    ap.add_argument("--runs", action="store_true")
    args = ap.parse_args()
    runs = sorted(p.parent for p in args.dir.glob("*/*/metrics.json"))
    if not runs:
        sys.exit(f"{args.dir}: no DIR/<scenario>/<seed>/metrics.json")
    per = {}
    total_time = total_cov = 0.0
    for run in runs:
        stop, final, late, why = replay(run, args)
        miss = final < 0.95 or late > 60.0
        sc, seed = run.parent.name, run.name
        e = per.setdefault(sc, {"runs": 0, "misses": [], "min": 1.0})
        e["runs"] += 1
        e["min"] = min(e["min"], final)
        if miss:
            e["misses"].append(seed)
        total_time += stop
        total_cov += final
        if args.runs:
            print(f"{sc} {seed}: ends {stop:.1f} s ({why}), coverage {final:.4f}, late {late:.1f} s"
                  + ("  MISS" if miss else ""))
    for sc, e in sorted(per.items()):
        print(f"{sc}: {e['runs']} runs, {len(e['misses'])} misses {','.join(e['misses'])}, "
              f"lowest coverage {e['min']:.4f}")
    n = len(runs)
    print(f"all: {n} runs, {sum(len(e['misses']) for e in per.values())} misses, "
          f"simulated time {total_time:.0f} s, mean coverage {total_cov / n:.4f}")


if __name__ == "__main__":
    main()
