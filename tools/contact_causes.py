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

A second table says where the robot was looking and how fast it flew at each contact, from the
run's trajectory.csv (the row at or before the contact): the walker's bearing from the camera's
axis (in front: up to 60 degrees; to the side: 60-110; behind: more than 110; the camera's half
field of view is 51.6 degrees at the defaults), and the robot's horizontal speed (at rest: below
0.05 m/s; slow: below 0.8 V; at speed: 0.8 V or more). Contacts of runs without a trajectory.csv
count as "no trajectory".
"""
import argparse
import bisect
import csv
import json
import math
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
VIEWS = ["in front", "to the side", "behind"]
SPEEDS = ["at rest", "slow", "at speed"]


def read_trajectory(run_dir):
    """(times, rows) of run_dir/trajectory.csv, or None without one."""
    f = Path(run_dir) / "trajectory.csv"
    if not f.exists():
        return None
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(f))]
    return [r["time_s"] for r in rows], rows


def robot_state(trajectory, t):
    """The trajectory row at or before time t (the first row for an earlier t)."""
    times, rows = trajectory
    return rows[max(0, bisect.bisect_right(times, t + 1e-9) - 1)]


def bearing_deg(robot, walker, yaw):
    """Angle between the camera's axis (the robot's yaw) and the direction to the walker, 0-180."""
    b = math.atan2(walker[1] - robot[1], walker[0] - robot[0])
    return abs(math.degrees((b - yaw + math.pi) % (2 * math.pi) - math.pi))


def view_class(bearing):
    return "in front" if bearing <= 60.0 else "to the side" if bearing <= 110.0 else "behind"


def speed_class(speed, top_speed):
    return "at rest" if speed < 0.05 else "slow" if speed < 0.8 * top_speed else "at speed"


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
    where = {}
    for m in files:
        scenario, seed = m.parent.parent.name, m.parent.name
        row = table.setdefault(scenario, {"runs": 0, **{k: 0 for k in CLASSES}})
        place = where.setdefault(scenario, {k: 0 for k in VIEWS + SPEEDS + ["no trajectory"]})
        row["runs"] += 1
        contacts = json.load(open(m)).get("dynamic_collision_causes", [])
        trajectory = read_trajectory(m.parent) if contacts else None
        for c in contacts:
            k = classify(c, dodge_s)
            row[k] += 1
            motion = ""
            if trajectory is None:
                place["no trajectory"] += 1
            else:
                s = robot_state(trajectory, c["time_s"])
                speed = math.hypot(s["vx_mps"], s["vy_mps"])
                bearing = bearing_deg(c["robot_position"], c["walker_position"], s["yaw_rad"])
                place[view_class(bearing)] += 1
                place[speed_class(speed, args.speed)] += 1
                motion = f"; robot at {speed:.2f} m/s, walker {bearing:.0f} deg off the camera axis"
            if args.runs:
                seen = "-" if c.get("first_seen_s") is None else f"{c['time_s'] - c['first_seen_s']:.1f}"
                robot = ", ".join(f"{x:.2f}" for x in c["robot_position"])
                person = ", ".join(f"{x:.2f}" for x in c["walker_position"])
                print(f"{scenario} {seed} t {c['time_s']:.1f} s: {k}; {c['walker_name']} at "
                      f"({person}), robot at ({robot}); first seen {seen} s before{motion}")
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
    cols = VIEWS + SPEEDS + ["no trajectory"]
    print()
    print("| scenario | " + " | ".join(cols) + " |")
    print("|---|" + "---|" * len(cols))
    total = {k: 0 for k in cols}
    for scenario, place in sorted(where.items()):
        for k in cols:
            total[k] += place[k]
        print(f"| {scenario} | " + " | ".join(str(place[k]) for k in cols) + " |")
    print("| total | " + " | ".join(str(total[k]) for k in cols) + " |")


if __name__ == "__main__":
    main()
