"""scripts/box_masks.py on a small annotation file of its own: the mask's three values where
they must be, the box score of a known labelling, and one-line errors."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

SCRIPT = sys.argv[1]


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def main():
    d = tempfile.mkdtemp(prefix="box_masks_test_")
    ann = os.path.join(d, "a.json")
    objects = [
        {"classTitle": "apple_manual_annot", "points": {"exterior": [[10, 10], [29, 29]]}},
        {"classTitle": "apple_Y5L_std_bbox", "points": {"exterior": [[50, 10], [69, 29]]}},
        {"classTitle": "TB_manual_annot", "points": {"exterior": [[10, 50], [29, 69]]}},
        {"classTitle": "post", "points": {"exterior": [[50, 50], [69, 69]]}},
    ]
    with open(ann, "w") as f:
        json.dump({"size": {"height": 80, "width": 100}, "objects": objects}, f)
    mask_path = os.path.join(d, "m.png")
    r = run("mask", "--annotations", ann, "--out", mask_path, "--negative-class", "TB_")
    assert r.returncode == 0, r.stderr
    m = np.asarray(Image.open(mask_path))
    assert m.shape == (80, 100) and m.dtype == np.uint8, m.shape
    assert m[19, 19] == 255 and m[19, 59] == 255            # box centres: object
    assert m[10, 10] == 128 and m[10, 50] == 128            # box corners: outside the ellipse, ignored
    assert m[59, 19] == 0                                   # a negative-class box: not object
    assert m[59, 59] == 128                                 # another class: ignored
    assert m[40, 40] == 0 and m[0, 0] == 0                  # outside every box
    # The ellipse (scale 0.8 of a 20x20 box: half-axes 8 around 19.5): column 27 is 7.5 from
    # the centre, in; column 28 is 8.5, out.
    assert m[19, 27] == 255 and m[19, 28] == 128, (m[19, 27], m[19, 28])
    assert m[27, 19] == 255 and m[28, 19] == 128, (m[27, 19], m[28, 19])
    # Score: the first apple box fully labelled, 1 % of the second, 50 px outside every apple box.
    labels = np.zeros((80, 100), np.uint8)
    labels[10:30, 10:30] = 255
    labels[10, 50:54] = 255          # 4 of 400 px: below 2 %
    labels[75, 0:50] = 255
    lab_path = os.path.join(d, "l.png")
    Image.fromarray(labels).save(lab_path)
    r = run("score", "--annotations", ann, "--labels", lab_path, "--recall-class", "apple_")
    assert r.returncode == 0, r.stderr
    got = dict(kv.split("=") for kv in r.stdout.split())
    assert got["found"] == "1" and got["boxes"] == "2", r.stdout
    assert abs(float(got["precision"]) - 404 / 454) < 1e-3, r.stdout
    # Errors: one line, naming the file.
    with open(os.path.join(d, "bad.json"), "w") as f:
        f.write('{"size": {"height": 8, "width": 8}, "objects": [{"classTitle": "x"}]}')
    r = run("mask", "--annotations", os.path.join(d, "bad.json"), "--out", mask_path)
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "bad.json: objects[0]: not a Supervisely box" in r.stderr, r.stderr
    r = run("score", "--annotations", ann, "--labels", os.path.join(d, "nowhere.png"))
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "nowhere.png: cannot read the labelling" in r.stderr, r.stderr
    print("box_masks: ok")


if __name__ == "__main__":
    main()
