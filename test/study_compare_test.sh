#!/usr/bin/env bash
# unveil-study --compare: one study per protocol and controller, the table
# of their summaries (CSV and Markdown) with one row each, the same figures
# as each study's summary.json, the collision columns filled where there is
# an arm; a bad list is refused with one line.
#   study_compare_test.sh BIN_DIR
set -euo pipefail
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$(dirname "${BASH_SOURCE[0]}")/.."
"$bin/unveil-study" --compare --scenes 3 --seed 2 --controllers reach,unveil+ --protocols calibrated,vine \
  --out "$work/c" --no-plots > /dev/null
csv="$work/c/comparison.csv"
[ "$(head -1 "$csv")" = "protocol,controller,scenes,success_rate,final_visible_mean,scenes_unveiled,time_to_unveil_mean_s,duration_mean_s,unsettled,path_length_mean,max_roll_change,nearest_obstacle,collision_runs,collision_run_share,leaf_contact_runs,leaf_contact_run_share,self_collision_runs,max_penetration,clearance_rigid,clearance_ooi,compute_step_mean_ms,compute_frame_mean_ms,compute_frame_max_ms,wall_time_s" ] \
  || { echo "FAIL: header $(head -1 "$csv")"; exit 1; }
[ "$(wc -l < "$csv")" -eq 5 ] || { echo "FAIL: $(wc -l < "$csv") lines in $csv"; exit 1; }
[ "$(wc -l < "$work/c/comparison.md")" -eq 6 ] || { echo "FAIL: comparison.md"; exit 1; }
for cell in calibrated_reach calibrated_unveil+ vine_reach vine_unveil+; do
  protocol=${cell%%_*} controller=${cell#*_}
  row=$(grep "^$protocol,$controller," "$csv") || { echo "FAIL: no row for $cell"; exit 1; }
  # success_rate (4 significant digits) against the study's own summary.json
  rate=$(cut -d, -f4 <<< "$row")
  exact=$(grep -o '"success_rate": [^,]*' "$work/c/$cell/summary.json" | cut -d' ' -f2)
  awk -v a="$rate" -v b="$exact" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 5e-4) }' \
    || { echo "FAIL: $cell success rate $rate, summary.json $exact"; exit 1; }
  grep -q "\"controller\": \"$controller\"" "$work/c/$cell/summary.json" || { echo "FAIL: $cell controller"; exit 1; }
  # The collision accounting: the arm's (vine) has it, the free camera's (calibrated) not.
  runs=$(cut -d, -f13 <<< "$row") clearance=$(cut -d, -f19 <<< "$row")
  if [ "$protocol" = vine ]; then
    [[ "$runs" =~ ^[0-3]$ && -n "$clearance" ]] || { echo "FAIL: $cell collision_runs '$runs', clearance_rigid '$clearance'"; exit 1; }
  else
    [ -z "$runs$clearance" ] || { echo "FAIL: $cell has collision figures '$runs' '$clearance'"; exit 1; }
  fi
done
if err=$("$bin/unveil-study" --compare --controllers paper,nbw --out "$work/x" 2>&1); then echo "FAIL: nbw accepted"; exit 1; fi
grep -q "^unveil-study: error: --controllers: no controller 'nbw'" <<< "$err" || { echo "FAIL: $err"; exit 1; }
if err=$("$bin/unveil-study" --compare --protocols vine-noisier --out "$work/x" 2>&1); then echo "FAIL: vine-noisier accepted"; exit 1; fi
grep -q "^unveil-study: error: --protocols: no protocol 'vine-noisier'" <<< "$err" || { echo "FAIL: $err"; exit 1; }
echo "ok: --compare wrote one row per protocol and controller"
