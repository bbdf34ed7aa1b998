#!/usr/bin/env bash
# Runs the issue-3 target explorations (`dep explore` over scenarios x seeds, two at a time) and
# checks them with tools/check_explore_targets.py.
#   scripts/explore-targets.sh [--seeds N] [--jobs J] [--out DIR] [--max-time S] [--deterministic]
#                              [SCENARIO...]
# Default: the six built-in scenarios, gazebo_cafe, gazebo_maze, gazebo_field and the three
# uav_simulator worlds (the dynamic-collision target), 10 seeds each.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=10
jobs=2
out=out/targets
max_time=3600
mode=()
scenarios=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seeds) seeds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --max-time) max_time="$2"; shift 2 ;;
    --deterministic) mode=(--deterministic); shift ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    *) scenarios+=("$1"); shift ;;
  esac
done
if [[ ${#scenarios[@]} -eq 0 ]]; then
  scenarios=(cafe maze office auditorium tunnel field gazebo_cafe gazebo_maze gazebo_field
             uav_corridor uav_floorplan2 uav_tunnel)
fi
cmake --preset release >/dev/null
cmake --build --preset release --target dep >/dev/null
dep=build/release/bin/dep
mkdir -p "$out"
runs=()
for s in "${scenarios[@]}"; do
  for ((seed = 1; seed <= seeds; ++seed)); do runs+=("$s $seed"); done
done
run_one() {
  local s="$1" seed="$2" dir="$out/$1/$2"
  if [[ -f "$dir/metrics.json" ]]; then return 0; fi
  mkdir -p "$dir"
  local start end
  start=$(date +%s.%N)
  "$dep" -q explore "$s" --seed "$seed" --out "$dir" --max-time "$max_time" $mode_flag >"$dir/log.txt" 2>&1 ||
    echo "dep explore $s --seed $seed failed (see $dir/log.txt)" >&2
  end=$(date +%s.%N)
  echo "$start $end" | awk '{printf "{\"wall_s\": %.3f}\n", $2 - $1}' >"$dir/wall.json"
  echo "done: $s seed $seed"
}
export -f run_one
mode_flag="${mode[*]:-}"  # bash cannot export arrays
export out dep max_time mode_flag
printf '%s\n' "${runs[@]}" | xargs -P "$jobs" -L 1 bash -c 'run_one $0 $1'
python3 tools/contact_causes.py "$out"
python3 tools/check_explore_targets.py "$out"
