#!/usr/bin/env python3
"""Box annotations to training masks for unveil-fit-segmentation, and the box score of a labelling.

  box_masks.py mask  --annotations A.json --out A_mask.png [--object-class apple_ ...]
                     [--negative-class TB_ ...] [--ellipse-scale 0.8]
  box_masks.py score --annotations A.json --labels A_labels.png [--object-class apple_ ...]
                     [--recall-class apple_manual_annot] [--min-share 0.02]

Annotations are Supervisely JSON, as the images of ../shared/data/real-fruit have: `size`
{height, width} and `objects[]`, each with `classTitle` and `points.exterior` = [[x0, y0], [x1,
y1]] (top-left, bottom-right, pixels, inclusive). A class is chosen by a prefix of its title.

mask: the mask PNG (8-bit, the image's size) unveil-fit-segmentation reads.
  255  inside the central ellipse of an object box: the ellipse inscribed in the box, its
       half-axes times --ellipse-scale (fruit is round; the box's corners are leaf and sky);
  0    outside every box, and inside a box of a --negative-class (not in an object box);
  128  the rest (an object box outside its ellipse, a box of another class): ignored.

score: the issue's box score of a labelling (a PNG, non-zero = labelled object):
  recall     share of the --recall-class boxes in which at least --min-share of the pixels
             are labelled;
  precision  share of the labelled pixels that lie inside any --object-class box.
Printed as one line of key=value, for scripts (recall found boxes precision labelled_px
inside_px: the counts let a script pool several images).

Needs Debian's python3-numpy and python3-pil (both come with python3-matplotlib).
"""
import argparse
import json
import sys

import numpy as np
from PIL import Image

IGNORE = 128


def fail(message):
    print(f"box_masks: {message}", file=sys.stderr)
    sys.exit(1)


def load_boxes(path):
    """(width, height, [(class, x0, y0, x1, y1)]) of a Supervisely annotation file."""
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read the annotations: {e}")
    try:
        i = 0
        width, height = int(doc["size"]["width"]), int(doc["size"]["height"])
        boxes = []
        for i, obj in enumerate(doc["objects"]):
            (x0, y0), (x1, y1) = obj["points"]["exterior"]
            x0, x1 = sorted((int(round(x0)), int(round(x1))))
            y0, y1 = sorted((int(round(y0)), int(round(y1))))
            boxes.append((str(obj["classTitle"]), x0, y0, x1, y1))
    except (KeyError, TypeError, ValueError) as e:
        fail(f"{path}: objects[{i}]: not a Supervisely box ({e!r})")
    if width <= 0 or height <= 0:
        fail(f"{path}: size {width}x{height} is not an image size")
    return width, height, boxes


def chosen(title, prefixes):
    return any(title.startswith(p) for p in prefixes)


def clip(box, width, height):
    _, x0, y0, x1, y1 = box
    return max(x0, 0), max(y0, 0), min(x1, width - 1), min(y1, height - 1)


def make_mask(width, height, boxes, object_classes, negative_classes, scale):
    mask = np.zeros((height, width), np.uint8)
    objects = [b for b in boxes if chosen(b[0], object_classes)]
    others = [b for b in boxes if not chosen(b[0], object_classes) and not chosen(b[0], negative_classes)]
    for b in objects + others:  # every box but the negative ones: ignored first
        x0, y0, x1, y1 = clip(b, width, height)
        if x1 >= x0 and y1 >= y0:
            mask[y0:y1 + 1, x0:x1 + 1] = IGNORE
    yy, xx = np.mgrid[0:height, 0:width]
    for b in objects:
        _, x0, y0, x1, y1 = b
        cx, cy = (x0 + x1) / 2.0, (y0 + y1) / 2.0
        ax, ay = scale * (x1 - x0 + 1) / 2.0, scale * (y1 - y0 + 1) / 2.0
        if ax <= 0 or ay <= 0:
            continue
        u0, v0, u1, v1 = clip(b, width, height)
        if u1 < u0 or v1 < v0:
            continue
        sub_x, sub_y = xx[v0:v1 + 1, u0:u1 + 1], yy[v0:v1 + 1, u0:u1 + 1]
        inside = ((sub_x - cx) / ax) ** 2 + ((sub_y - cy) / ay) ** 2 <= 1.0
        mask[v0:v1 + 1, u0:u1 + 1][inside] = 255
    return mask


