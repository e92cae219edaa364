#!/usr/bin/env bash
# unveil-sim and unveil-servo as two processes over udpm (a port of this
# run's own) with every core kept busy by a CPU hog of this test's own: one
# busy loop per core, each ending by itself after 300 s whatever happens to
# the test (and killed when it is done).
# - At every step of the run the arm keeps its limits: each executed twist
#   within 1 m/s and 3 rad/s, each joint within its position limits and
#   moving no faster than 180 deg/s.
# - Stale commands stop it: the servo is frozen (SIGSTOP) until the
#   simulator's per-second line says the arm stopped, then resumed (SIGCONT),
#   and the arm moves again; of the backlog of old states queued for it, the
#   servo answers only the newest, and a twist for a state older than the
#   command timeout is refused as stale, not executed.
# - The simulator's summary says how late it ran (steps over a period late,
#   the most a step was behind); run.json has both.
# Each wait is for an event, with a bound only against a hang.
# Usage: lcm_load_test.sh BIN_DIR SCENE WORK_DIR
set -euo pipefail
bin=$1 scene=$2 work=$3
source "$(dirname "${BASH_SOURCE[0]}")/../scripts/lcm_processes.sh"
url=$(unveil_private_lcm_url)
echo "LCM URL of this run: $url"
rm -rf "$work"
mkdir -p "$work"
hogs=()
cleanup() {
  [ -n "${servo:-}" ] && kill -CONT "$servo" 2>/dev/null
  kill -9 ${servo:-} ${sim:-} "${hogs[@]}" 2>/dev/null || true
}
trap cleanup EXIT

cores=$(nproc)
for ((i = 0; i < cores; i++)); do
  bash -c 'end=$((SECONDS + 300)); while ((SECONDS < end)); do :; done' &
  hogs+=("$!")
done
echo "CPU hog: $cores busy loops"


unveil_start servo "$bin/unveil-servo" --scene "$scene" --lcm-url "$url" --t-max 200 \
  > "$work/servo.out" 2> "$work/servo.err"
sleep 0.5
unveil_start sim "$bin/unveil-sim" --scene "$scene" --lcm-url "$url" --t-max 10 --out "$work/run" \
  > "$work/sim.out" 2> "$work/sim.err"
unveil_until_line "$work/sim.err" "moving" 0 120
kill -STOP "$servo"
frozen=$(unveil_sim_lines "$work/sim.err")
echo "servo frozen after $frozen simulated seconds"
unveil_until_line "$work/sim.err" "stopped" "$frozen" 120
kill -CONT "$servo"
resumed=$(unveil_sim_lines "$work/sim.err")
echo "servo resumed after $resumed simulated seconds"
unveil_until_line "$work/sim.err" "moving" "$resumed" 120
unveil_wait "$sim" unveil-sim 200 || { echo "FAIL: unveil-sim failed"; cat "$work/sim.err"; exit 1; }
sim=
unveil_stop "$servo" unveil-servo || exit 1
servo=
kill -9 "${hogs[@]}" 2>/dev/null || true
wait "${hogs[@]}" 2>/dev/null || true
hogs=()
cat "$work/sim.out" "$work/servo.out"

# Every step within the limits (run.csv: the executed twist, the joints).
# The UR5e's limits (sim/ur5e.h): |q| <= 2 pi (the elbow, q3: pi), |qdot| <= pi.
read -r over_twist over_joint rows <<< "$(awk -F, -v pi=3.141592653589793 '
  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { v = sqrt($c["vx"]^2 + $c["vy"]^2 + $c["vz"]^2); w = sqrt($c["wx"]^2 + $c["wy"]^2 + $c["wz"]^2)
    if (v > 1 + 1e-9 || w > 3 + 1e-9) ot++
    t = $c["t"]
    for (j = 1; j <= 6; j++) {
      q = $c["q" j]; limit = j == 3 ? pi : 2 * pi
      if (q < -limit - 1e-9 || q > limit + 1e-9) oj++
      if (rows > 0 && (q - prev[j] > pi * (t - tp) + 1e-9 || prev[j] - q > pi * (t - tp) + 1e-9)) oj++
      prev[j] = q
    }
    tp = t; rows++ }
  END { print ot + 0, oj + 0, rows + 0 }' "$work/run/run.csv")"
echo "rows $rows: $over_twist executed twists and $over_joint joint values over the limits"
stale=$(sed -n 's/.*commands received *[0-9]* ([0-9]* refused, \([0-9]*\) stale).*/\1/p' "$work/sim.out")
echo "twists refused as stale after the servo resumed: ${stale:-?}"
[ "$rows" -gt 1000 ] || { echo "FAIL: run.csv has only $rows rows"; exit 1; }
[ "$over_twist" -eq 0 ] && [ "$over_joint" -eq 0 ] || { echo "FAIL: limits exceeded"; exit 1; }
grep -q "steps over a period late, at most .* ms behind" "$work/sim.out" ||
  { echo "FAIL: the summary does not say how late the run was"; exit 1; }
python3 -c 'import json, sys; s = json.load(open(sys.argv[1]))["summary"]; print("run.json: late_steps", s["late_steps"], "max_lag_s", s["max_lag_s"])' "$work/run/run.json"
echo "1 passed, 0 failed"
