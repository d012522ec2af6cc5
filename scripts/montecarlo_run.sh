#!/usr/bin/env bash
# One run of a Monte Carlo campaign (called by scripts/montecarlo.sh, locally
# or as a Slurm array task): wolf, then its status line, written last and
# atomically. Skips a run whose result file and "ok" status exist.
#
#   scripts/montecarlo_run.sh MODE INDEX SEED
#   scripts/montecarlo_run.sh --task RUNLIST    (line SLURM_ARRAY_TASK_ID + 1 of RUNLIST)
# Environment: WOLF_BIN, SCENARIO, CONFIG (may be empty), OUT, EXTRA_ARGS.
set -uo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
fi
if [[ ${1:-} == --task ]]; then
  line=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$2")
  read -r mode index seed <<<"$line"
else
  mode=$1 index=$2 seed=$3
fi
dir="$OUT/$mode" file="$OUT/$mode/run_$index.h5" status="$OUT/$mode/run_$index.csv"
if [[ -f $file && -f $status ]] && grep -q ",ok," "$status"; then exit 0; fi
config_args=()
[[ -n $CONFIG ]] && config_args=(--config "$CONFIG")
result=ok
rm -f "$file".tmp.*  # left by a run killed while writing (never named like a result)
start=$(date +%s.%N)
# shellcheck disable=SC2086  # extra arguments are split on purpose
if ! "$WOLF_BIN" run "$SCENARIO" --mode "$mode" --seed "$seed" -o "$file" --quiet \
    "${config_args[@]}" $EXTRA_ARGS 2>"$dir/run_$index.log"; then
  result=failed
fi
end=$(date +%s.%N)
printf '%s,%s,%s,%s,%s,%.3f\n' "$index" "$seed" "$mode" "$result" "$file" \
  "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" >"$status.tmp" && mv "$status.tmp" "$status"
