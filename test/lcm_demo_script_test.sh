#!/usr/bin/env bash
# README command (1): scripts/run_lcm_demo.sh writes the experiment's files and
# figures and the servo reported the motion settled. On a bus of this run's own.
# Usage: lcm_demo_script_test.sh OUT BIN_DIR
set -euo pipefail
out=$1
export UNVEIL_BIN_DIR=$2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$here/scripts/lcm_processes.sh"
rm -rf "$out"
UNVEIL_LCM_URL=$(unveil_private_lcm_url)
export UNVEIL_LCM_URL
echo "LCM URL of this run: $UNVEIL_LCM_URL"
bash "$here/scripts/run_lcm_demo.sh" "$out"
for f in run.csv run.json initial.png final.png path.png visible.png roi.png; do
  [ -s "$out/$f" ] || { echo "FAIL: $out/$f is missing or empty"; exit 1; }
done
grep -q '"settled": true' "$out/run.json" || { echo "FAIL: run.json does not say settled"; exit 1; }
# run.json records the parameters the servo published (UNVEIL_SERVO_PARAMS), not defaults.
grep -q '"controller": "paper"' "$out/run.json" && grep -q '"settle_threshold": ' "$out/run.json" &&
  grep -q '"d_0": 0.01' "$out/run.json" || { echo "FAIL: run.json lacks the servo's parameters"; exit 1; }
echo "1 passed, 0 failed"
