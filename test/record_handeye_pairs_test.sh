#!/usr/bin/env bash
# ctest record_handeye_pairs (record_handeye_pairs_test.py). Skipped (exit 77,
# the reason on stdout) where pyrealsense2 cannot be installed.
# Usage: record_handeye_pairs_test.sh SOURCE_DIR VENV_DIR OUT_DIR BIN_DIR
set -uo pipefail
src="$1" venv="$2" out="$3" bin="$4"
# shellcheck source=python_venv_or_skip.sh
source "$src/test/python_venv_or_skip.sh"
unveil_venv_or_skip "$src" realsense "$venv" "$out"
rm -rf "$out"
exec "$python" "$src/test/record_handeye_pairs_test.py" "$src/scripts" "$out" "$bin" "$src/data/scenes/vine.yaml"
