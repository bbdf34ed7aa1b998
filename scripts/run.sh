#!/usr/bin/env bash
# The main job: builds DEP (release) and explores the built-in `cafe` scenario with the DEP planner
# from the sensor alone, printing live progress and a summary and writing
# out/cafe/{metrics.json,timing.json,coverage.csv,trajectory.csv,map.bt,roadmap.png}.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target dep
mkdir -p out/cafe
build/release/bin/dep explore cafe --planner dep --seed 1 --out out/cafe
