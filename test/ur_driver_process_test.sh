#!/usr/bin/env bash
# ctest ur_driver_process: unveil-ur (scripts/unveil_ur.py and unveil-ur-node)
# against the ur_rtde stand-in (test/ur_stand_in.py), with twists over real
# LCM (udpm on a port of this run's own) from test/ur_twist_source: a run
# with a silence in the twists and a protective stop that is later cleared,
# then a dry run. Judged by ur_driver_check.py on the processes' own logs.
# Usage: ur_driver_process_test.sh SOURCE_DIR BIN_DIR TEST_BIN_DIR OUT_DIR
set -euo pipefail
src="$1" bin="$2" test_bin="$3" out="$4"
# shellcheck source=../scripts/lcm_processes.sh
source "$src/scripts/lcm_processes.sh"
python=/usr/bin/python3
[ -x "$python" ] || python=python3
rm -rf "$out"
mkdir -p "$out"
url=$(unveil_private_lcm_url)
echo "LCM: $url"
max_speed=0.8 timeout_s=0.1

run() {  # NAME SOURCE_ARGS STAND_IN_JSON BRIDGE_ARGS...
  local name=$1 source_args=$2 stand_in=$3 source_pid
  shift 3
  unveil_start source_pid sh -c "exec '$test_bin/ur_twist_source' '$url' $source_args '$out/$name-status.txt' \
    > '$out/$name-source.txt' 2>&1"
  UNVEIL_UR_STAND_IN="$stand_in" "$python" "$src/scripts/unveil_ur.py" --robot-ip 127.0.0.1 \
    --cell "$src/data/scenes/vine.yaml" --stand-in "$src/test/ur_stand_in.py" --node "$bin/unveil-ur-node" \
    --lcm-url "$url" --log "$out/$name-node.csv" --max-joint-speed "$max_speed" --command-timeout "$timeout_s" \
    "$@" 2> "$out/$name-bridge.txt" || { cat "$out/$name-bridge.txt"; echo "FAIL: the bridge failed ($name)"; exit 1; }
  unveil_wait "$source_pid" ur_twist_source 20 || true
  cat "$out/$name-bridge.txt" "$out/$name-source.txt"
}

# 7 s (UNVEIL_UR_RUN_SECONDS: longer, for a soak): the twists silent from 2.0 s for 0.6 s; a
# protective stop 2.5 s before the end, cleared 1 s later.
seconds="${UNVEIL_UR_RUN_SECONDS:-7}"
stop_at=$(awk -v s="$seconds" 'BEGIN { print s - 2.5 }')
run run "$seconds 2.0 0.6 1" "{\"log\": \"$out/run-calls.jsonl\", \"protective_stop_at\": $stop_at, \"protective_stop_for\": 1.0}" \
  --t-max "$seconds"
"$python" "$src/test/ur_driver_check.py" run "$out/run-node.csv" "$out/run-calls.jsonl" "$out/run-status.txt" \
  "$max_speed" 100000
run dry "2 9 0 2" "{\"log\": \"$out/dry-calls.jsonl\"}" --t-max 2 --dry-run
"$python" "$src/test/ur_driver_check.py" dry-run "$out/dry-node.csv" "$out/dry-calls.jsonl" "$out/dry-status.txt"
