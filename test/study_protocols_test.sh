#!/usr/bin/env bash
# Every protocol of unveil-study, once, with --out and its figures: a small
# study (one scene, a short time limit) must write summary.json, scenes.csv
# and the three histograms. The protocols are the ones unveil-study lists.
# Usage: study_protocols_test.sh BIN_DIR WORK_DIR
set -euo pipefail
bin=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
mapfile -t protocols < <("$bin/unveil-study" --list-protocols)
[ "${#protocols[@]}" -ge 1 ] || { echo "FAIL: unveil-study --list-protocols listed nothing"; exit 1; }
for protocol in "${protocols[@]}"; do
  out="$work/$protocol"
  if ! "$bin/unveil-study" --protocol "$protocol" --scenes 1 --seed 5 --t-max 0.3 --quiet --out "$out" \
      > "$out.out" 2> "$out.err"; then
    echo "FAIL: --protocol $protocol exited $?:"
    cat "$out.err"
    exit 1
  fi
  for f in summary.json scenes.csv initial_visible.png final_visible.png duration.png; do
    [ -s "$out/$f" ] || { echo "FAIL: --protocol $protocol wrote no $f"; cat "$out.out" "$out.err"; exit 1; }
  done
  echo "$protocol: $(head -1 "$out.out")"
done
echo "${#protocols[@]} protocols passed"
