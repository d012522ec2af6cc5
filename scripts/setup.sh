#!/usr/bin/env bash
# Installs the Debian 12 packages WOLF needs (only when one is missing), then
# configures and builds the project (Release, 2 parallel jobs) into build/.
# Usage: scripts/setup.sh [--test-tools]   (idempotent; rebuilds incrementally)
#   --test-tools  also installs clang and its sanitizer/libFuzzer runtime
#                 (for scripts/fuzz.sh; scripts/test.sh passes it)
set -euo pipefail
cd "$(dirname "$0")/.."
case ${1:-} in
  -h | --help)
    awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
    exit 0
    ;;
esac

packages=(
  g++ cmake pkg-config clang-format
  libeigen3-dev coinor-libipopt-dev libsundials-dev libyaml-cpp-dev libcli11-dev
  libhdf5-dev hdf5-tools libgtest-dev libbenchmark-dev
  python3-numpy python3-h5py python3-matplotlib python3-yaml
  slurm-wlm munge
)
if [[ ${1:-} == --test-tools ]]; then packages+=(clang libclang-rt-14-dev); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} > 0)); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends \
    "${missing[@]}"
else
  echo "setup: all Debian packages present"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
