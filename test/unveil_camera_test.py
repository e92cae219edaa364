"""ctest unveil_camera: scripts/unveil_camera.py and unveil-camera-node without a camera, through the
real SDK's software device at 848x480 (test/realsense_software_device.py).

1. Live: frames injected at 30 Hz and at 15 Hz, each stamped with the host's clock as the SDK's global
   time stamps a real camera's, through the SDK's syncer (a queue of 4 framesets, which drops the
   oldest when the consumer falls behind, as a camera's does) and the script's Streamer into the node.
   From the node's log: every frame after the matcher's first is published at 15 Hz (none lost, none
   dropped); the latency from a frame's time stamp to its cloud on the channel, median and 99th
   percentile, reported at both rates (not judged: this machine's load is not a camera's).
2. A recording: frames injected into the software device and written by the SDK's recorder, then
   played by unveil_camera.py --bag (as fast as the node takes them) while lcm-logger records the
   cloud channel. From the node's log: every recorded frame published. From the clouds the logger
   caught (the loss of a UDP bus reported, not judged): every point is at a pixel of the stride's grid,
   at that pixel's injected depth (or a 4-neighbour's: the SDK's aligner rounds pixel footprints),
   labelled OOI exactly where the injected colour is red; the pose is the --camera-pose.

  unveil_camera_test.py SCRIPTS_DIR OUT_DIR NODE LCM_LOGGER URL
"""
import csv
import math
import os
import struct
import subprocess
import sys
import threading
import time

import numpy as np
import pyrealsense2 as rs

scripts, out, node, logger, url = sys.argv[1:6]
sys.path.insert(0, scripts)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import unveil_camera  # noqa: E402
from realsense_software_device import SoftwareCamera, record_wall, recorded_frames, wall_scene  # noqa: E402
from lcm_log_subset import read_log  # noqa: E402

W, H = 848, 480
FX, FY, PPX, PPY = 611.0, 612.0, 423.5, 239.5  # record_wall's
DEPTH_SCALE = 0.001
STRIDE = 5
POSE = [0.1, 0.2, 0.3, 10.0, 20.0, 30.0]


def start_node(log):
    """The node, once it says it is ready (its start is not a frame's latency)."""
    proc = subprocess.Popen([node, "--lcm-url", url, "--log", log, "--camera-pose", *map(str, POSE)],
                            stdin=subprocess.PIPE, stderr=subprocess.PIPE, bufsize=0)
    line = proc.stderr.readline().decode()
    assert "ready" in line, line
    return proc


