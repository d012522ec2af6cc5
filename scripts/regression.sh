#!/usr/bin/env bash
# Regression runs of the shipped scenarios (short horizons, fixed seeds)
# compared with the golden files in tests/regression/ by h5diff, to a relative
# tolerance of 1e-8 on every dataset and attribute except wall times
# (/run, /solver/summary, /solver/iterations, /solver/steps).
#
#   scripts/regression.sh [WOLF_BINARY]            compare (exit 1 on a difference)
#   scripts/regression.sh --update [WOLF_BINARY]   regenerate the golden files
set -uo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
fi
cd "$(dirname "$0")/.."
update=0
if [[ ${1:-} == --update ]]; then
  update=1
  shift
fi
wolf=${1:-build/apps/wolf/wolf}
golden=tests/regression
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# name | scenario | arguments
cases=(
  "formation_demo|scenarios/formation_demo.yaml|--set output.dt_s=5 --seed 1 --set disturbance.fraction_of_control=0.03 --set disturbance.interval_s=10"
  "lq_game|scenarios/lq_game.yaml|--mode falcon"
  "crossing_game|scenarios/crossing_game.yaml|--mode falcon"
  "crossing_game_rh|scenarios/crossing_game.yaml|--mode falcon-rh --set receding_horizon.horizon_s=3 --set receding_horizon.replan_interval_s=1"
  "jamming|scenarios/jamming.yaml|--mode falcon --config configs/default.yaml --set duration_s=60 --seed 3"
  "sun_blocking|scenarios/sun_blocking.yaml|--mode falcon --set duration_s=60 --seed 4"
  "crossing_game_wolf|scenarios/crossing_game.yaml|--mode wolf --set receding_horizon.horizon_s=3 --set receding_horizon.replan_interval_s=1 --set disturbance.fraction_of_control=0.03 --set disturbance.interval_s=0.5 --set wolf.lambda_translation_1_s=1 --set wolf.lambda_rotation_1_s=1 --set wolf.alpha_min_1_s=0.1 --set wolf.alpha_max_1_s=1 --set wolf.alpha_initial_1_s=1 --set wolf.v_max_1_s2=0.1 --seed 2"
  "jamming_wolf|scenarios/jamming.yaml|--mode wolf --config configs/space_games.yaml --set duration_s=60 --seed 3"
)

failures=0
for entry in "${cases[@]}"; do
  IFS='|' read -r name scenario args <<<"$entry"
  # shellcheck disable=SC2086  # the arguments are split on purpose
  if ! "$wolf" run "$scenario" -o "$work/$name.h5" --quiet $args; then
    echo "FAIL: $name: the run failed"
    failures=$((failures + 1))
    continue
  fi
  if [[ $update -eq 1 ]]; then
    cp "$work/$name.h5" "$golden/$name.h5"
    echo "updated $golden/$name.h5"
    continue
  fi
  if h5diff -p 1e-8 --exclude-path /run --exclude-path /solver/summary \
      --exclude-path /solver/iterations --exclude-path /solver/steps \
      "$golden/$name.h5" "$work/$name.h5" >"$work/$name.diff" 2>&1; then
    echo "ok: $name matches $golden/$name.h5"
  else
    echo "FAIL: $name differs from $golden/$name.h5:"
    head -20 "$work/$name.diff" | sed 's/^/  /'
    failures=$((failures + 1))
  fi
done
if [[ $update -eq 1 ]]; then
  echo "golden files regenerated in $golden/: review and commit them"
  exit $((failures != 0))
fi
if [[ $failures -ne 0 ]]; then
  echo "$failures regression case(s) failed"
  exit 1
fi
echo "all regression cases match"
