#!/usr/bin/env bash
# Builds the unit and integration tests with AddressSanitizer and
# UndefinedBehaviorSanitizer (g++, -O1, assertions on) into build-asan/ and
# runs the fast ones (ctest labels unit and integration; `slow` is left to the
# optimised build). Any sanitizer report aborts its test, so the step fails.
# Usage: scripts/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
fi
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DWOLF_SANITIZE=address,undefined -DWOLF_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j2
ctest --test-dir build-asan --output-on-failure -j2 -L 'unit|integration'
