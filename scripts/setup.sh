#!/usr/bin/env bash
# Installs the Debian 12 packages unveil needs (only if some are missing), then
# configures a Release build in build/ (ccache when present) and builds it.
# Works as root or through sudo.
# Usage: scripts/setup.sh [--no-build] [--sanitizers]
#   --no-build    install only
#   --sanitizers  also clang 14, its sanitizer runtimes and libFuzzer, and
#                 OpenMP for clang (ViSP's flags use it), for scripts/sanitize.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build=1 sanitizers=0
for arg in "$@"; do
  case "$arg" in
    --no-build) build=0 ;;
    --sanitizers) sanitizers=1 ;;
    *) echo "setup: unknown option '$arg' (usage: scripts/setup.sh [--no-build] [--sanitizers])" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake pkg-config ccache
  libvisp-dev libopencv-dev libeigen3-dev libpcl-dev libbullet-dev
  liblcm-dev liblcm-bin libglib2.0-dev liblcm-java default-jdk-headless libjchart2d-java
  libgtest-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libassimp-dev libembree-dev libstb-dev libfcl-dev liboctomap-dev
  python3 python3-matplotlib python3-numpy python3-pil python3-venv
  munge slurmctld slurmd slurm-client  # (test/slurm_array_test.sh starts its own daemons)
)
if [ "$sanitizers" -eq 1 ]; then
  packages+=(clang-14 libclang-rt-14-dev libomp-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    sudo=()
  elif command -v sudo >/dev/null 2>&1; then
    sudo=(sudo)
  else
    echo "setup: ${#missing[@]} Debian packages are missing and this is not root; run as root or install sudo" >&2
    exit 1
  fi
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y --no-install-recommends "${packages[@]}"
else
  echo "setup: all ${#packages[@]} Debian packages already installed"
fi

[ "$build" -eq 0 ] && exit 0

launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
cmake --build "$here/build" -j "$(nproc)"
