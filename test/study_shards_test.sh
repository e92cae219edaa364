#!/usr/bin/env bash
# The shards of a study, merged, are the single run: scenes.csv byte for
# byte, summary.json value for value (but wall_time_s); a missing, repeated
# or foreign part is refused with one line naming it; each part keeps its
# own trajectories.
#   study_shards_test.sh BIN_DIR GOLDEN_COMPARE
set -euo pipefail
bin=$1 compare=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$(dirname "${BASH_SOURCE[0]}")/.."

source test/study_equal.sh

# The calibrated protocol, 7 scenes in 3 uneven shards, merged in another order.
args=(--protocol calibrated --scenes 7 --seed 3 --controller unveil+ --no-plots --quiet)
"$bin/unveil-study" "${args[@]}" --out "$work/single" > /dev/null
for k in 1 2 3; do "$bin/unveil-study" "${args[@]}" --shard "$k/3" --out "$work/part$k" > /dev/null; done
"$bin/unveil-study" --merge "$work/part3" "$work/part1" "$work/part2" --out "$work/merged" --no-plots > /dev/null
check_equal "$work/single" "$work/merged"

# The vine protocol, 3 scenes in 2 shards.
vine=(--protocol vine --perception camera --scenes 3 --seed 5 --no-plots --quiet)
"$bin/unveil-study" "${vine[@]}" --out "$work/vine_single" > /dev/null
for k in 1 2; do "$bin/unveil-study" "${vine[@]}" --shard "$k/2" --trajectories --out "$work/vine$k" > /dev/null; done
"$bin/unveil-study" --merge "$work/vine1" "$work/vine2" --out "$work/vine_merged" --no-plots > /dev/null
check_equal "$work/vine_single" "$work/vine_merged"
# Each part's trajectories, named by their scenes' seeds (shard 1/2 holds seed 5, 2/2 seeds 6 and 7).
[ "$(ls "$work/vine1/trajectories")" = "scene_5.csv" ] || { echo "FAIL: vine1 trajectories: $(ls "$work/vine1/trajectories")"; exit 1; }
[ "$(ls "$work/vine2/trajectories" | tr '\n' ' ')" = "scene_6.csv scene_7.csv " ] \
  || { echo "FAIL: vine2 trajectories: $(ls "$work/vine2/trajectories")"; exit 1; }

refused() {  # refused EXPECTED_PART_OF_THE_LINE ARGS...
  local expected=$1 err
  shift
  if err=$("$bin/unveil-study" "$@" 2>&1 > /dev/null); then echo "FAIL: accepted: $*"; exit 1; fi
  grep -qF -- "$expected" <<< "$err" || { echo "FAIL: '$err' lacks '$expected'"; exit 1; }
  [ "$(wc -l <<< "$err")" -eq 1 ] || { echo "FAIL: not one line: $err"; exit 1; }
}
refused "shard 2/3 is missing" --merge "$work/part1" "$work/part3" --out "$work/x"
refused "shard 1/3 given twice" --merge "$work/part1" "$work/part1" "$work/part2" "$work/part3" --out "$work/x"
refused "not a shard's summary" --merge "$work/single" --out "$work/x"
refused "its parameters differ" --merge "$work/part1" "$work/vine1" --out "$work/x"
refused "--shard must be K/N with 1 <= K <= N, got '4/3'" "${args[@]}" --shard 4/3 --out "$work/x"
refused "holds no scene of 7" "${args[@]}" --shard 1/9 --out "$work/x"
echo "ok: merged shards equal the single runs; bad parts refused"
