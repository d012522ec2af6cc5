#!/usr/bin/env bash
# The paper's Monte Carlo table: disturbance realisations of the jamming game
# in falcon, falcon-rh and wolf, then the violation rates (95 % Wilson
# intervals), tube utilisation and game metrics per mode, and the campaign
# figures. Resumable (a rerun finishes a killed campaign).
#
#   scripts/paper_table.sh [-n RUNS] [-o OUTDIR] [-j JOBS] [-b local|slurm] [-- WOLF_ARGS...]
#
# Defaults: 50 runs per mode (the paper's), OUTDIR out/paper_table, 2 jobs,
# local backend, master seed 1. About 50 x (22 + 5 + 13.5) s of CPU for the
# full 600 s pass (falcon, falcon-rh, wolf): 19 min on 2 cores.
set -euo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
fi
cd "$(dirname "$0")/.."
runs=50 out=out/paper_table jobs=2 backend=local
while getopts "n:o:j:b:" opt; do
  case $opt in
    n) runs=$OPTARG ;;
    o) out=$OPTARG ;;
    j) jobs=$OPTARG ;;
    b) backend=$OPTARG ;;
    *) echo "usage: $0 --help" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
scripts/setup.sh >/dev/null
scripts/montecarlo.sh -s scenarios/jamming.yaml -n "$runs" -o "$out" -m falcon,falcon-rh,wolf \
  -S 1 -j "$jobs" -b "$backend" -c configs/space_games.yaml -- \
  --set falcon.nash_certificate=off "$@" || true
build/apps/wolf/wolf summarize "$out/manifest.csv"
/usr/bin/python3 scripts/plot_montecarlo.py "$out/manifest.csv" -o "$out/figures"
