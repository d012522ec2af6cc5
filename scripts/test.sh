#!/usr/bin/env bash
# Sets up and builds the project, then runs the whole test suite (ctest:
# unit, integration and CLI tests; benchmarks are built but not timed here).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure -j2
