#!/usr/bin/env bash
# Builds and runs DEP's tests: formatting, the release build with every non-slow test, then the
# smoke benchmark, then the ASan+UBSan build with the same tests. Pass --fast to skip the sanitizer build.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
bash scripts/check-format.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release -LE slow -j "$jobs"
# The smoke benchmark: every planner on two scenarios, two seeds (docs/benchmarking.md).
rm -rf build/release/bench-smoke
build/release/bin/dep -q bench --preset smoke --jobs "$jobs" --out build/release/bench-smoke
if [[ "${1:-}" != "--fast" ]]; then
  cmake --preset sanitize >/dev/null
  cmake --build --preset sanitize -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset sanitize -j "$jobs"
fi
