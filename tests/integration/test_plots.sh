#!/usr/bin/env bash
# scripts/plot_run.py on shipped short-run files (the regression golden files):
# non-empty figures for both games; a clear error (exit 2) for a file that
# lacks a dataset it needs.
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
for run in jamming sun_blocking; do
  if ! /usr/bin/python3 "$project/scripts/plot_run.py" "$project/tests/regression/$run.h5" -o "$work/$run"; then
    echo "FAIL: plot_run.py on $run"
    failures=$((failures + 1))
    continue
  fi
  for fig in trajectories thrust "$run"; do check_png "$work/$run/$fig.png"; done
done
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
if [[ $failures -ne 0 ]]; then
  echo "$failures plot check(s) failed"
  exit 1
fi
echo "all plot checks passed"
