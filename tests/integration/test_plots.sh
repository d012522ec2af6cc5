#!/usr/bin/env bash
# scripts/plot_run.py on shipped short-run files (the regression golden files):
# non-empty figures for both games and the tube figure of a WOLF run; a clear
# error (exit 2) for a file that lacks a dataset it needs.
# Usage: test_plots.sh PROJECT_DIR
set -uo pipefail
project=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
check_png() {
  if [[ ! -s "$1" ]] || ! head -c 8 "$1" | grep -q PNG; then
    echo "FAIL: $1 missing or not a PNG"
    failures=$((failures + 1))
  fi
}
for run in jamming sun_blocking jamming_wolf; do
  if ! /usr/bin/python3 "$project/scripts/plot_run.py" "$project/tests/regression/$run.h5" -o "$work/$run"; then
    echo "FAIL: plot_run.py on $run"
    failures=$((failures + 1))
    continue
  fi
  for fig in trajectories thrust "${run%_wolf}"; do check_png "$work/$run/$fig.png"; done
done
check_png "$work/jamming_wolf/tube.png"  # a WOLF run: the truth in its tube
[[ ! -e "$work/jamming/tube.png" ]] || { echo "FAIL: a tube figure without tubes"; failures=$((failures + 1)); }
/usr/bin/python3 "$project/scripts/plot_run.py" "$project/tests/regression/jamming.h5" -o "$work/pdf" --format pdf \
  && [[ -s "$work/pdf/jamming.pdf" ]] || { echo "FAIL: PDF output"; failures=$((failures + 1)); }
# A copy without the SINR dataset.
/usr/bin/python3 - "$project/tests/regression/jamming.h5" "$work/broken.h5" <<'PY'
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    del f["metrics/jamming/sinr_dB"]
PY
/usr/bin/python3 "$project/scripts/plot_run.py" "$work/broken.h5" -o "$work/broken" 2>"$work/err"
status=$?
if [[ $status -ne 2 ]] || ! grep -q "missing dataset metrics/jamming/sinr_dB" "$work/err"; then
  echo "FAIL: missing dataset not reported clearly (exit $status)"
  cat "$work/err"
  failures=$((failures + 1))
fi
# Campaign figures from a manifest of shipped runs in every mode (a WOLF
# file with its tube metrics stripped must be reported).
manifest="$work/manifest.csv"
{
  echo "index,seed,mode,status,path,wall_time_s"
  echo "0,0,falcon,ok,$project/tests/regression/crossing_game.h5,1"
  echo "0,0,falcon-rh,ok,$project/tests/regression/crossing_game_rh.h5,1"
  echo "0,2,wolf,ok,$project/tests/regression/crossing_game_wolf.h5,1"
  echo "0,3,wolf,ok,$project/tests/regression/jamming_wolf.h5,1"
  echo "1,4,wolf,failed,$work/none.h5,1"
} >"$manifest"
if /usr/bin/python3 "$project/scripts/plot_montecarlo.py" "$manifest" -o "$work/mc"; then
  check_png "$work/mc/violation_rates.png"
  check_png "$work/mc/tube_utilisation.png"
else
  echo "FAIL: plot_montecarlo.py on a manifest"
  failures=$((failures + 1))
fi
# 50 runs without a violation: the Wilson interval's lower end rounds to
# ~1e-18 above the rate 0 at this n, which must not reach the error bars.
{
  echo "index,seed,mode,status,path,wall_time_s"
  for i in $(seq 0 49); do echo "$i,$i,wolf,ok,$project/tests/regression/jamming_wolf.h5,1"; done
} >"$work/fifty.csv"
if /usr/bin/python3 "$project/scripts/plot_montecarlo.py" "$work/fifty.csv" -o "$work/mc_fifty"; then
  check_png "$work/mc_fifty/violation_rates.png"
else
  echo "FAIL: plot_montecarlo.py on 50 runs without a violation"
  failures=$((failures + 1))
fi
# The same runs listed by two manifests (a campaign's runs copied into a
# larger one) are one run each.
/usr/bin/python3 "$project/scripts/plot_montecarlo.py" "$work/fifty.csv" "$work/fifty.csv" -o "$work/mc_twice" >"$work/out"
if ! grep -q "wolf: 0 of 50 runs violating" "$work/out"; then
  echo "FAIL: plot_montecarlo.py counted runs listed twice more than once"
  cat "$work/out"
  failures=$((failures + 1))
fi
# Runs of the same mode and seed from different scenarios are different runs.
{
  echo "index,seed,mode,status,path,wall_time_s"
  echo "0,0,wolf,ok,$project/tests/regression/crossing_game_wolf.h5,1"
} >"$work/other.csv"
{
  echo "index,seed,mode,status,path,wall_time_s"
  echo "0,0,wolf,ok,$project/tests/regression/jamming_wolf.h5,1"
} >"$work/jamming.csv"
/usr/bin/python3 "$project/scripts/plot_montecarlo.py" "$work/other.csv" "$work/jamming.csv" -o "$work/mc_two" >"$work/out"
if ! grep -q "wolf: [0-9]* of 2 runs violating" "$work/out"; then
  echo "FAIL: plot_montecarlo.py merged runs of two scenarios with the same mode and seed"
  cat "$work/out"
  failures=$((failures + 1))
fi
/usr/bin/python3 - "$project/tests/regression/crossing_game_wolf.h5" "$work/no_tube.h5" <<'PY'
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    del f["metrics/tube"]
PY
echo "index,seed,mode,status,path,wall_time_s" >"$work/broken.csv"
echo "0,0,wolf,ok,$work/no_tube.h5,1" >>"$work/broken.csv"
/usr/bin/python3 "$project/scripts/plot_montecarlo.py" "$work/broken.csv" -o "$work/mc_broken" 2>"$work/err"
status=$?
if [[ $status -ne 2 ]] || ! grep -q "missing dataset metrics/tube/worst_utilisation" "$work/err"; then
  echo "FAIL: plot_montecarlo.py did not report the missing tube metrics (exit $status)"
  cat "$work/err"
  failures=$((failures + 1))
fi
if [[ $failures -ne 0 ]]; then
  echo "$failures plot check(s) failed"
  exit 1
fi
echo "all plot checks passed"
