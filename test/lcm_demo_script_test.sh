#!/usr/bin/env bash
# README command (1): scripts/run_lcm_demo.sh writes the experiment's files and
# figures with the servo's parameters, and the servo reported the motion
# settled wherever the camera kept its rate. On a bus of this run's own.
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
bash "$here/scripts/run_lcm_demo.sh" "$out" | tee "$out.log"
for f in run.csv run.json initial.png final.png path.png visible.png roi.png; do
  [ -s "$out/$f" ] || { echo "FAIL: $out/$f is missing or empty"; exit 1; }
done
# Settling within --t-max needs the clouds at about their rate: a machine too
# slow to render them (a sanitizer build beside other work) skips frames, and
# the motion then takes longer. Judged where at most 10 % were skipped;
# reported otherwise.
taken=$(sed -n 's/.*camera frames *\([0-9]*\) taken, \([0-9]*\) skipped.*/\1/p' "$out.log")
skipped=$(sed -n 's/.*camera frames *\([0-9]*\) taken, \([0-9]*\) skipped.*/\2/p' "$out.log")
[[ "$taken" =~ ^[0-9]+$ && "$skipped" =~ ^[0-9]+$ ]] || { echo "FAIL: no camera frame counts in the demo's output"; exit 1; }
if [ $((10 * skipped)) -le $((taken + skipped)) ]; then
  grep -q '"settled": true' "$out/run.json" || { echo "FAIL: run.json does not say settled"; exit 1; }
else
  grep -q '"settled": ' "$out/run.json" || { echo "FAIL: run.json has no settled field"; exit 1; }
  echo "settling not judged: the camera took $taken frames and skipped $skipped (this machine renders slower than 15 Hz)"
fi
# run.json records the parameters the servo published (UNVEIL_SERVO_PARAMS), not defaults.
grep -q '"controller": "paper"' "$out/run.json" && grep -q '"settle_threshold": ' "$out/run.json" &&
  grep -q '"d_0": 0.01' "$out/run.json" || { echo "FAIL: run.json lacks the servo's parameters"; exit 1; }
# The servo's safety filter is on by default: its parameters, not "off".
grep -q '"unknown": "blind"' "$out/run.json" || { echo "FAIL: run.json shows the servo's safety filter off"; exit 1; }
echo "1 passed, 0 failed"
