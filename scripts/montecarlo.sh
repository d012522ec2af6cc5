#!/usr/bin/env bash
# Monte Carlo campaign on the local cores: N realisations of a scenario for
# each mode, one HDF5 file per run and a manifest (CSV).
#
#   scripts/montecarlo.sh -s SCENARIO.yaml -n RUNS -o OUTDIR [-m falcon,falcon-rh]
#                         [-S MASTER_SEED] [-j JOBS] [-c CONFIG.yaml] [-w WOLF] [-- WOLF_ARGS...]
#
# Seeds: run i (0-based) of every mode uses seed = MASTER_SEED * 1000003 + i,
# so each run can be reproduced alone with `wolf run ... --seed SEED`, and the
# same (master seed, index) gives the same numbers in any order or campaign.
# Files: OUTDIR/<mode>/run_<i>.h5 (written atomically by wolf), a status line
# per run in OUTDIR/<mode>/run_<i>.csv, and OUTDIR/manifest.csv with
#   index,seed,mode,status,path,wall_time_s
# merged from them at the end. Resumable: a rerun skips runs whose result file
# and "ok" status exist and reruns failed or missing ones.
set -uo pipefail
cd "$(dirname "$0")/.."
scenario="" runs=0 out="" modes="falcon" master=0 jobs=2 config="" wolf=build/apps/wolf/wolf
while getopts "s:n:o:m:S:j:c:w:" opt; do
  case $opt in
    s) scenario=$OPTARG ;;
    n) runs=$OPTARG ;;
    o) out=$OPTARG ;;
    m) modes=$OPTARG ;;
    S) master=$OPTARG ;;
    j) jobs=$OPTARG ;;
    c) config=$OPTARG ;;
    w) wolf=$OPTARG ;;
    *) echo "usage: see the header of $0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
extra=("$@")
if [[ -z $scenario || -z $out || ! $runs =~ ^[0-9]+$ || $runs -lt 1 || ! $master =~ ^[0-9]+$ ]]; then
  echo "montecarlo.sh: need -s SCENARIO, -o OUTDIR, -n RUNS >= 1 (and a numeric -S)" >&2
  exit 2
fi
[[ -f $scenario ]] || { echo "montecarlo.sh: no scenario $scenario" >&2; exit 2; }
export WOLF_BIN=$wolf SCENARIO=$scenario CONFIG=$config OUT=$out
export EXTRA_ARGS="${extra[*]:-}"

# One run: wolf, then its status line (written last, atomically).
run_one() {
  local mode=$1 index=$2 seed=$3
  local dir="$OUT/$mode" file="$OUT/$mode/run_$index.h5" status="$OUT/$mode/run_$index.csv"
  if [[ -f $file && -f $status ]] && grep -q ",ok," "$status"; then return 0; fi
  local config_args=()
  [[ -n $CONFIG ]] && config_args=(--config "$CONFIG")
  local start end result=ok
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
}
export -f run_one

IFS=',' read -r -a mode_list <<<"$modes"
for mode in "${mode_list[@]}"; do mkdir -p "$out/$mode"; done
for mode in "${mode_list[@]}"; do
  for ((i = 0; i < runs; ++i)); do echo "$mode $i $((master * 1000003 + i))"; done
done | xargs -P "$jobs" -L 1 bash -c 'run_one "$0" "$1" "$2"'

manifest="$out/manifest.csv"
{
  echo "index,seed,mode,status,path,wall_time_s"
  for mode in "${mode_list[@]}"; do
    for ((i = 0; i < runs; ++i)); do
      if [[ -f $out/$mode/run_$i.csv ]]; then cat "$out/$mode/run_$i.csv"
      else echo "$i,$((master * 1000003 + i)),$mode,missing,$out/$mode/run_$i.h5,"; fi
    done
  done
} >"$manifest.tmp" && mv "$manifest.tmp" "$manifest"
failed=$(tail -n +2 "$manifest" | grep -vc ",ok," || true)
echo "montecarlo.sh: $(( $(wc -l <"$manifest") - 1 - failed )) runs ok, $failed failed or missing; manifest $manifest"
[[ $failed -eq 0 ]]
