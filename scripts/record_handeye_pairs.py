#!/usr/bin/env python3
"""Records hand-eye pairs with the arm and the camera: at each pose the operator has put the arm in
(freedrive, or the pendant), one colour image of the calibration board and the flange's pose, into
the pairs file unveil-handeye reads (docs/real-cell.md, lib/calibration/hand_eye_file.h).

  record_handeye_pairs.py --robot-ip IP --out DIR [--inner-corners 9 6] [--square 0.02] [--joints]

Each Enter takes a pair (the newest colour frame and, at the same moment, the arm's pose); "q" and
Enter ends and writes DIR/pairs.yaml beside DIR/pose_NN.png. The pose is the controller's TCP pose
(RTDE's getActualTCPPose, from the arm's own calibrated kinematics): set the TCP offset to zero on
the pendant first, so that the TCP is the flange; --joints records the joints instead (UR's nominal
kinematics: a few millimetres off on a particular arm). Only the receive interface is opened: the
script never moves the arm.

Setup, once: bash scripts/python_venv.sh cell ~/.venvs/unveil-cell (pyrealsense2, numpy, pillow and
ur_rtde from PyPI). Tested without an arm or a camera (test/record_handeye_pairs_test.py, ctest
record_handeye_pairs): the simulator's board images through the SDK's software device, then
unveil-handeye on the pairs written.
"""
import argparse
import math
import os
import sys


def fail(message):
    print(f"record_handeye_pairs: {message}", file=sys.stderr)
    sys.exit(1)


try:
    import numpy as np
    from PIL import Image
    from realsense_frames import RealSenseError, open_pipeline
except ImportError as e:  # pragma: no cover - depends on the environment
    fail(f"{e.name} is not installed here: make the virtual environment with scripts/python_venv.sh cell DIR")


class PairRecorder:
    """The images and poses of a calibration, written as unveil-handeye's pairs file."""

    def __init__(self, out_dir, inner_corners, square):
        self.out_dir = out_dir
        self.inner_corners = inner_corners
        self.square = square
        self.intrinsics = None
        self.poses = []
        os.makedirs(out_dir, exist_ok=True)

    def add(self, color_frame, tcp_pose=None, joints=None):
        """One pair: a colour frame of the SDK (bgr8 or rgb8) and the arm's TCP pose ([x, y, z, rx, ry, rz],
        m and a rotation vector) or joints (rad)."""
        import pyrealsense2 as rs
        k = color_frame.get_profile().as_video_stream_profile().get_intrinsics()
        intrinsics = (k.fx, k.fy, k.ppx, k.ppy)
        if self.intrinsics is not None and intrinsics != self.intrinsics:
            fail(f"the colour stream's intrinsics changed from {self.intrinsics} to {intrinsics}")
        self.intrinsics = intrinsics
        pixels = np.asanyarray(color_frame.get_data())
        fmt = color_frame.get_profile().format()
        if fmt == rs.format.bgr8:
            pixels = pixels[:, :, ::-1]
        elif fmt != rs.format.rgb8:
            fail(f"the colour stream is {fmt}; use rgb8 or bgr8")
        name = f"pose_{len(self.poses) + 1:02d}.png"
        Image.fromarray(np.ascontiguousarray(pixels)).save(os.path.join(self.out_dir, name))
        values = [float(v) for v in (tcp_pose if tcp_pose is not None else joints)]
        if len(values) != 6 or not all(math.isfinite(v) for v in values):
            fail(f"the arm's pose is not six finite numbers: {values}")
        if tcp_pose is not None:
            self.poses.append(f"  - {{tcp_pose: [{', '.join(repr(v) for v in values)}], image: \"{name}\"}}")
        else:
            degrees = [math.degrees(v) for v in values]
            self.poses.append(f"  - {{joints: [{', '.join(repr(v) for v in degrees)}], image: \"{name}\"}}")
        return name

    def save(self):
        """Writes DIR/pairs.yaml; returns its path."""
        if self.intrinsics is None:
            fail("no pair was taken: nothing to write")
        fx, fy, cx, cy = self.intrinsics
        path = os.path.join(self.out_dir, "pairs.yaml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(f"# hand-eye pairs (lib/calibration/hand_eye_file.h): unveil-handeye --pairs {path}\n"
                    f"intrinsics: {{fx: {fx!r}, fy: {fy!r}, cx: {cx!r}, cy: {cy!r}}}\n"
                    f"board: {{inner_corners: [{self.inner_corners[0]}, {self.inner_corners[1]}], "
                    f"square: {self.square!r}}}\n"
                    "poses:\n" + "\n".join(self.poses) + "\n")
        return path


def main():
    parser = argparse.ArgumentParser(description="hand-eye pairs from the arm and the camera (see the docstring)")
    parser.add_argument("--robot-ip", required=True)
    parser.add_argument("--out", required=True, help="the folder of the images and pairs.yaml")
    parser.add_argument("--inner-corners", type=int, nargs=2, default=[9, 6], help="corners per row, per column")
    parser.add_argument("--square", type=float, default=0.02, help="the board's square (m, default 0.02)")
    parser.add_argument("--joints", action="store_true", help="record the joints, not the controller's TCP pose")
    parser.add_argument("--serial", help="the camera's serial number (default: the first camera)")
    parser.add_argument("--width", type=int, default=1280)
    parser.add_argument("--height", type=int, default=720)
    args = parser.parse_args()
    if not (args.square > 0 and min(args.inner_corners) >= 2):
        fail(f"--square must be > 0 and --inner-corners at least 2 2, got {args.square}, {args.inner_corners}")
    try:
        import rtde_receive
    except ImportError:
        fail("ur_rtde is not installed here: make the virtual environment with scripts/python_venv.sh cell DIR")
    try:
        receive = rtde_receive.RTDEReceiveInterface(args.robot_ip)
    except RuntimeError as e:
        fail(f"--robot-ip {args.robot_ip}: cannot connect to the arm: {e}")
    try:
        pipeline, _ = open_pipeline(serial=args.serial, color=(args.width, args.height), depth=(848, 480))
    except RealSenseError as e:
        fail(str(e))
    recorder = PairRecorder(args.out, args.inner_corners, args.square)
    print("Move the arm to a pose with the whole board in view, then Enter; q and Enter to finish "
          "(15 poses, 0.3-0.45 m away, tilted up to 30-40 degrees about different axes).")
    try:
        while True:
            answer = input(f"pose {len(recorder.poses) + 1}> ").strip().lower()
            if answer == "q":
                break
            for _ in range(5):  # frames queued while the arm moved are not this pose's
                pipeline.poll_for_frames()
            color = pipeline.wait_for_frames(5000).get_color_frame()
            pose = receive.getActualQ() if args.joints else receive.getActualTCPPose()
            name = recorder.add(color, joints=pose) if args.joints else recorder.add(color, tcp_pose=pose)
            print(f"  {name}: {[round(v, 4) for v in pose]}")
    except EOFError:
        pass
    finally:
        pipeline.stop()
    path = recorder.save()
    print(f"record_handeye_pairs: {len(recorder.poses)} pairs in {path}; next: unveil-handeye --pairs {path}")


if __name__ == "__main__":
    main()
