#!/usr/bin/env bash
# ctest record_realsense: scripts/record_realsense.py through librealsense's
# software device, read back by unveil-replay. Skipped (exit 77, the reason on
# stdout) where pyrealsense2 cannot be installed.
# Usage: record_realsense_test.sh SOURCE_DIR VENV_DIR OUT_DIR UNVEIL_REPLAY
set -uo pipefail
src="$1" venv="$2" out="$3" replay="$4"
# shellcheck source=python_venv_or_skip.sh
source "$src/test/python_venv_or_skip.sh"
unveil_venv_or_skip "$src" realsense "$venv" "$out"
rm -rf "$out"
exec "$python" "$src/test/record_realsense_test.py" "$src/scripts" "$out" "$replay"