def score(width, height, boxes, labels, object_classes, recall_classes, min_share):
    labelled = labels != 0
    in_object = np.zeros_like(labelled)
    for b in boxes:
        if chosen(b[0], object_classes):
            x0, y0, x1, y1 = clip(b, width, height)
            if x1 >= x0 and y1 >= y0:  # (a box wholly outside the image has none)
                in_object[y0:y1 + 1, x0:x1 + 1] = True
    found = total = 0
    for b in boxes:
        if not chosen(b[0], recall_classes):
            continue
        x0, y0, x1, y1 = clip(b, width, height)
        if x1 < x0 or y1 < y0:
            continue
        total += 1
        share = labelled[y0:y1 + 1, x0:x1 + 1].mean()
        found += 1 if share >= min_share else 0
    n = int(labelled.sum())
    inside = int((labelled & in_object).sum())
    precision = float(inside) / n if n else float("nan")
    recall = found / total if total else float("nan")
    return {"recall": recall, "found": found, "boxes": total, "precision": precision,
            "labelled_px": n, "inside_px": inside}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    m = sub.add_parser("mask", help="write a training mask from box annotations")
    m.add_argument("--annotations", required=True)
    m.add_argument("--out", required=True)
    m.add_argument("--object-class", action="append", default=None,
                   help="title prefix of the object's boxes (repeatable; default apple_)")
    m.add_argument("--negative-class", action="append", default=[],
                   help="title prefix of boxes that are surely not the object (repeatable)")
    m.add_argument("--ellipse-scale", type=float, default=0.8,
                   help="the object ellipse's half-axes as a share of the box's (default 0.8)")
    s = sub.add_parser("score", help="the box score of a labelling")
    s.add_argument("--annotations", required=True)
    s.add_argument("--labels", required=True, help="PNG, non-zero = labelled object")
    s.add_argument("--object-class", action="append", default=None,
                   help="title prefix of the boxes that count for precision (default apple_)")
    s.add_argument("--recall-class", action="append", default=None,
                   help="title prefix of the boxes recall counts (default apple_manual_annot)")
    s.add_argument("--min-share", type=float, default=0.02,
                   help="a box is found when this share of its pixels is labelled (default 0.02)")
    args = parser.parse_args()
    object_classes = args.object_class or ["apple_"]
    width, height, boxes = load_boxes(args.annotations)
    if args.command == "mask":
        if not 0.0 < args.ellipse_scale <= 1.0:
            fail(f"--ellipse-scale must be in (0, 1], got {args.ellipse_scale}")
        mask = make_mask(width, height, boxes, object_classes, args.negative_class, args.ellipse_scale)
        try:
            Image.fromarray(mask).save(args.out)
        except OSError as e:
            fail(f"{args.out}: cannot write the mask: {e}")
        counts = {v: int((mask == v).sum()) for v in (255, 0, IGNORE)}
        print(f"{args.out}: {width}x{height}, object {counts[255]} px, not object {counts[0]} px, "
              f"ignored {counts[IGNORE]} px, from {sum(chosen(b[0], object_classes) for b in boxes)} "
              f"object boxes of {len(boxes)}")
        return
    try:
        image = Image.open(args.labels)
        labels = np.asarray(image.convert("L"))
    except OSError as e:
        fail(f"{args.labels}: cannot read the labelling: {e}")
    if labels.shape != (height, width):
        fail(f"{args.labels}: the labelling is {labels.shape[1]}x{labels.shape[0]} but "
             f"{args.annotations} is {width}x{height}")
    if not 0.0 < args.min_share <= 1.0:
        fail(f"--min-share must be in (0, 1], got {args.min_share}")
    r = score(width, height, boxes, labels, object_classes,
              args.recall_class or ["apple_manual_annot"], args.min_share)
    print(f"recall={r['recall']:.3f} found={r['found']} boxes={r['boxes']} "
          f"precision={r['precision']:.3f} labelled_px={r['labelled_px']} inside_px={r['inside_px']}")


if __name__ == "__main__":
    main()
