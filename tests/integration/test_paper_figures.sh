#!/usr/bin/env bash
# scripts/paper_figures.sh over short games (60 s of each): both stories'
# runs and figures, and the campaign figures of a manifest.
# Usage: test_paper_figures.sh WOLF PROJECT_DIR
set -uo pipefail
wolf=$1 project=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
manifest="$work/manifest.csv"
{
  echo "index,seed,mode,status,path,wall_time_s"
  echo "0,0,falcon,ok,$project/tests/regression/jamming.h5,1"
  echo "0,3,wolf,ok,$project/tests/regression/jamming_wolf.h5,1"
} >"$manifest"
if ! bash "$project/scripts/paper_figures.sh" -o "$work/fig" -w "$wolf" -m "$manifest" -- \
  --set duration_s=60 >"$work/log" 2>&1; then
  echo "FAIL: paper_figures.sh exited with an error"
  cat "$work/log"
  exit 1
fi
for figure in jamming/run.h5 jamming/jamming.png jamming/tube.png jamming/thrust.png \
  jamming/trajectories.png sun_blocking/run.h5 sun_blocking/sun_blocking.png sun_blocking/tube.png \
  campaign/violation_rates.png campaign/tube_utilisation.png; do
  if [[ ! -s "$work/fig/$figure" ]]; then
    echo "FAIL: paper_figures.sh wrote no $figure"
    failures=$((failures + 1))
  fi
done
if [[ $(grep -c "^wolf: 6 steps" "$work/log") -ne 2 ]]; then
  echo "FAIL: the WOLF arguments (60 s games: 6 steps each) did not reach both runs"
  failures=$((failures + 1))
fi
if [[ $(grep -c "^  story: " "$work/log") -ne 2 ]]; then
  echo "FAIL: the runs' summaries (with each game's story) are not printed"
  failures=$((failures + 1))
fi
if [[ $failures -ne 0 ]]; then
  echo "$failures paper-figure check(s) failed"
  exit 1
fi
echo "paper figures written"
