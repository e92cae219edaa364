#!/usr/bin/env bash
# The golden outputs that prove a restructuring changed no behaviour.
#   golden.sh record BIN_DIR            runs the cases and writes test/golden/
#   golden.sh check BIN_DIR OUT COMPARE runs them into OUT and compares each
#                                       output with its golden (COMPARE: the
#                                       golden_compare tool)
# Run from anywhere; the cases run in the repository's top folder, with the
# same relative paths as when recorded. The goldens were recorded at commit
# "Golden outputs" (git log test/golden), before the loops were made one.
# The vine experiment's run.csv (2,600 rows) is kept as every 25th row and
# the last one; the comparison matches rows by t. The cases cut short by
# their time limit (calibrated_tmax_*, vine_tmax_*) were added later,
# recorded with the same binaries (built at that commit) as the others.
# The vine cases are recorded with Bullet's ray casts, the reference engine
# (--camera-engine bullet; the default is the analytic one).
set -euo pipefail
mode=$1 bin=$2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
golden="$here/test/golden"
cd "$here"

run_cases() {  # run_cases DIR
  local d=$1
  rm -rf "$d"
  mkdir -p "$d"
  "$bin/unveil-study" --protocol paper --scenes 20 --seed 1 --out "$d/paper" --no-plots --quiet > "$d/paper.out"
  "$bin/unveil-study" --protocol calibrated --scenes 10 --seed 1 --out "$d/calibrated" --no-plots --quiet \
    > "$d/calibrated.out"
  # Runs cut short by their time limit (the loops' last step differs there).
  "$bin/unveil-study" --protocol calibrated --scenes 3 --seed 1 --t-max 0.5 --trajectories --out "$d/calibrated_tmax" \
    --no-plots --quiet > "$d/calibrated_tmax.out"
  "$bin/unveil-experiment" --scene data/scenes/vine.yaml --camera-engine bullet --t-max 1 --out "$d/vine_tmax" --no-plots \
    > "$d/vine_tmax.out" 2> /dev/null
  "$bin/unveil-experiment" --scene data/scenes/vine.yaml --camera-engine bullet --out "$d/vine" --no-plots > "$d/vine.out" 2> /dev/null
  "$bin/unveil-replay" --input data/samples/frames --roi 0,0.01,0.45 --roi-radius 0.5 --out "$d/replay_frames.csv" \
    --quiet > /dev/null
  "$bin/unveil-replay" --input data/samples/pcd --roi 0,0.01,0.45 --roi-radius 0.5 --out "$d/replay_pcd.csv" \
    --quiet > /dev/null
}

# golden file -> the output it is compared with, and how
pairs=(
  "paper_summary.json paper/summary.json"
  "paper_scenes.csv paper/scenes.csv"
  "calibrated_summary.json calibrated/summary.json"
  "calibrated_scenes.csv calibrated/scenes.csv"
  "calibrated_tmax_summary.json calibrated_tmax/summary.json"
  "calibrated_tmax_scenes.csv calibrated_tmax/scenes.csv"
  "calibrated_tmax_trajectory_2.csv calibrated_tmax/trajectories/scene_2.csv"
  "vine_tmax_run.json vine_tmax/run.json"
  "vine_tmax_run_every25.csv vine_tmax/run.csv --key t"
  "vine_run.json vine/run.json"
  "vine_run_every25.csv vine/run.csv --key t"
  "replay_frames.csv replay_frames.csv"
  "replay_pcd.csv replay_pcd.csv"
)

case "$mode" in
  record)
    work=$(mktemp -d)
    run_cases "$work"
    for pair in "${pairs[@]}"; do
      set -- $pair
      if [ "${3:-}" = --key ]; then
        awk 'NR == 1 || (NR - 2) % 25 == 0 { print; next } { last = $0 } END { if ((NR - 2) % 25 != 0) print last }' \
          "$work/$2" > "$golden/$1"
      else
        cp "$work/$2" "$golden/$1"
      fi
    done
    rm -rf "$work"
    echo "recorded $(ls "$golden" | grep -vc -e golden.sh -e README) goldens in $golden"
    ;;
  check)
    out=$3 compare=$4
    run_cases "$out"
    failed=0
    for pair in "${pairs[@]}"; do
      set -- $pair
      "$compare" "$golden/$1" "$out/$2" "${@:3}" || failed=$((failed + 1))
    done
    [ "$failed" -eq 0 ] || { echo "FAIL: $failed of ${#pairs[@]} outputs differ from their goldens"; exit 1; }
    echo "all ${#pairs[@]} outputs equal their goldens"
    ;;
  *)
    echo "usage: golden.sh record BIN_DIR | check BIN_DIR OUT COMPARE" >&2
    exit 2
    ;;
esac
