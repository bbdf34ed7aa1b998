#!/usr/bin/env python3
"""Sorts the dynamic contacts of recorded `dep explore` runs by what the robot knew before them.

Usage: tools/contact_causes.py DIR [--speed V] [--accel A] [--gap G] [--runs]
  DIR holds DIR/<scenario>/<seed>/metrics.json (as written by scripts/explore-targets.sh).

Each contact in `dynamic_collision_causes` falls in one class:
- never seen: the camera never confirmed a track of that person before the contact;
- seen too late: the person's last track was first seen less than the dodge time before the
  contact, the time a robot at rest needs to move its box G (default 0.5 m: half a person plus
  half the robot) sideways at top speed V and acceleration A (defaults 0.3 m/s, 0.5 m/s^2,
  RobotParams). A person who walks at the robot from out of view and is seen then cannot be
  dodged by any planner;
- lost from view: seen long enough before, but not tracked in the 3 s before the contact (the
  session's tracked_before window): the person came back out of view;
- tracked out of view: tracked in the 3 s before (a track coasting on its last velocity), but out
  of the camera's view for more than the dodge time before the contact: the person turned or
  came on where the camera did not look;
- tracked: tracked in the 3 s before, seen at least the dodge time before, and in view within the
  dodge time before the contact: the planner knew.
Per scenario it prints the counts; --runs adds one row per contact.
"""
import argparse
import json
import sys
from pathlib import Path


def dodge_time(gap_m, speed, accel):
    ramp = speed / accel
    ramp_m = 0.5 * speed * ramp
    if gap_m <= 2.0 * ramp_m:
        return 2.0 * (gap_m / accel) ** 0.5
    return ramp + (gap_m - ramp_m) / speed


def classify(c, dodge_s):
    if c.get("first_seen_s") is None:
        return "never seen"
    if c["time_s"] - c["first_seen_s"] < dodge_s:
        return "seen too late"
    if not c.get("tracked_before"):
        return "lost from view"
    in_view = c.get("last_in_view_s")
    if in_view is None or c["time_s"] - in_view > dodge_s:
        return "tracked out of view"
    return "tracked"


CLASSES = ["never seen", "seen too late", "lost from view", "tracked out of view", "tracked"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--speed", type=float, default=0.3)
    ap.add_argument("--accel", type=float, default=0.5)
    ap.add_argument("--gap", type=float, default=0.5)
    ap.add_argument("--runs", action="store_true")
    args = ap.parse_args()
    if args.speed <= 0 or args.accel <= 0 or args.gap < 0:
        sys.exit("--speed and --accel must be > 0, --gap >= 0")
    dodge_s = dodge_time(args.gap, args.speed, args.accel)
    table = {}
    files = sorted(Path(args.dir).glob("*/*/metrics.json"))
    if not files:
        sys.exit(f"no runs under {args.dir}")
    for m in files:
        scenario, seed = m.parent.parent.name, m.parent.name
        row = table.setdefault(scenario, {"runs": 0, **{k: 0 for k in CLASSES}})
        row["runs"] += 1
        for c in json.load(open(m)).get("dynamic_collision_causes", []):
            k = classify(c, dodge_s)
            row[k] += 1
            if args.runs:
                seen = "-" if c.get("first_seen_s") is None else f"{c['time_s'] - c['first_seen_s']:.1f}"
                robot = ", ".join(f"{x:.2f}" for x in c["robot_position"])
                person = ", ".join(f"{x:.2f}" for x in c["walker_position"])
                print(f"{scenario} {seed} t {c['time_s']:.1f} s: {k}; {c['walker_name']} at "
                      f"({person}), robot at ({robot}); first seen {seen} s before")
    print(f"dodge time {dodge_s:.2f} s (gap {args.gap} m at {args.speed} m/s, {args.accel} m/s^2)")
    print("| scenario | runs | " + " | ".join(CLASSES) + " | total |")
    print("|---|---|" + "---|" * (len(CLASSES) + 1))
    total = {k: 0 for k in CLASSES}
    runs = 0
    for scenario, row in sorted(table.items()):
        runs += row["runs"]
        for k in CLASSES:
            total[k] += row[k]
        print(f"| {scenario} | {row['runs']} | " + " | ".join(str(row[k]) for k in CLASSES) +
              f" | {sum(row[k] for k in CLASSES)} |")
    print(f"| total | {runs} | " + " | ".join(str(total[k]) for k in CLASSES) +
          f" | {sum(total.values())} |")


if __name__ == "__main__":
    main()
