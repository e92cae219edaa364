#!/usr/bin/env bash
# A user's own plant in a study: unveil-make-plant writes a plant as OBJ +
# MTL + PNG, a scene file points at it (its OOI by material, the robot and
# camera of data/scenes/vine.yaml), and unveil-study --protocol scene runs
# it with its starts drawn by the seed: summary.json and one row per scene,
# the same for the same seed, the start range in the parameters.
# Usage: own_scene_study_test.sh BIN_DIR WORK_DIR
set -euo pipefail
bin=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
"$bin/unveil-make-plant" --species capsicum --seed 4 --out "$work/plant" --stem pepper > "$work/plant.out"
cat > "$work/plant/scene.yaml" <<'YAML'
roi: {center: [0.600, -0.050, 0.300], radius: 0.5}
robot:
  start_joints: [-103.419, -95.370, 96.100, -25.386, -155.383, 157.350]
camera: {mount: {position: [0, 0.05, 0.02], rpy: [0, 0, 0]}, stride: 5}
meshes:
  - {name: pepper, file: pepper.obj, position: [0.6, -0.05, 0.3], rpy: [0, 0, 40],
     materials: [{match: '^frt_red$', ooi: true}]}
YAML
run() {
  "$bin/unveil-study" --protocol scene --scene "$work/plant/scene.yaml" --scenes 2 --seed 7 --t-max 0.5 \
    --start-distance 0.5,0.65 --start-angle 25 --quiet --no-plots --out "$1" > "$1.out"
}
run "$work/a"
run "$work/b"
rows=$(($(wc -l < "$work/a/scenes.csv") - 1))
[ "$rows" -eq 2 ] || { echo "FAIL: $rows scene rows, expected 2"; cat "$work/a.out"; exit 1; }
cmp -s <(cut -d, -f1-3 "$work/a/scenes.csv") <(cut -d, -f1-3 "$work/b/scenes.csv") ||
  { echo "FAIL: the same seed gave other scenes"; diff "$work/a/scenes.csv" "$work/b/scenes.csv"; exit 1; }
grep -q '"distance_min": 0.5' "$work/a/summary.json" && grep -q '"angle_max": 25' "$work/a/summary.json" ||
  { echo "FAIL: the start's range is not in summary.json"; cat "$work/a/summary.json"; exit 1; }
grep -q '"protocol": "scene"' "$work/a/summary.json" || { echo "FAIL: protocol not 'scene'"; exit 1; }
# Each run's start shows at most 90 % of the OOI (the default --start-visible-max).
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "initial_visible") c = i; next }
         $c > 0.9 { print "FAIL: scene " $1 " starts with " $c " of the OOI visible"; bad = 1 } END { exit bad }' \
  "$work/a/scenes.csv"
echo "own scene study: $(head -1 "$work/a.out")"
