#!/usr/bin/env bash
# Sets up and builds the project, then runs the default scenario, writing
# out/formation_demo.h5 and printing its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh > /dev/null
mkdir -p out
build/apps/wolf/wolf run scenarios/formation_demo.yaml -o out/formation_demo.h5 "$@"
