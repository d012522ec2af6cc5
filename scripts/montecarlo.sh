#!/usr/bin/env bash
# Monte Carlo campaign on the local cores: N realisations of a scenario for
# each mode, one HDF5 file per run and a manifest (CSV).
#
#   scripts/montecarlo.sh -s SCENARIO.yaml -n RUNS -o OUTDIR [-m falcon,falcon-rh]
#                         [-S MASTER_SEED] [-j JOBS] [-c CONFIG.yaml] [-w WOLF] [-b local|slurm]
#                         [-- WOLF_ARGS...]
#
# Seeds: run i (0-based) of every mode uses seed = MASTER_SEED * 1000003 + i,
# so each run can be reproduced alone with `wolf run ... --seed SEED`, and the
# same (master seed, index) gives the same numbers in any order or campaign.
# Backends (-b): local (default; -j parallel runs on this machine) or slurm
# (an sbatch job array on the current cluster, one task per run; the script
# waits for the array, then merges the manifest the same way).
# Files: OUTDIR/<mode>/run_<i>.h5 (written atomically by wolf), a status line
# per run in OUTDIR/<mode>/run_<i>.csv, and OUTDIR/manifest.csv with
#   index,seed,mode,status,path,wall_time_s
# merged from them at the end. Resumable: a rerun skips runs whose result file
# and "ok" status exist and reruns failed or missing ones.
set -uo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
fi
cd "$(dirname "$0")/.."
scenario="" runs=0 out="" modes="falcon" master=0 jobs=2 config="" wolf=build/apps/wolf/wolf
backend=local
while getopts "s:n:o:m:S:j:c:w:b:" opt; do
  case $opt in
    s) scenario=$OPTARG ;;
    n) runs=$OPTARG ;;
    o) out=$OPTARG ;;
    m) modes=$OPTARG ;;
    S) master=$OPTARG ;;
    j) jobs=$OPTARG ;;
    c) config=$OPTARG ;;
    w) wolf=$OPTARG ;;
    b) backend=$OPTARG ;;
    *) echo "usage: $0 --help" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
extra=("$@")
if [[ -z $scenario || -z $out || ! $runs =~ ^[0-9]+$ || $runs -lt 1 || ! $master =~ ^[0-9]+$ ]]; then
  echo "montecarlo.sh: need -s SCENARIO, -o OUTDIR, -n RUNS >= 1 (and a numeric -S)" >&2
  exit 2
fi
[[ -f $scenario ]] || { echo "montecarlo.sh: no scenario $scenario" >&2; exit 2; }
[[ $backend == local || $backend == slurm ]] || {
  echo "montecarlo.sh: -b must be local or slurm" >&2
  exit 2
}
export WOLF_BIN=$wolf SCENARIO=$scenario CONFIG=$config OUT=$out
export EXTRA_ARGS="${extra[*]:-}"

IFS=',' read -r -a mode_list <<<"$modes"
for mode in "${mode_list[@]}"; do mkdir -p "$out/$mode"; done
runlist="$out/runs.txt"
for mode in "${mode_list[@]}"; do
  for ((i = 0; i < runs; ++i)); do echo "$mode $i $((master * 1000003 + i))"; done
done >"$runlist"

if [[ $backend == local ]]; then
  xargs -P "$jobs" -L 1 scripts/montecarlo_run.sh <"$runlist"
else
  # One array task per run; sbatch exports this environment to the tasks.
  # Without accounting there is no sacct: squeue lists the array until every
  # task has ended ("Invalid job id" also means it has).
  tasks=$(wc -l <"$runlist")
  job=$(sbatch --parsable --array="0-$((tasks - 1))" --job-name=wolf-mc \
    --output="$out/slurm_%A_%a.out" --chdir="$PWD" \
    --wrap="scripts/montecarlo_run.sh --task $runlist") || {
    echo "montecarlo.sh: sbatch failed" >&2
    exit 1
  }
  job=${job%%;*}
  echo "montecarlo.sh: submitted Slurm array job $job ($tasks tasks)"
  while [[ -n $(squeue -h -j "$job" 2>/dev/null) ]]; do sleep 0.5; done
fi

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
