#!/usr/bin/env bash
# The real cell's processes together on this host (docs/real-cell.md): the
# bus recorder, the arm (scripts/unveil_ur.py with unveil-ur-node), the servo
# (unveil-servo), then the camera (scripts/unveil_camera.py with
# unveil-camera-node); stopped on Ctrl-C (or after --t-max) servo first, so
# that the arm stops on its stale-twist timeout before its driver ends.
#
#   scripts/run_cell.sh --cell CELL.yaml --robot-ip IP [--segmentation FILE] [--out DIR]
#                       [--dry-run] [--t-max S] [--max-joint-speed RAD_S]
#                       [--bag FILE] [--stand-in] [--realsense-python P] [--ur-python P]
#
#   --cell FILE          the robot's base, the camera's mount (unveil-handeye), the ROI
#   --segmentation FILE  the perception file fitted to one's crop (unveil-fit-segmentation)
#   --out DIR            each process's log and messages, and the bus's record (cell.lcm); default out/cell
#   --dry-run            the arm's commands computed and not sent
#   --bag FILE           the camera from a recording (.bag or .db3, in real time), not a live camera
#   --stand-in           the arm from test/ur_stand_in.py, not ur_rtde (no arm: a test of the wiring)
#   --realsense-python, --ur-python: the virtual environments' python (scripts/python_venv.sh;
#                        default ~/.venvs/unveil-realsense/bin/python, ~/.venvs/unveil-ur/bin/python)
# The bus is LCM's default on this host, or UNVEIL_LCM_URL; UNVEIL_BIN_DIR:
# where the executables are (default build/bin).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$here/scripts/lcm_processes.sh"
bin="${UNVEIL_BIN_DIR:-$here/build/bin}"
url="${UNVEIL_LCM_URL:-udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304}"
cell= robot_ip= segmentation= out=out/cell dry_run= t_max= max_speed= bag= stand_in=
realsense_python="$HOME/.venvs/unveil-realsense/bin/python" ur_python="$HOME/.venvs/unveil-ur/bin/python"
fail() { echo "run_cell: $*" >&2; exit 1; }
while [ $# -gt 0 ]; do
  case "$1" in
    --cell) cell="${2:?--cell needs a file}"; shift 2 ;;
    --robot-ip) robot_ip="${2:?--robot-ip needs an address}"; shift 2 ;;
    --segmentation) segmentation="${2:?--segmentation needs a file}"; shift 2 ;;
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    --t-max) t_max="${2:?--t-max needs seconds}"; shift 2 ;;
    --max-joint-speed) max_speed="${2:?--max-joint-speed needs rad/s}"; shift 2 ;;
    --bag) bag="${2:?--bag needs a file}"; shift 2 ;;
    --stand-in) stand_in=1; shift ;;
    --realsense-python) realsense_python="${2:?}"; shift 2 ;;
    --ur-python) ur_python="${2:?}"; shift 2 ;;
    -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) fail "unknown flag '$1' (--help lists them)" ;;
  esac
done
[ -n "$cell" ] || fail "--cell is required"
[ -f "$cell" ] || fail "--cell $cell: no such file"
[ -n "$robot_ip" ] || fail "--robot-ip is required"
if [ -n "$stand_in" ]; then ur_python=/usr/bin/python3; fi
[ -x "$realsense_python" ] || fail "$realsense_python: no such python (make it: bash scripts/python_venv.sh realsense DIR)"
[ -x "$ur_python" ] || fail "$ur_python: no such python (make it: bash scripts/python_venv.sh ur DIR)"
mkdir -p "$out"

logger= arm= camera= servo=
stop_all() {
  local status=0
  [ -z "$servo" ] || unveil_stop "$servo" unveil-servo 15 || status=1
  # The arm stops by itself once the twists are stale (100 ms); then the camera and the driver end.
  sleep 0.3
  [ -z "$camera" ] || unveil_stop "$camera" unveil-camera 15 || status=1
  [ -z "$arm" ] || unveil_stop "$arm" unveil-ur 15 || status=1
  [ -z "$logger" ] || unveil_stop "$logger" lcm-logger 15 || status=1
  servo= camera= arm= logger=
  return $status
}
trap 'stop_all || true' EXIT
stopping=
trap 'stopping=1' INT TERM

unveil_start logger lcm-logger --lcm-url="$url" -f "$out/cell.lcm" --quiet
arm_flags=(--robot-ip "$robot_ip" --cell "$cell" --node "$bin/unveil-ur-node" --lcm-url "$url" --log "$out/arm.csv")
[ -z "$dry_run" ] || arm_flags+=(--dry-run)
[ -z "$max_speed" ] || arm_flags+=(--max-joint-speed "$max_speed")
[ -z "$stand_in" ] || arm_flags+=(--stand-in "$here/test/ur_stand_in.py")
unveil_start arm sh -c 'exec "$0" "$@" 2> "'"$out"'/arm.err"' "$ur_python" "$here/scripts/unveil_ur.py" "${arm_flags[@]}"
# The arm's first state is on the bus before the camera needs its poses.
unveil_until_line "$out/arm.err" "unveil-ur-node: " 0 30 || { cat "$out/arm.err" >&2; fail "the arm did not start"; }
# The servo before the camera, so that it takes the first cloud: until then it commands zero.
unveil_start servo sh -c 'exec "$0" "$@" > "'"$out"'/servo.out" 2> "'"$out"'/servo.err"' "$bin/unveil-servo" \
  --scene "$cell" --lcm-url "$url" --log "$out/servo.lcm"
unveil_until_line "$out/servo.err" "unveil-servo: " 0 30 || { cat "$out/servo.err" >&2; fail "the servo did not start"; }
camera_flags=(--node "$bin/unveil-camera-node")
[ -z "$bag" ] || camera_flags+=(--bag "$bag" --real-time)
node_flags=(--lcm-url "$url" --log "$out/camera.csv")
[ -z "$segmentation" ] || node_flags+=(--segmentation "$segmentation")
unveil_start camera sh -c 'exec "$0" "$@" 2> "'"$out"'/camera.err"' "$realsense_python" "$here/scripts/unveil_camera.py" \
  "${camera_flags[@]}" -- "${node_flags[@]}"
unveil_until_line "$out/camera.err" "ready" 0 30 || { cat "$out/camera.err" >&2; fail "the camera did not start"; }
echo "run_cell: arm, camera and servo running on $url; their logs in $out (Ctrl-C stops them)"
start=$SECONDS
while [ -z "$stopping" ]; do
  if [ -n "$t_max" ] && [ $((SECONDS - start)) -ge "${t_max%.*}" ]; then break; fi
  for pid in "$arm" "$camera" "$servo"; do
    kill -0 "$pid" 2>/dev/null || { echo "run_cell: a process ended by itself; stopping the others" >&2; stopping=1; }
  done
  sleep 0.2
done
stop_all
trap - EXIT
tail -n 2 "$out/arm.err" "$out/camera.err"
cat "$out/servo.out"
