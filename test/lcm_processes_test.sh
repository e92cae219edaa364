#!/usr/bin/env bash
# unveil-sim and unveil-servo as two processes over real LCM (udpm on this
# host, on a port of this run's own): the stalk is unveiled; kill -9 of the
# servo stops the arm within 100 ms while the simulator stays up; a restarted
# servo takes over; bad messages on every channel are counted and ignored by
# both; a live Java LCM client decodes what the servo publishes; the servo's
# own log replays to exactly the twists published, and lcm-logger's holds
# nothing the servo did not publish (its loss on the bus is reported).
# Usage: lcm_processes_test.sh BIN_DIR SCENE WORK_DIR BAD_MESSAGES "JAVA -cp CLASSPATH"
set -euo pipefail
bin=$1 scene=$2 work=$3 bad_messages=$4
read -r -a java <<< "$5"  # the Java command line, as words (no globbing of its classpath)
source "$(dirname "${BASH_SOURCE[0]}")/../scripts/lcm_processes.sh"
url=$(unveil_private_lcm_url)
echo "LCM URL of this run: $url"
mkdir -p "$work"
cleanup() { kill -9 ${servo:-} ${sim:-} ${logger:-} ${listener:-} 2>/dev/null || true; }
trap cleanup EXIT

# 1. A whole run: 4 s of simulated time, recorded by lcm-logger and by the servo.
# Judged on what every correct run satisfies. The servo's own log (--log) is
# a record of every message it handled and published: it must replay to
# exactly the twists published, every one. lcm-logger is another process on
# a lossy bus (UDP multicast drops what a descheduled receiver's 30-message
# queue cannot hold): what it holds must be what the servo published, byte
# for byte, and its loss is reported, not judged; where it holds every input
# the servo handled, its replay too gives exactly the published twists.
# (set -e does not hold in a function called left of ||: each step is checked.)
number() { [[ "$1" =~ ^[0-9]+$ ]]; }
whole_run() {
  rm -f "$work/run.lcm" "$work/servo.lcm"
  unveil_start logger lcm-logger --lcm-url="$url" -f "$work/run.lcm" > /dev/null 2>&1
  unveil_start servo "$bin/unveil-servo" --scene "$scene" --lcm-url "$url" --t-max 8 --log "$work/servo.lcm" \
    > "$work/servo1.out" 2> "$work/servo1.err"
  unveil_start listener "${java[@]}" Listen "$url" 4 > "$work/java.out" 2> "$work/java.err"
  sleep 0.5
  "$bin/unveil-sim" --scene "$scene" --lcm-url "$url" --t-max 4 --out "$work/run1" > "$work/sim1.out" 2> "$work/sim1.err" ||
    { echo "FAIL: unveil-sim failed"; cat "$work/sim1.err"; return 1; }
  unveil_stop "$servo" unveil-servo || return 1
  servo=
  # lcm-logger flushes its file every 100 ms: nothing is left unwritten by now.
  sleep 0.3
  unveil_stop "$logger" lcm-logger || return 1
  logger=
  unveil_wait "$listener" "the Java listener" 60 || true
  listener=
  [ -s "$work/run.lcm" ] || { echo "FAIL: lcm-logger wrote no log"; return 1; }
  cat "$work/java.out"
  # The Java client decodes every message it gets (how many it gets is the bus's affair).
  twists=$(sed -n 's/.*twists \([0-9]*\) status.*/\1/p' "$work/java.out")
  undecodable=$(sed -n 's/.*undecodable \([0-9]*\) .*/\1/p' "$work/java.out")
  [ -n "$twists" ] && [ "$twists" -ge 1 ] && [ "$undecodable" -eq 0 ] ||
    { echo "FAIL: the Java client got '$twists' twists, '$undecodable' undecodable"; cat "$work/java.err"; return 1; }
  cat "$work/sim1.out"
  start=$(sed -n 's/.*visible stalk points *\([0-9]*\) at start, \([0-9]*\) at the end.*/\1/p' "$work/sim1.out")
  end=$(sed -n 's/.*visible stalk points *\([0-9]*\) at start, \([0-9]*\) at the end.*/\2/p' "$work/sim1.out")
  received=$(sed -n 's/.*commands received *\([0-9]*\) .*/\1/p' "$work/sim1.out")
  # The paper's controller can lose a stalk it has unveiled (an OOI point
  # that becomes hidden leaves the cloud and nothing protects it any more;
  # seen once: 3 -> 20 -> 24 -> 4 by t = 4 s), so the test asks that the
  # stalk was unveiled at some time of the run (the most points seen at
  # least 4x the first view's) and that every twist the arm executed kept
  # the limits (1 m/s, 3 rad/s: the paper's experiment parameters).
  most=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
                  $c["n_ooi"] > m { m = $c["n_ooi"] } END { print m + 0 }' "$work/run1/run.csv")
  over=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
                  { v = sqrt($c["vx"]^2 + $c["vy"]^2 + $c["vz"]^2); w = sqrt($c["wx"]^2 + $c["wy"]^2 + $c["wz"]^2)
                    if (v > 1 + 1e-9 || w > 3 + 1e-9) n++ } END { print n + 0 }' "$work/run1/run.csv")
  echo "stalk points: $start at start, $most at most, $end at the end; twists over the limits: $over"
  number "$start" && number "$most" && [ "$start" -ge 1 ] && [ "$most" -ge $((4 * start)) ] ||
    { echo "FAIL: the stalk was never unveiled: $start points at start, $most at most"; return 1; }
  [ "$over" -eq 0 ] || { echo "FAIL: $over executed twists over the limits"; return 1; }
  number "$received" && [ "$received" -ge 1 ] || { echo "FAIL: no command reached the simulator"; return 1; }
  grep -q "twists for" "$work/servo1.out" || { echo "FAIL: the servo did not stop cleanly on SIGINT"; return 1; }
  # The safety filter is on by default, and the arm the servo guards is the one moving.
  grep -q "; safety filter changed [0-9]* twists ([0-9]* to zero), 0 states off the cell's kinematics" "$work/servo1.out" ||
    { echo "FAIL: the servo's safety filter was not on by default, or the cell did not match the arm"; return 1; }
  handled=$(sed -n 's/.* \([0-9]*\) twists for.*/\1/p' "$work/servo1.out")
  seen=$(sed -n 's/.* twists for \([0-9]*\) robot states, \([0-9]*\) clouds.*/\2 \1/p' "$work/servo1.out")
  states=$(sed -n 's/.*arm stopped for [0-9]* of \([0-9]*\) steps.*/\1/p' "$work/sim1.out")
  clouds=$(sed -n 's/.*camera frames .* \([0-9]*\) published.*/\1/p' "$work/sim1.out")
  number "$handled" && number "$states" && number "$clouds" || { echo "FAIL: unreadable summaries"; return 1; }
  loss="commands: the simulator received $received of $handled twists the servo published"
  [ "$seen" = "$clouds $states" ] || loss="$loss; the servo's input: clouds and robot states ${seen/ /, } of $clouds, $states sent"
  # The servo's own log: complete, and exact on replay.
  replay() {  # LOG: unveil-replay on it; sets compared, differing, got
    "$bin/unveil-replay" --input "$work/$1.lcm" --scene "$scene" --out "$work/replay_$1.csv" | tee "$work/replay_$1.out" ||
      { echo "FAIL: unveil-replay failed on $1.lcm"; return 1; }
    compared=$(sed -n 's/.* \([0-9]*\) compared.*/\1/p' "$work/replay_$1.out")
    differing=$(sed -n 's/.* \([0-9]*\) differing.*/\1/p' "$work/replay_$1.out")
    got=$(sed -n 's/.*: \([0-9]*\) clouds, \([0-9]*\) robot states.*/\1 \2/p' "$work/replay_$1.out")
    number "$compared" && number "$differing" || { echo "FAIL: unreadable replay summary for $1.lcm"; return 1; }
  }
  replay servo || return 1
  [ "$compared" -eq "$handled" ] && [ "$differing" -eq 0 ] ||
    { echo "FAIL: servo.lcm replayed $compared of the $handled twists published, $differing differing"; return 1; }
  # lcm-logger's log: nothing in it that the servo did not publish.
  python3 "$(dirname "${BASH_SOURCE[0]}")/lcm_log_subset.py" "$work/run.lcm" "$work/servo.lcm" \
    UNVEIL_TWIST UNVEIL_SERVO_STATUS UNVEIL_SERVO_PARAMS | tee "$work/subset.out" ||
    { echo "FAIL: lcm-logger's log holds messages the servo did not publish"; return 1; }
  replay run || return 1
  subset() { python3 "$(dirname "${BASH_SOURCE[0]}")/lcm_log_subset.py" "$work/$1.lcm" "$work/$2.lcm" \
               UNVEIL_CLOUD UNVEIL_ROBOT_STATE > /dev/null; }
  # The same messages in the same order (a second receiver may interleave
  # clouds and robot states otherwise under load, and a replay follows its
  # log's order).
  same_order() { python3 -c 'import sys; sys.path.insert(0, sys.argv[1]); from lcm_log_subset import read_log
keep = ("UNVEIL_CLOUD", "UNVEIL_ROBOT_STATE")
a, b = ([e for e in read_log(p) if e[0] in keep] for p in sys.argv[2:4])
sys.exit(0 if a == b else 1)' "$(dirname "${BASH_SOURCE[0]}")" "$work/run.lcm" "$work/servo.lcm"; }
  if subset run servo && subset servo run && same_order; then  # the logger holds exactly the servo's input, in order
    [ "$differing" -eq 0 ] ||
      { echo "FAIL: run.lcm holds the servo's whole input and replays to $differing differing twists"; return 1; }
  else
    loss="$loss; lcm-logger: clouds and robot states ${got/ /, } of ${seen/ /, } the servo handled (or in another order)"
  fi
  logged=$(sed -n 's/^UNVEIL_TWIST: \([0-9]*\) of.*/\1/p' "$work/subset.out")
  echo "loss on the bus (reported, not judged): $loss; lcm-logger: twists $logged of $handled; the replay of its log: $compared compared, $differing differing"
}
whole_run || exit 1

# 2. kill -9 of the servo mid-run, then a new servo. Each step waits for the
# simulator's per-second line that shows the one before took effect.
unveil_start servo "$bin/unveil-servo" --scene "$scene" --lcm-url "$url" > "$work/servo2.out" 2> "$work/servo2.err"
sleep 0.5
unveil_start sim "$bin/unveil-sim" --scene "$scene" --lcm-url "$url" --t-max 12 > "$work/sim2.out" 2> "$work/sim2.err"
unveil_until_line "$work/sim2.err" "moving" 0 120 || exit 1
kill -9 "$servo"
killed=$(unveil_sim_lines "$work/sim2.err")
unveil_until_line "$work/sim2.err" "stopped" "$killed" 120 || { echo "FAIL: the arm never stopped after kill -9"; exit 1; }
kill -0 "$sim" || { echo "FAIL: the simulator died with the servo"; exit 1; }
unveil_start servo "$bin/unveil-servo" --scene "$scene" --lcm-url "$url" > "$work/servo3.out" 2> "$work/servo3.err"
restarted=$(unveil_sim_lines "$work/sim2.err")
unveil_until_line "$work/sim2.err" "moving" "$restarted" 120 ||
  { echo "FAIL: the arm did not move again with a new servo"; exit 1; }
# 3. Bad messages (another type, truncated, NaN) on every channel, to the live processes.
"$bad_messages" "$url"
unveil_wait "$sim" unveil-sim 60 || { echo "FAIL: unveil-sim failed"; cat "$work/sim2.err"; exit 1; }
sim=
unveil_stop "$servo" unveil-servo || exit 1
servo=
cat "$work/sim2.err" "$work/sim2.out" "$work/servo3.out"
grep -q "(3 refused, " "$work/sim2.out" || { echo "FAIL: the simulator did not refuse the 3 bad twists"; exit 1; }
grep -q "refused 3 clouds, 3 states" "$work/servo3.out" ||
  { echo "FAIL: the servo did not refuse the 3 bad clouds and 3 bad states"; exit 1; }
echo "1 passed, 0 failed"
