#!/usr/bin/env bash
# scripts/check_jamming_metrics.py and check_sun_blocking_metrics.py: the
# games' metrics of the shipped short-run files (the regression golden
# files) agree with their recomputation from the truth states; a copy whose
# SINR is off by 1e-6 relative, whose detection intensity is off by 1e-2,
# whose wing occultation is off by 1e-6 or whose battery energy is off by
# 1e-2, is refused (exit 1).
# Usage: test_metrics_check.sh PROJECT_DIR
set -uo pipefail
project=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
check=$project/scripts/check_jamming_metrics.py
scenario=$project/scenarios/jamming.yaml
failures=0
for run in jamming jamming_wolf; do
  if ! /usr/bin/python3 "$check" "$project/tests/regression/$run.h5" "$scenario"; then
    echo "FAIL: the metrics of $run do not match the truth states"
    failures=$((failures + 1))
  fi
done
for tamper in "sinr 1e-6" "lambda_detection 1e-2"; do
  read -r name by <<<"$tamper"
  /usr/bin/python3 - "$project/tests/regression/jamming_wolf.h5" "$work/$name.h5" "$name" "$by" <<'PY'
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    d = f["metrics/jamming/" + sys.argv[3]]
    d[...] = d[()] * (1.0 + float(sys.argv[4]))
PY
  /usr/bin/python3 "$check" "$work/$name.h5" "$scenario" >"$work/out" 2>&1
  status=$?
  if [[ $status -ne 1 ]] || ! grep -q "^$name .*MISMATCH" "$work/out"; then
    echo "FAIL: $name off by $by not refused (exit $status)"
    cat "$work/out"
    failures=$((failures + 1))
  fi
done
sb_check=$project/scripts/check_sun_blocking_metrics.py
sb_scenario=$project/scenarios/sun_blocking.yaml
if ! /usr/bin/python3 "$sb_check" "$project/tests/regression/sun_blocking.h5" "$sb_scenario"; then
  echo "FAIL: the metrics of sun_blocking do not match the truth states"
  failures=$((failures + 1))
fi
for tamper in "kappa_plus 1e-6" "battery_energy_J 1e-2"; do
  read -r name by <<<"$tamper"
  /usr/bin/python3 - "$project/tests/regression/sun_blocking.h5" "$work/$name.h5" "$name" "$by" <<'PY'
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    d = f["metrics/sun_blocking/" + sys.argv[3]]
    d[...] = d[()] * (1.0 + float(sys.argv[4]))
PY
  /usr/bin/python3 "$sb_check" "$work/$name.h5" "$sb_scenario" >"$work/out" 2>&1
  status=$?
  if [[ $status -ne 1 ]] || ! grep -q "^$name .*MISMATCH" "$work/out"; then
    echo "FAIL: sun-blocking $name off by $by not refused (exit $status)"
    cat "$work/out"
    failures=$((failures + 1))
  fi
done
exit $((failures > 0))
