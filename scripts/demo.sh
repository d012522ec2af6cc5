#!/usr/bin/env bash
# Sets up and builds the project, then runs the main job: the WOLF
# sun-blocking game over its full 2850 s, writing out/sun_blocking.h5 and
# printing its summary. Extra arguments go to `wolf run`.
set -euo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
fi
cd "$(dirname "$0")/.."
scripts/setup.sh > /dev/null
mkdir -p out
build/apps/wolf/wolf run scenarios/sun_blocking.yaml --config configs/space_games.yaml \
  -o out/sun_blocking.h5 "$@"
