#!/usr/bin/env bash
# The figures of docs/perception.md: the segmentation fitted on real images: the two
# D435i orchard frames of ../shared/data/real-fruit (not in this repository;
# GPL-3.0, see its README). Masks from their boxes, then each model fitted on
# one frame and scored on the other, both ways, for each beta of the grid
# (0.5 0.7 0.85 1.0): by the box score the issue states (scripts/box_masks.py
# score: recall over the hand-boxed fruit, precision of the labelled pixels
# against every fruit box) and by the pixel precision and recall against the
# held-out frame's mask (the fit's own CSV). Then the two directions pooled per
# model and beta, and the fit on both frames at the fit's default beta (read
# from its --help) with its leave-one-image-out cross-validation and its time.
# Usage: scripts/real_fruit_figures.sh [--data DIR] [--out DIR] [--build DIR] [--overlays DIR] [--betas "B ..."]
#   --overlays DIR  also writes 960x540 JPEG overlays of the held-out frames there (at the default beta)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
data="$here/../shared/data/real-fruit" out="$here/out/real-fruit" build="$here/build" overlays=""
betas="0.5 0.7 0.85 1.0"
while [ $# -gt 0 ]; do
  case "$1" in
    --data) data="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --overlays) overlays="$2"; shift 2 ;;
    --betas) betas="$2"; shift 2 ;;
    *) echo "real_fruit_figures: unknown option '$1'" >&2; exit 2 ;;
  esac
done
fit="$build/bin/unveil-fit-segmentation"
py=/usr/bin/python3
[ -x "$fit" ] || { echo "real_fruit_figures: $fit is missing (build first)" >&2; exit 1; }
# The default is the library's (SegmentationFitOptions::beta), as --help prints it.
default_beta=$("$fit" --help | sed -n 's/^ *--beta [A-Z]*[= []\([0-9.eE+-]*\).*/\1/p')
[ -n "$default_beta" ] || { echo "real_fruit_figures: cannot read the default --beta from $fit --help" >&2; exit 1; }
a=LOW_2022_10_03_P2 b=LOW_2022_10_12_P1
for f in $a $b; do
  [ -f "$data/$f.png" ] || { echo "real_fruit_figures: $data/$f.png is missing (--data DIR)" >&2; exit 1; }
done
mkdir -p "$out"
for f in $a $b; do
  "$py" "$here/scripts/box_masks.py" mask --annotations "$data/$f.json" --out "$out/${f}_mask.png" --negative-class TB_
done
pooled="$out/pooled.txt"
: > "$pooled"
echo
echo "Held out (fitted on one frame, scored on the other); the fit's default beta is $default_beta."
echo
echo "| fitted on | tested on | model | beta | box recall | box precision | pixel precision | pixel recall | labelled px |"
echo "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |"
for pair in "$a $b" "$b $a"; do
  set -- $pair
  train=$1 test=$2
  for beta in $betas; do
    for model in hsv gmm; do
      run="$out/${model}_beta${beta}_on_${train}"
      "$fit" --model "$model" --beta "$beta" --image "$data/$train.png" --mask "$out/${train}_mask.png" \
        --test-image "$data/$test.png" --test-mask "$out/${test}_mask.png" --out "$run.yaml" --overlays "$run" \
        > "$run.csv" 2> "$run.log"
      score=$("$py" "$here/scripts/box_masks.py" score --annotations "$data/$test.json" --labels "$run/${test}_labels.png")
      eval "$(echo "$score" | tr ' ' '\n' | sed 's/^/s_/')"
      # The fit's CSV: set,image,labelled_px,true_positive_px,false_positive_px,missed_px,precision,recall
      read -r tp fp fn p_precision p_recall < <(awk -F, '$1 == "test" { print $4, $5, $6, $7, $8 }' "$run.csv")
      echo "| $train | $test | $model | $beta | $s_recall ($s_found/$s_boxes) | $s_precision | $p_precision | $p_recall | $s_labelled_px |"
      echo "$model $beta $s_found $s_boxes $s_inside_px $s_labelled_px $tp $fp $fn" >> "$pooled"
      if [ -n "$overlays" ] && awk -v x="$beta" -v y="$default_beta" 'BEGIN { exit !(x + 0 == y + 0) }'; then
        mkdir -p "$overlays"
        "$py" -c "import sys; from PIL import Image; Image.open(sys.argv[1]).convert('RGB').resize((960, 540), Image.LANCZOS).save(sys.argv[2], quality=85, optimize=True)" \
          "$run/${test}_overlay.png" "$overlays/${model}_fitted_on_${train}_tested_on_${test}.jpg"
      fi
    done
  done
done
echo
echo "Both directions pooled (box recall over the hand-boxed fruit of both frames; precisions and"
echo "pixel recall over the labelled pixels of both held-out frames):"
echo
echo "| model | beta | box recall | box precision | pixel precision | pixel recall |"
echo "| --- | ---: | ---: | ---: | ---: | ---: |"
for model in hsv gmm; do
  for beta in $betas; do
    awk -v m="$model" -v b="$beta" '$1 == m && $2 == b {
        found += $3; boxes += $4; inside += $5; labelled += $6; tp += $7; fp += $8; fn += $9 }
      END { printf "| %s | %s | %.3f (%d/%d) | %.3f | %.3f | %.3f |\n", m, b, found / boxes, found, boxes,
                   inside / labelled, tp / (tp + fp), tp / (tp + fn) }' "$pooled"
  done
done
echo
echo "Fitted on both frames at the default beta ($default_beta): the fit's CSV (its cross-validation rows"
echo "are the held-out pixel scores above) and its time:"
for model in hsv gmm; do
  echo
  "$fit" --model "$model" --image "$data/$a.png" --mask "$out/${a}_mask.png" --image "$data/$b.png" \
    --mask "$out/${b}_mask.png" --out "$out/${model}_both.yaml" 2> "$out/${model}_both.log" |
    sed "s|$data/||g; s/^/$model: /"
  sed 's/^unveil-fit-segmentation: /fit on both: /' "$out/${model}_both.log"
done
