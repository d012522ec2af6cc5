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
failures=0
# agrees CHECK RUN SCENARIO: the check passes on the golden file RUN.
agrees() {
  if ! /usr/bin/python3 "$project/scripts/$1" "$project/tests/regression/$2.h5" "$project/scenarios/$3"; then
    echo "FAIL: the metrics of $2 do not match the truth states"
    failures=$((failures + 1))
  fi
}
# refuses CHECK RUN SCENARIO GROUP NAME BY: a copy of RUN with metric NAME
# scaled by 1 + BY is refused (exit 1, the metric named as a mismatch).
refuses() {
  local check=$1 run=$2 scenario=$3 group=$4 name=$5 by=$6
  /usr/bin/python3 - "$project/tests/regression/$run.h5" "$work/$name.h5" "metrics/$group/$name" "$by" <<'PY'
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    d = f[sys.argv[3]]
    d[...] = d[()] * (1.0 + float(sys.argv[4]))
PY
  /usr/bin/python3 "$project/scripts/$check" "$work/$name.h5" "$project/scenarios/$scenario" >"$work/out" 2>&1
  local status=$?
  if [[ $status -ne 1 ]] || ! grep -q "^$name .*MISMATCH" "$work/out"; then
    echo "FAIL: $group $name off by $by not refused (exit $status)"
    cat "$work/out"
    failures=$((failures + 1))
  fi
}
agrees check_jamming_metrics.py jamming jamming.yaml
agrees check_jamming_metrics.py jamming_wolf jamming.yaml
refuses check_jamming_metrics.py jamming_wolf jamming.yaml jamming sinr 1e-6
refuses check_jamming_metrics.py jamming_wolf jamming.yaml jamming lambda_detection 1e-2
agrees check_sun_blocking_metrics.py sun_blocking sun_blocking.yaml
refuses check_sun_blocking_metrics.py sun_blocking sun_blocking.yaml sun_blocking kappa_plus 1e-6
refuses check_sun_blocking_metrics.py sun_blocking sun_blocking.yaml sun_blocking battery_energy_J 1e-2
exit $((failures > 0))
