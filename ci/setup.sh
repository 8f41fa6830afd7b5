#!/usr/bin/env bash
# Installs the Debian packages fluidbed needs (idempotent), then configures and builds.
# Usage: ci/setup.sh [build-dir]   (default: build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"

packages=(cmake g++ libeigen3-dev libgsl-dev catch2 libbenchmark-dev libtomlplusplus-dev
          libcli11-dev nlohmann-json3-dev python3-numpy python3-matplotlib
          munge slurmctld slurmd slurm-client)  # the last four: verify:slurm (issue 15)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "[setup] installing: ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs="${FLUIDBED_JOBS:-$(nproc)}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}" >/dev/null
cmake --build "$build" -j "$jobs"
