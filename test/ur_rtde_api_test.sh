#!/usr/bin/env bash
# ctest ur_rtde_api: the bridge's calls against the installed ur_rtde's
# signatures (ur_rtde_api_test.py), and the bridge on the real ur_rtde with no
# arm at the address: one line naming it, exit 1. Skipped (exit 77, the
# reason on stdout) where ur_rtde cannot be installed.
# Usage: ur_rtde_api_test.sh SOURCE_DIR VENV_DIR OUT_DIR BIN_DIR
set -uo pipefail
src="$1" venv="$2" out="$3" bin="$4"
# shellcheck source=python_venv_or_skip.sh
source "$src/test/python_venv_or_skip.sh"
unveil_venv_or_skip "$src" ur "$venv" "$out"
"$python" "$src/test/ur_rtde_api_test.py" "$src/test" || exit 1
# No RTDE server on this port of loopback (a real arm's is 30004).
message=$("$python" "$src/scripts/unveil_ur.py" --robot-ip 127.0.0.1 --cell "$src/data/scenes/vine.yaml" \
  --node "$bin/unveil-ur-node" 2>&1 >/dev/null)
status=$?
echo "without an arm: exit $status: $message"
[ "$status" -eq 1 ] || { echo "FAIL: expected exit 1"; exit 1; }
[ "$(printf '%s\n' "$message" | wc -l)" -eq 1 ] || { echo "FAIL: expected one line"; exit 1; }
case "$message" in
  "unveil-ur: --robot-ip 127.0.0.1: cannot connect to the arm: "*) ;;
  *) echo "FAIL: the line does not name the address"; exit 1 ;;
esac
