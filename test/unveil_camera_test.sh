#!/usr/bin/env bash
# ctest unveil_camera: scripts/unveil_camera.py and unveil-camera-node through
# librealsense's software device (unveil_camera_test.py), on an LCM bus of
# this run's own. Skipped (exit 77, the reason on stdout) where pyrealsense2
# cannot be installed.
# Usage: unveil_camera_test.sh SOURCE_DIR VENV_DIR OUT_DIR BIN_DIR
set -uo pipefail
src="$1" venv="$2" out="$3" bin="$4"
# shellcheck source=python_venv_or_skip.sh
source "$src/test/python_venv_or_skip.sh"
unveil_venv_or_skip "$src" realsense "$venv" "$out"
# shellcheck source=../scripts/lcm_processes.sh
source "$src/scripts/lcm_processes.sh"
url=$(unveil_private_lcm_url) || exit 1
rm -rf "$out"
exec "$python" "$src/test/unveil_camera_test.py" "$src/scripts" "$out" "$bin/unveil-camera-node" \
  "$(command -v lcm-logger)" "$url"
