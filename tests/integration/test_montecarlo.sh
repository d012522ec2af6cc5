#!/usr/bin/env bash
# Local Monte Carlo campaigns: manifest, seeds reproducible alone and
# distinct across indices, and resume after a kill (every run complete
# exactly once).
# Usage: test_montecarlo.sh WOLF_BINARY PROJECT_DIR
set -uo pipefail
wolf=$1
project=$2
work=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -- "-$p" 2>/dev/null; done; rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
mc="$project/scripts/montecarlo.sh"
demo="$project/scenarios/formation_demo.yaml"
disturbed=(--set disturbance.fraction_of_control=0.03 --set disturbance.interval_s=10 --set output.dt_s=10)

bash "$mc" -s "$demo" -n 4 -o "$work/a" -m propagate -S 7 -j 2 -w "$wolf" -- "${disturbed[@]}" >/dev/null \
  || fail "campaign a"
[[ $(tail -n +2 "$work/a/manifest.csv" | grep -c ",ok,") -eq 4 ]] || fail "manifest of a: $(cat "$work/a/manifest.csv")"
head -1 "$work/a/manifest.csv" | grep -q "^index,seed,mode,status,path,wall_time_s$" || fail "manifest header"

# Run 2 alone with its seed reproduces the campaign's file.
seed2=$((7 * 1000003 + 2))
"$wolf" run "$demo" --mode propagate --seed "$seed2" -o "$work/alone.h5" --quiet "${disturbed[@]}" || fail "run alone"
h5diff --exclude-path /run "$work/a/propagate/run_2.h5" "$work/alone.h5" >/dev/null || fail "run 2 alone differs"
/usr/bin/python3 - "$work/a/propagate" <<'PY' || fail "different indices give the same numbers"
import sys, h5py, numpy as np
d = sys.argv[1]
x = [h5py.File(f"{d}/run_{i}.h5", "r")["agents/inspector/truth/x"][:] for i in range(4)]
assert all(not np.array_equal(x[0], x[i]) for i in range(1, 4))
PY

# Resume: kill a campaign midway, rerun, every run complete exactly once.
crossing="$project/scenarios/crossing_game.yaml"
setsid bash "$mc" -s "$crossing" -n 6 -o "$work/b" -m falcon -j 1 -w "$wolf" -- --set falcon.nash_certificate=off >/dev/null 2>&1 &
pids+=($!)
for _ in $(seq 1 300); do
  [[ $(ls "$work/b/falcon/"run_*.csv 2>/dev/null | wc -l) -ge 2 ]] && break
  sleep 0.05
done
kill -- "-${pids[0]}" 2>/dev/null
wait "${pids[0]}" 2>/dev/null
done_before=$(ls "$work/b/falcon/"run_*.csv 2>/dev/null | wc -l)
[[ $done_before -ge 2 && $done_before -lt 6 ]] || fail "kill midway left $done_before of 6 runs"
bash "$mc" -s "$crossing" -n 6 -o "$work/b" -m falcon -j 2 -w "$wolf" -- --set falcon.nash_certificate=off >/dev/null \
  || fail "resumed campaign"
[[ $(tail -n +2 "$work/b/manifest.csv" | grep -c ",ok,") -eq 6 ]] || fail "manifest of b: $(cat "$work/b/manifest.csv")"
[[ $(tail -n +2 "$work/b/manifest.csv" | cut -d, -f1 | sort -u | wc -l) -eq 6 ]] || fail "duplicate runs"
/usr/bin/python3 - "$work/b/falcon" <<'PY' || fail "incomplete result files"
import sys, h5py
for i in range(6):
    with h5py.File(f"{sys.argv[1]}/run_{i}.h5", "r") as f:
        assert f.attrs["complete"] == 1
PY

# The campaign's summary reads the manifest.
"$wolf" summarize "$work/b/manifest.csv" >"$work/summary.txt" || fail "summarize"
grep -q "mode falcon: 6 runs, 0 failed" "$work/summary.txt" || fail "summary: $(cat "$work/summary.txt")"
"$wolf" summarize --json "$work/a/manifest.csv" | /usr/bin/python3 -c "
import json, sys
d = json.load(sys.stdin)
assert d['modes'][0]['mode'] == 'propagate' and d['modes'][0]['runs'] == 4, d
" || fail "summarize --json"

if [[ $failures -ne 0 ]]; then
  echo "$failures Monte Carlo check(s) failed"
  exit 1
fi
echo "all Monte Carlo checks passed"
