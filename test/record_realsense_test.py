"""record_realsense.py without a camera: frames injected into the real SDK through its software
device (a depth and a colour sensor with known intrinsics), synchronised and aligned by the SDK,
written by the recorder, then read back by unveil-replay, whose clouds must hold the same pixels
at the same intrinsics."""
import os
import shutil
import subprocess
import sys

import numpy as np
from PIL import Image

scripts, out, replay = sys.argv[1:4]
sys.path.insert(0, scripts)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import record_realsense  # noqa: E402
from realsense_software_device import SoftwareCamera, recorded_frames  # noqa: E402

W, H = 64, 48
FX, FY, PPX, PPY = 50.0, 51.0, 31.5, 23.5
DEPTH_SCALE = 0.001


def main():
    camera = SoftwareCamera(W, H, 30, FX, FY, PPX, PPY, DEPTH_SCALE)
    recorder = record_realsense.Recorder(out, DEPTH_SCALE)
    rng = np.random.RandomState(7)
    injected = []
    for number in range(6):
        # A slanted plane 0.8-1.0 m with a nearer square (0.6 m): depth edges for the aligner.
        depth = (800 + (np.arange(W)[None, :] * 3 + np.arange(H)[:, None])).astype(np.uint16)
        depth[10:20, 20 + number:30 + number] = 600
        bgr = rng.randint(0, 256, (H, W, 3)).astype(np.uint8)
        camera.inject(number, depth, bgr, number * 33.3)
        frameset = camera.syncer.wait_for_frames(5000)
        if recorder.write(frameset) is not None:
            injected.append((depth, bgr))
    assert recorder.count >= 3, f"only {recorder.count} of 6 framesets had colour and depth"
    names = sorted(os.listdir(out))
    assert len(names) == 3 * recorder.count, names

    # The files: the colour exactly as injected, the depth as the SDK aligned it (nearly all
    # pixels as injected: identical intrinsics and identity extrinsics), the intrinsics exactly.
    for i, (depth, bgr) in enumerate(injected):
        base = os.path.join(out, f"frame_{i:06d}")
        rgb = np.asarray(Image.open(base + "_color.png"))
        assert (rgb == bgr[:, :, ::-1]).all(), f"{base}_color.png differs from the injected colour"
        written = np.asarray(Image.open(base + "_depth.png")).astype(np.uint16)
        assert written.shape == (H, W), written.shape
        valid = written != 0
        same = (written == depth) & valid
        assert same.sum() >= 0.8 * W * H, f"{base}_depth.png: only {same.sum()} of {W * H} pixels as injected"
        text = open(base + "_intrinsics.yaml").read()
        fields = dict(line.split(": ") for line in text.strip().split("\n"))
        assert [float(fields[k]) for k in ("fx", "fy", "cx", "cy", "depth_scale")] == [FX, FY, PPX, PPY, DEPTH_SCALE], text

    # unveil-replay reads the recording; its cloud of frame 0 is the written pixels at the
    # written intrinsics, point for point.
    clouds = out + "_clouds"
    r = subprocess.run([replay, "--input", out, "--roi", "0,0,0.9", "--roi-radius", "0.5", "--stride", "1",
                        "--write-clouds", clouds, "--out", out + "_twists.csv"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert f"{recorder.count} frames replayed, 0 skipped" in r.stdout, r.stdout
    points = read_pcd(os.path.join(clouds, "frame_000000.pcd"))
    written = np.asarray(Image.open(os.path.join(out, "frame_000000_depth.png"))).astype(np.uint16)
    rgb = np.asarray(Image.open(os.path.join(out, "frame_000000_color.png")))
    assert len(points["z"]) == int((written != 0).sum()), (len(points["z"]), int((written != 0).sum()))
    u = np.rint(FX * points["x"] / points["z"] + PPX).astype(int)
    v = np.rint(FY * points["y"] / points["z"] + PPY).astype(int)
    assert np.abs(points["z"] - written[v, u] * DEPTH_SCALE).max() < 1e-6
    packed = points["rgb"].view(np.uint32)
    r_, g_, b_ = (packed >> 16) & 255, (packed >> 8) & 255, packed & 255
    assert (r_ == rgb[v, u, 0]).all() and (g_ == rgb[v, u, 1]).all() and (b_ == rgb[v, u, 2]).all()
    assert len(set(zip(u, v))) == len(u), "two points on one pixel"
    print(f"record_realsense: ok, {recorder.count} framesets recorded through the software device, "
          f"{len(u)} points of frame 0 read back by unveil-replay at their pixels")
    convert_recording()


def convert_recording():
    """A recording of the SDK's recorder (.db3) converted to frame files by record_realsense.py --bag:
    every frameset the recording holds, once, its colour exactly as injected, with its own depth."""
    path = out + "_recording.db3"
    converted = out + "_converted"
    shutil.rmtree(converted, ignore_errors=True)  # a former run's
    if os.path.exists(path):
        os.remove(path)
    camera = SoftwareCamera(W, H, 30, FX, FY, PPX, PPY, DEPTH_SCALE, record=path)
    rng = np.random.RandomState(8)
    injected = []
    for number in range(8):
        depth = np.full((H, W), 700 + number, np.uint16)
        bgr = rng.randint(0, 256, (H, W, 3)).astype(np.uint8)
        camera.inject(number, depth, bgr, number * 33.3)
        camera.syncer.try_wait_for_frames(0)
        injected.append(bgr)
    camera.close()
    del camera
    r = subprocess.run([sys.executable, os.path.join(scripts, "record_realsense.py"), "--bag", path, "--out",
                        converted], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    # What the file holds (the recorder may miss frames on a loaded machine) is what there is to
    # convert; the SDK's syncer pairs them on playback, and leaves some unpaired on a loaded machine
    # (3 of 8 converted in one CI run; all but the first on a quiet one): reported, not judged.
    recorded = recorded_frames(path)
    names = sorted(n for n in os.listdir(converted) if n.endswith("_color.png"))
    assert 1 <= len(names) <= recorded, f"{len(names)} framesets converted, the recording holds {recorded}"
    numbers = []
    for name in names:
        rgb = np.asarray(Image.open(os.path.join(converted, name)))
        number = next((n for n, bgr in enumerate(injected) if (rgb == bgr[:, :, ::-1]).all()), None)
        assert number is not None, f"{name} is no injected colour"
        depth = np.asarray(Image.open(os.path.join(converted, name.replace("_color", "_depth"))))
        assert set(np.unique(depth)) <= {0, 700 + number}, f"{name}: the depth of another frame"
        numbers.append(number)
    assert numbers == sorted(set(numbers)), f"framesets converted twice or out of order: {numbers}"
    print(f"record_realsense --bag: {len(names)} framesets converted of the {recorded} the recording holds "
          f"({len(injected)} injected), each colour as injected, with its own depth, each once, in order")


def read_pcd(path):
    """x, y, z and the packed colour of a binary PCD file (unveil writes them so)."""
    with open(path, "rb") as f:
        header = {}
        while True:
            line = f.readline().decode("ascii").strip()
            key, _, value = line.partition(" ")
            header[key] = value.split()
            if key == "DATA":
                break
        assert header["DATA"] == ["binary"], header["DATA"]
        names, sizes, types = header["FIELDS"], [int(s) for s in header["SIZE"]], header["TYPE"]
        kinds = {"F": "f", "U": "u", "I": "i"}
        dtype = np.dtype([(n, f"<{kinds[t]}{s}") for n, s, t in zip(names, sizes, types)])
        data = np.frombuffer(f.read(), dtype=dtype, count=int(header["POINTS"][0]))
    colour = "rgba" if "rgba" in names else "rgb"
    return {"x": data["x"], "y": data["y"], "z": data["z"], "rgb": np.ascontiguousarray(data[colour])}


if __name__ == "__main__":
    main()
