#!/usr/bin/env bash
# The figures a reader compares with the paper's: the jamming story (WOLF,
# the full 600 s pass, seed 1), the sun-blocking story (WOLF, the main job's
# full 2850 s game, seed 0) and, given campaign manifests, the campaign
# figures (violations per mode, the WOLF runs' tube utilisation).
#
#   scripts/paper_figures.sh [-o OUTDIR] [-w WOLF] [-f png|pdf] [-m MANIFEST.csv]... [-- WOLF_ARGS...]
#
# Writes OUTDIR/jamming/ and OUTDIR/sun_blocking/ (scripts/plot_run.py:
# trajectories, pointing, SINR with the 5 dB line and P_det or occlusion with
# battery and panel-gain shading, normalised thrust, the truth inside its
# tube), each next to the run's file (run.h5), and OUTDIR/campaign/
# (scripts/plot_montecarlo.py) when manifests are given (-m, repeated), e.g.
# the paper's table and the 500 WOLF runs. Defaults: OUTDIR out/figures,
# the project's build of wolf (set up first), png. WOLF_ARGS go to both
# runs.
set -euo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
fi
cd "$(dirname "$0")/.."
out=out/figures wolf="" format=png manifests=()
while getopts "o:w:f:m:" opt; do
  case $opt in
    o) out=$OPTARG ;;
    w) wolf=$OPTARG ;;
    f) format=$OPTARG ;;
    m) manifests+=("$OPTARG") ;;
    *) echo "usage: $0 --help" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [[ -z $wolf ]]; then
  scripts/setup.sh >/dev/null
  wolf=build/apps/wolf/wolf
fi
mkdir -p "$out/jamming" "$out/sun_blocking"
"$wolf" run scenarios/jamming.yaml --config configs/space_games.yaml --seed 1 \
  --set falcon.nash_certificate=off -o "$out/jamming/run.h5" "$@"
"$wolf" run scenarios/sun_blocking.yaml --config configs/space_games.yaml --seed 0 \
  -o "$out/sun_blocking/run.h5" "$@"
for game in jamming sun_blocking; do
  /usr/bin/python3 scripts/plot_run.py "$out/$game/run.h5" -o "$out/$game" --format "$format"
done
if [[ ${#manifests[@]} -gt 0 ]]; then
  /usr/bin/python3 scripts/plot_montecarlo.py "${manifests[@]}" -o "$out/campaign" --format "$format"
fi
