#!/usr/bin/env bash
# ctest cell_script: scripts/run_cell.sh with its test stand-ins, the camera
# from a recording made by the RealSense SDK's recorder (software device) and
# the arm from the ur_rtde stand-in, on an LCM bus of this run's own: the
# camera's clouds reach the servo, its twists the arm, every process stops
# cleanly. Skipped (exit 77) where pyrealsense2 cannot be installed.
# Usage: cell_script_test.sh SOURCE_DIR VENV_DIR OUT_DIR BIN_DIR
set -uo pipefail
src="$1" venv="$2" out="$3" bin="$4"
# shellcheck source=python_venv_or_skip.sh
source "$src/test/python_venv_or_skip.sh"
unveil_venv_or_skip "$src" realsense "$venv" "$out"
# shellcheck source=../scripts/lcm_processes.sh
source "$src/scripts/lcm_processes.sh"
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
"$python" -c "import sys; sys.path.insert(0, sys.argv[1]); from realsense_software_device import record_wall
record_wall(sys.argv[2], 120)" "$src/test" "$out/recording.db3" || fail "the recording"
url=$(unveil_private_lcm_url) || exit 1
echo "LCM: $url"
UNVEIL_LCM_URL="$url" UNVEIL_BIN_DIR="$bin" bash "$src/scripts/run_cell.sh" --cell "$src/data/scenes/vine.yaml" \
  --robot-ip 127.0.0.1 --stand-in --bag "$out/recording.db3" --realsense-python "$python" --out "$out/cell" \
  --t-max 20 > "$out/run_cell.txt" 2>&1
status=$?
cat "$out/run_cell.txt"
[ "$status" -eq 0 ] || fail "run_cell.sh exited with $status"
cell="$out/cell"
read -r twists states clouds < <(sed -n 's/^unveil-servo: \([0-9]*\) twists for \([0-9]*\) robot states, \([0-9]*\) clouds.*/\1 \2 \3/p' "$cell/servo.out")
accepted=$(sed -n 's/.* \([0-9]*\) twists accepted.*/\1/p' "$cell/arm.err" | tail -n 1)
published=$(awk -F, 'NR > 1 && $4 != "" { n++ } END { print n + 0 }' "$cell/camera.csv")
dropped=$(awk -F, 'NR > 1 && $NF != "" { n++ } END { print n + 0 }' "$cell/camera.csv")
# A frame is dropped only when the arm's states do not give its pose: they stalled around it (a
# loaded machine's bridge); any other reason is a failure.
other=$(awk -F, 'NR > 1 && $NF != "" && $NF !~ /^no pose: (the robot states around its exposure are|no robot state at or after)/' "$cell/camera.csv" | head -n 1)
echo "camera: $published clouds published, $dropped dropped (the arm's states stalled around them); servo: $clouds clouds, $states states, $twists twists; arm: ${accepted:-0} twists accepted"
[ "${clouds:-0}" -gt 0 ] || fail "the servo received no cloud"
[ "${twists:-0}" -gt 0 ] || fail "the servo sent no twist"
[ "${accepted:-0}" -gt 0 ] || fail "the arm accepted no twist"
[ -z "$other" ] || fail "the camera node dropped a frame for another reason: $other"
[ "$published" -gt 0 ] || fail "the camera node published no cloud"
for channel in UNVEIL_CLOUD UNVEIL_ROBOT_STATE UNVEIL_ROBOT_STATUS UNVEIL_TWIST UNVEIL_SERVO_STATUS; do
  grep -qa "$channel" "$cell/cell.lcm" || fail "the bus's record has no $channel"
done
echo "cell_script: ok"
