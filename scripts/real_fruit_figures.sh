#!/usr/bin/env bash
# The README's figures of the segmentation fitted on real images: the two
# D435i orchard frames of ../shared/data/real-fruit (not in this repository;
# GPL-3.0, see its README). Masks from their boxes, then each model fitted on
# one frame and scored on the other, both ways, by the box score the issue
# states (scripts/box_masks.py score), at the fit's default beta (0.5) and at
# 0.7; then the time of a fit on both frames.
# Usage: scripts/real_fruit_figures.sh [--data DIR] [--out DIR] [--build DIR] [--overlays DIR]
#   --overlays DIR  also writes 960x540 JPEG overlays of the held-out frames there (beta 0.5)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
data="$here/../shared/data/real-fruit" out="$here/out/real-fruit" build="$here/build" overlays=""
while [ $# -gt 0 ]; do
  case "$1" in
    --data) data="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --overlays) overlays="$2"; shift 2 ;;
    *) echo "real_fruit_figures: unknown option '$1'" >&2; exit 2 ;;
  esac
done
fit="$build/bin/unveil-fit-segmentation"
py=/usr/bin/python3
[ -x "$fit" ] || { echo "real_fruit_figures: $fit is missing (build first)" >&2; exit 1; }
a=LOW_2022_10_03_P2 b=LOW_2022_10_12_P1
for f in $a $b; do
  [ -f "$data/$f.png" ] || { echo "real_fruit_figures: $data/$f.png is missing (--data DIR)" >&2; exit 1; }
done
mkdir -p "$out"
for f in $a $b; do
  "$py" "$here/scripts/box_masks.py" mask --annotations "$data/$f.json" --out "$out/${f}_mask.png" --negative-class TB_
done
echo
echo "| fitted on | tested on | model | beta | box recall | precision | labelled px |"
echo "| --- | --- | --- | ---: | ---: | ---: | ---: |"
for pair in "$a $b" "$b $a"; do
  set -- $pair
  train=$1 test=$2
  for beta in 0.5 0.7; do
    for model in hsv gmm; do
      run="$out/${model}_beta${beta}_on_${train}"
      "$fit" --model "$model" --beta "$beta" --image "$data/$train.png" --mask "$out/${train}_mask.png" \
        --test-image "$data/$test.png" --test-mask "$out/${test}_mask.png" --out "$run.yaml" --overlays "$run" \
        > "$run.csv" 2> "$run.log"
      score=$("$py" "$here/scripts/box_masks.py" score --annotations "$data/$test.json" --labels "$run/${test}_labels.png")
      eval "$(echo "$score" | tr ' ' '\n' | sed 's/^/s_/')"
      echo "| $train | $test | $model | $beta | $s_recall ($s_found/$s_boxes) | $s_precision | $s_labelled_px |"
      if [ -n "$overlays" ] && [ "$beta" = 0.5 ]; then
        mkdir -p "$overlays"
        "$py" -c "import sys; from PIL import Image; Image.open(sys.argv[1]).convert('RGB').resize((960, 540), Image.LANCZOS).save(sys.argv[2], quality=85, optimize=True)" \
          "$run/${test}_overlay.png" "$overlays/${model}_fitted_on_${train}_tested_on_${test}.jpg"
      fi
    done
  done
done
echo
for model in hsv gmm; do
  "$fit" --model "$model" --image "$data/$a.png" --mask "$out/${a}_mask.png" --image "$data/$b.png" \
    --mask "$out/${b}_mask.png" --out "$out/${model}_both.yaml" 2>&1 >/dev/null | sed 's/^unveil-fit-segmentation: /fit on both: /'
done
