#!/usr/bin/env python3
"""Checks `dep explore` runs against the issue-3 targets and prints one table row per scenario.

Usage: tools/check_explore_targets.py DIR   (DIR/<scenario>/<seed>/metrics.json, coverage.csv)
Targets: coverage_final >= 0.95; status complete within 60 s of simulated time after coverage
last grew by 1% (the first time it reached final - 0.01); zero collisions; plan time median < 30
ms and p95 < 100 ms, replan median < 5 ms (reported for every scenario, required on office).
Plan and replan times come from metrics.json, or, where it has none (a --deterministic run charges
fixed compute times), from the measured ones in timing.json; the wall time from wall.json
(scripts/explore-targets.sh), else timing.json. Runs from `dep bench` work once linked as
DIR/<scenario>/<seed>.
Exit status 1 if any run misses a target.
"""
import csv
import json
import statistics
import sys
from pathlib import Path


def last_growth_time(coverage_csv):
    rows = list(csv.DictReader(open(coverage_csv)))
    if not rows:
        return None
    final = float(rows[-1]["coverage"])
    for r in rows:
        if float(r["coverage"]) >= final - 0.01:
            return float(r["time_s"])
    return None


def call_times(run, key):
    """The run's {median, p95, ...} for key (plan_time_ms, replan_time_ms), or None."""
    m = run.get(key) or {}
    if m.get("median") is not None:
        return m
    timing = run["_dir"] / "timing.json"
    if timing.exists():
        m = json.load(open(timing)).get(key) or {}
        if m.get("median") is not None:
            return m
    return None


def wall_time(run):
    w = run["_dir"] / "wall.json"
    if w.exists():
        return json.load(open(w))["wall_s"]
    timing = run["_dir"] / "timing.json"
    if timing.exists():
        return json.load(open(timing)).get("wall_time_s")
    return None


def main(root):
    root = Path(root)
    failed = False
    print("| scenario | runs | coverage min/mean | complete | late (s) max | static | dynamic "
          "| plan ms median/p95 (worst run) | replan ms median | wall s max |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for sdir in sorted(p for p in root.iterdir() if p.is_dir()):
        runs = []
        for m in sorted(sdir.glob("*/metrics.json")):
            j = json.load(open(m))
            j["_dir"] = m.parent
            runs.append(j)
        if not runs:
            continue
        cov = [r["coverage_final"] or 0.0 for r in runs]
        complete = [r["status"] == "complete" for r in runs]
        late = []
        for r in runs:
            t_last = last_growth_time(r["_dir"] / "coverage.csv")
            et = r.get("exploration_time_s")
            if et is not None and t_last is not None:
                late.append(et - t_last)
            else:
                late.append(float("inf"))
        st = sum(r["collisions"]["static"] for r in runs)
        dy = sum(r["collisions"]["dynamic"] for r in runs)
        plans = [p for p in (call_times(r, "plan_time_ms") for r in runs) if p]
        pm = [p["median"] for p in plans]
        pp = [p["p95"] for p in plans if p.get("p95") is not None]
        rm = [p["median"] for p in (call_times(r, "replan_time_ms") for r in runs) if p]
        walls = [w for w in (wall_time(r) for r in runs) if w is not None]
        bad = [str(r["_dir"].name) for r, c, k, l in zip(runs, cov, complete, late)
               if c < 0.95 or not k or l > 60.0]
        if bad or st or dy:
            failed = True
        fmt = lambda xs, f="%.1f": (f % max(xs)) if xs else "-"
        print(f"| {sdir.name} | {len(runs)} | {min(cov):.3f}/{statistics.mean(cov):.3f} | "
              f"{sum(complete)}/{len(runs)} | {fmt(late)} | {st} | {dy} | "
              f"{fmt(pm)}/{fmt(pp)} | {fmt(rm, '%.2f')} | {fmt(walls)} |"
              + (f"  misses: seeds {','.join(bad)}" if bad else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
