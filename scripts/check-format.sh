#!/usr/bin/env bash
# Fails if any C++ file differs from clang-format's output (.clang-format, Google base).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.h' '*.cc' '*.cpp' 2>/dev/null || find include src tests apps bench -name '*.h' -o -name '*.cc')
if ! clang-format --dry-run --Werror "${files[@]}"; then
  echo "check-format: run 'clang-format -i' on the files above" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files clean"