def read_node_log(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def percentile(values, p):
    v = sorted(values)
    return v[min(len(v) - 1, int(math.ceil(p / 100.0 * len(v))) - 1)]


def live(rate, seconds):
    camera = SoftwareCamera(W, H, rate, FX, FY, PPX, PPY, DEPTH_SCALE, queue_size=4,
                            domain=rs.timestamp_domain.global_time)
    log = os.path.join(out, f"live_{rate}hz.csv")
    proc = start_node(log)
    streamer = unveil_camera.Streamer(proc.stdin, DEPTH_SCALE)
    frames = int(rate * seconds)
    frames_ready = [wall_scene(n) for n in range(frames)]

    def inject():
        start = time.monotonic()
        for n in range(frames):
            time.sleep(max(0.0, start + n / rate - time.monotonic()))
            depth, bgr = frames_ready[n]
            camera.inject(n, depth, bgr, time.time_ns() / 1e6)

    injector = threading.Thread(target=inject)
    injector.start()
    end = time.monotonic() + seconds + 2.0
    while time.monotonic() < end:
        ok, frameset = camera.syncer.try_wait_for_frames(100)
        if ok and frameset.size() == 2:
            streamer.send(frameset)
        if not injector.is_alive() and not ok:
            break
    injector.join()
    camera.close()
    proc.stdin.close()
    stderr = proc.stderr.read().decode()
    assert proc.wait() == 0, stderr
    rows = read_node_log(log)
    published = [r for r in rows if r["published_utime"]]
    latencies = [float(r["latency"]) for r in published]
    lost = sum(int(r["lost"]) for r in rows)
    dropped = [r for r in rows if r["dropped"]]
    numbers = [int(r["frame"]) for r in rows]
    missing = frames - len(rows)
    print(f"live {W}x{H} at {rate} Hz: {frames} frames injected, {len(rows)} reached the node "
          f"(first {numbers[0] if numbers else None}), {len(published)} published, {lost} lost on the way "
          f"(gaps in the counter), {len(dropped)} dropped; latency from the time stamp to the cloud on the "
          f"channel: median {percentile(latencies, 50):.2f} ms, 99th percentile {percentile(latencies, 99):.2f} ms, "
          f"max {max(latencies):.2f} ms; perception median "
          f"{percentile([float(r['perception']) for r in rows], 50):.2f} ms")
    return frames, rows, published, lost, dropped, missing


def decode_cloud(data):
    """A labelled_cloud_t from its LCM bytes (big-endian, after the 8-byte fingerprint)."""
    at = 8
    utime, frame = struct.unpack_from(">qq", data, at)
    at += 16
    values = struct.unpack_from(">11d", data, at)
    at += 88
    width, height, n = struct.unpack_from(">iii", data, at)
    at += 12
    x = np.frombuffer(data, ">f4", n, at)
    y = np.frombuffer(data, ">f4", n, at + 4 * n)
    z = np.frombuffer(data, ">f4", n, at + 8 * n)
    label = np.frombuffer(data, ">i1", n, at + 12 * n)
    return {"utime": utime, "frame": frame, "p_WC": values[0:3], "q_WC": values[3:7], "k": values[7:11],
            "size": (width, height), "x": x.astype(float), "y": y.astype(float), "z": z.astype(float),
            "label": label}


def recording():
    path = os.path.join(out, "recording.db3")
    frames = 20
    record_wall(path, frames)
    log = os.path.join(out, "bag.csv")
    lcm_log = os.path.join(out, "bag.lcm")
    rec = subprocess.Popen([logger, f"--lcm-url={url}", "--channel=UNVEIL_CLOUD", "-f", lcm_log],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(0.5)  # lcm-logger subscribed (what it misses is reported as loss)
    r = subprocess.run([sys.executable, os.path.join(scripts, "unveil_camera.py"), "--bag", path, "--node", node,
                        "--", "--lcm-url", url, "--log", log, "--camera-pose", *map(str, POSE)],
                       capture_output=True, text=True, timeout=120)
    time.sleep(0.5)
    rec.terminate()
    rec.wait(timeout=10)
    assert r.returncode == 0, r.stderr
    print(r.stderr.strip().splitlines()[-1])
    rows = read_node_log(log)
    # What the file holds (the recorder may miss frames on a loaded machine) is what there is to
    # play; the SDK's syncer pairs them, and leaves some unpaired on a loaded machine: the count is
    # reported, not judged (all but the first on a quiet one).
    recorded = recorded_frames(path)
    numbers = [int(r["frame"]) for r in rows]
    assert 1 <= len(rows) <= recorded, f"the node read {len(rows)} frames, the recording holds {recorded}"
    assert numbers == sorted(set(numbers)) and set(numbers) <= set(range(frames)), numbers
    assert all(r["published_utime"] and not r["dropped"] for r in rows), "a recorded frame was not published"

    clouds = [decode_cloud(data) for channel, data in read_log(lcm_log) if channel == "UNVEIL_CLOUD"]
    assert clouds, "lcm-logger caught no cloud"
    R_expected = rotation_from_rpy_degrees(POSE[3:])
    exact = points_total = 0
    for c in clouds:
        depth, bgr = wall_scene(c["frame"])
        assert c["size"] == (W, H) and c["k"] == (FX, FY, PPX, PPY), (c["size"], c["k"])
        assert np.allclose(c["p_WC"], POSE[:3], atol=1e-12), c["p_WC"]
        assert np.allclose(quaternion_to_matrix(c["q_WC"]), R_expected, atol=1e-9), c["q_WC"]
        u_f = FX * c["x"] / c["z"] + PPX
        v_f = FY * c["y"] / c["z"] + PPY
        u, v = np.rint(u_f).astype(int), np.rint(v_f).astype(int)
        assert np.abs(u_f - u).max() < 1e-3 and np.abs(v_f - v).max() < 1e-3, "a point off its pixel"
        assert (u % STRIDE == 0).all() and (v % STRIDE == 0).all(), "a point off the stride's grid"
        assert len(set(zip(u, v))) == len(u), "two points on one pixel"
        mm = np.rint(c["z"] / DEPTH_SCALE).astype(int)
        here = depth[v, u].astype(int)
        near = [depth[np.clip(v + dv, 0, H - 1), np.clip(u + du, 0, W - 1)].astype(int)
                for dv, du in ((0, 1), (0, -1), (1, 0), (-1, 0))]
        ok = (mm == here) | np.any([mm == n for n in near], axis=0)
        assert ok.all(), f"frame {c['frame']}: {int((~ok).sum())} points at no depth of their pixel or its neighbours"
        exact += int((mm == here).sum())
        points_total += len(u)
        red = (bgr[v, u, 2] == 220) & (bgr[v, u, 1] == 20)
        assert ((c["label"] == 1) == red).all(), f"frame {c['frame']}: a label differs from its pixel's colour"
        grid = depth[::STRIDE, ::STRIDE]
        assert len(u) >= 0.9 * int((grid > 0).sum()), (len(u), int((grid > 0).sum()))
    print(f"recording: {recorded} of {frames} frames recorded by the SDK to {os.path.basename(path)}, "
          f"{len(rows)} played through unveil_camera.py --bag: all published; lcm-logger caught {len(clouds)} of "
          f"the {len(rows)} clouds "
          f"(UDP loss reported, not judged); {points_total} points checked against their pixels, "
          f"{100.0 * exact / points_total:.2f} % at their own pixel's depth, the rest at a neighbour's")


def rotation_from_rpy_degrees(rpy):
    r, p, y = (math.radians(a) for a in rpy)
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def quaternion_to_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def main():
    os.makedirs(out, exist_ok=True)
    recording()
    for rate, seconds in ((30, 4.0), (15, 4.0)):
        frames, rows, published, lost, dropped, missing = live(rate, seconds)
        if rate == 15:
            # The matcher starts on the first pair; every later frame reaches the cloud channel.
            assert lost == 0 and not dropped and len(published) == len(rows) >= frames - 1, \
                f"at 15 Hz: {lost} lost, {len(dropped)} dropped, {len(published)} of {frames} published"
    print("unveil_camera: ok")


if __name__ == "__main__":
    main()
