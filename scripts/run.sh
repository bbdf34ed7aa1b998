#!/usr/bin/env bash
# The main job: builds DEP (release) and flies the built-in `cafe` scenario along its tour through
# the whole stack, printing a summary and writing out/cafe/{metrics.json,coverage.csv,
# trajectory.csv,map.bt} plus a top-down picture out/cafe/cafe.png.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target dep
mkdir -p out/cafe
build/release/bin/dep world render cafe --out out/cafe/cafe.png
build/release/bin/dep fly cafe --path scenarios/paths/cafe_tour.csv --out out/cafe --seed 1
