#!/usr/bin/env bash
# The method's libraries know no game: no game's name or vocabulary (its
# folder under lib/games, its players' roles, its constraints and truth
# states) in lib/runner, lib/scenario, lib/falcon, lib/tube or lib/io;
# lib/io (the file formats) links no domain library, and yaml-cpp is included
# by lib/io's sources alone.
#
#   test_generic_libraries.sh PROJECT_DIR
set -euo pipefail
project=$1
cd "$project"
failures=0

# Each game's folder name (keep_out also as keep-out / KeepOut), and the
# words of the shipped games.
words=()
for folder in lib/games/*/; do
  name=$(basename "$folder")
  [[ $name == include || $name == src ]] && continue
  words+=("${name//_/[_ -]?}")
done
words+=(jammer detection blocker battery "safe[_ -]?mode")
pattern=$(IFS='|'; echo "${words[*]}")
if hits=$(grep -rniE "$pattern" lib/runner lib/scenario lib/falcon lib/tube lib/io); then
  echo "FAIL: game vocabulary in a generic library:"
  echo "$hits"
  failures=$((failures + 1))
fi

# lib/io links only wolf_core among the project's libraries.
if grep -oE "wolf_[a-z_]+" lib/io/CMakeLists.txt | grep -vxE "wolf_io|wolf_core" >/dev/null; then
  echo "FAIL: lib/io links a domain library:"
  grep -n "target_link_libraries" lib/io/CMakeLists.txt
  failures=$((failures + 1))
fi
if grep -rn '#include "wolf/' lib/io | grep -v '"wolf/\(io\|core\)/'; then
  echo "FAIL: lib/io includes a domain header (above)"
  failures=$((failures + 1))
fi

# yaml-cpp stays inside lib/io's sources.
if grep -rln "#include <yaml-cpp" lib apps --include=*.hpp --include=*.cpp | grep -v "^lib/io/src/"; then
  echo "FAIL: yaml-cpp included outside lib/io/src (above)"
  failures=$((failures + 1))
fi

[[ $failures -eq 0 ]] && echo "ok: the generic libraries name no game; lib/io links no domain library; yaml-cpp stays in lib/io"
exit $((failures > 0))
