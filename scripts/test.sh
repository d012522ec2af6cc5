#!/usr/bin/env bash
# Sets up and builds the project, then runs the whole test suite: every ctest
# test of the optimised build (unit, integration, slow; benchmarks are built
# but not timed here), the fast tests again under AddressSanitizer and
# UndefinedBehaviorSanitizer (scripts/sanitize.sh), and the two libFuzzer
# targets for 60 s each on their seed corpora (scripts/fuzz.sh).
# Usage: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
fi
scripts/setup.sh --test-tools
ctest --test-dir build --output-on-failure -j2
scripts/sanitize.sh
scripts/fuzz.sh 60
