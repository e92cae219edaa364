"""ctest record_handeye_pairs: scripts/record_handeye_pairs.py's recorder without an arm or a camera.
The simulator's views of the board (unveil-make-handeye-views, the vine cell's mount) go as colour
frames through the RealSense SDK's software device into the recorder, with each view's joints as the
arm would report them; unveil-handeye then finds the vine cell's mount from the pairs written.

  record_handeye_pairs_test.py SCRIPTS_DIR OUT_DIR BIN_DIR SCENE
"""
import math
import os
import re
import subprocess
import sys

import numpy as np
from PIL import Image

scripts, out, bin_dir, scene = sys.argv[1:5]
sys.path.insert(0, scripts)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import record_handeye_pairs  # noqa: E402
from realsense_software_device import SoftwareCamera  # noqa: E402


def main():
    views = os.path.join(out, "views")
    subprocess.run([os.path.join(bin_dir, "unveil-make-handeye-views"), "--out", views, "--scene", scene],
                   check=True, stdout=subprocess.DEVNULL)
    text = open(os.path.join(views, "pairs.yaml")).read()
    k = dict(re.findall(r"(fx|fy|cx|cy): ([0-9.e+-]+)", text))
    poses = re.findall(r"joints: \[([^\]]+)\], image: \"([^\"]+)\"", text)
    assert len(poses) == 15, len(poses)
    first = np.asarray(Image.open(os.path.join(views, poses[0][1])).convert("RGB"))
    h, w = first.shape[:2]
    camera = SoftwareCamera(w, h, 30, float(k["fx"]), float(k["fy"]), float(k["cx"]), float(k["cy"]), 0.001)
    recorder = record_handeye_pairs.PairRecorder(os.path.join(out, "recorded"), (9, 6), 0.02)
    depth = np.full((h, w), 400, np.uint16)
    for n, (joints, image) in enumerate(poses):
        rgb = np.asarray(Image.open(os.path.join(views, image)).convert("RGB"))
        camera.inject(n, depth, np.ascontiguousarray(rgb[:, :, ::-1]), n * 33.3)
        color = None
        for _ in range(50):
            ok, frameset = camera.syncer.try_wait_for_frames(100)
            if ok and frameset.get_color_frame() and frameset.get_color_frame().get_frame_number() == n:
                color = frameset.get_color_frame()
                break
        assert color is not None, f"the SDK gave no colour frame {n}"
        recorder.add(color, joints=[math.radians(float(v)) for v in joints.split(",")])
    camera.close()
    pairs = recorder.save()
    for (_, image), n in zip(poses, range(len(poses))):
        a = np.asarray(Image.open(os.path.join(views, image)).convert("RGB"))
        b = np.asarray(Image.open(os.path.join(out, "recorded", f"pose_{n + 1:02d}.png")))
        assert (a == b).all(), f"pose_{n + 1:02d}.png differs from {image}"
    r = subprocess.run([os.path.join(bin_dir, "unveil-handeye"), "--pairs", pairs, "--check", scene],
                       capture_output=True, text=True)
    print(r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr)
    assert r.returncode == 0, r.stdout + r.stderr
    print(f"record_handeye_pairs: {len(poses)} pairs recorded through the software device; "
          "unveil-handeye finds the cell's mount from them")


if __name__ == "__main__":
    main()
