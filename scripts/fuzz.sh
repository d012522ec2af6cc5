#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer into build-fuzz/, then runs each for a bounded
# time on a copy of its committed seed corpus (tests/fuzz/corpus/<target>).
# Prints each target's executions, corpus size and crashes; exits 1 if any
# target crashed (the reproducer is kept in build-fuzz/findings/). The
# mutation sequence is seeded (-seed=1): a run is repeatable up to how many
# inputs the time allows.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60)
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
fi
seconds=${1:-60}

cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DWOLF_SANITIZE=address,undefined,fuzzer-no-link -DWOLF_BUILD_TESTS=OFF \
  -DWOLF_BUILD_FUZZERS=ON >/dev/null
cmake --build build-fuzz -j2 --target fuzz_input fuzz_summarize

mkdir -p build-fuzz/findings
crashed=0
for target in input summarize; do
  corpus=build-fuzz/corpus-$target
  mkdir -p "$corpus"
  cp -n tests/fuzz/corpus/$target/* "$corpus"/
  log=build-fuzz/fuzz_$target.log
  status=0
  ASAN_OPTIONS=detect_leaks=0 build-fuzz/tests/fuzz/fuzz_$target "$corpus" \
    -seed=1 -max_total_time="$seconds" -max_len=16384 -timeout=30 -rss_limit_mb=4096 \
    -artifact_prefix=build-fuzz/findings/$target- -print_final_stats=1 >"$log" 2>&1 || status=$?
  runs=$(grep -oE '^Done [0-9]+ runs' "$log" | grep -oE '[0-9]+' || echo 0)
  size=$(find "$corpus" -type f | wc -l)
  if [[ $status -ne 0 ]]; then
    crashed=1
    echo "fuzz_$target: CRASH after $runs runs (exit $status); reproducer in build-fuzz/findings/"
    grep -m1 -A12 -E 'ERROR: |runtime error|uncaught exception|deadly signal' "$log" || tail -20 "$log"
  else
    echo "fuzz_$target: $runs executions in $seconds s, corpus of $size inputs, 0 crashes"
  fi
done
exit "$crashed"
