#!/usr/bin/env python3
"""Records aligned colour and depth from an Intel RealSense camera as unveil's RGB-D frame files.

For each frameset the depth is aligned to the colour stream by the SDK (rs.align), then written as

  OUT/frame_NNNNNN_color.png       8-bit colour
  OUT/frame_NNNNNN_depth.png       16-bit depth, aligned to colour, in units of depth_scale
  OUT/frame_NNNNNN_intrinsics.yaml fx fy cx cy of the colour stream, depth_scale of the depth sensor

which `unveil-replay --input OUT` reads (docs/perception.md); the names'
order is time order.

Setup, once (pyrealsense2 is the SDK's own wheel on PyPI; Debian 12 packages no librealsense):

  python3 -m venv ~/.venvs/unveil-realsense        # Debian: apt install python3-venv
  ~/.venvs/unveil-realsense/bin/pip install pyrealsense2 numpy pillow

Then, with a camera on USB 3:

  ~/.venvs/unveil-realsense/bin/python scripts/record_realsense.py --out out/rec --frames 100

The same recording code is tested without a camera through the SDK's software device
(test/record_realsense_test.py, ctest record_realsense), which injects frames into the real
SDK: scripts/python_venv.sh realsense DIR makes the test's virtual environment.
"""
import argparse
import os
import sys


def fail(message):
    print(f"record_realsense: {message}", file=sys.stderr)
    sys.exit(1)


try:
    import numpy as np
    import pyrealsense2 as rs
    from PIL import Image
except ImportError as e:  # pragma: no cover - depends on the environment
    fail(f"{e.name} is not installed here; see this script's docstring for its virtual environment")


def intrinsics_yaml(intrinsics, depth_scale):
    """The frame's intrinsics file: the colour stream's pinhole (distortion ignored, as unveil's
    model has none; the D4xx colour stream reports Brown-Conrady with zero or small coefficients)."""
    return (f"fx: {intrinsics.fx!r}\nfy: {intrinsics.fy!r}\ncx: {intrinsics.ppx!r}\ncy: {intrinsics.ppy!r}\n"
            f"depth_scale: {depth_scale!r}\n")


class Recorder:
    """Aligns each frameset's depth to its colour and writes the three files of a frame."""

    def __init__(self, out_dir, depth_scale):
        self.out_dir = out_dir
        self.depth_scale = float(depth_scale)
        self.align = rs.align(rs.stream.color)
        self.count = 0
        os.makedirs(out_dir, exist_ok=True)

    def write(self, frameset):
        """Writes one frameset; returns the frame's name, or None when it lacks colour or depth."""
        aligned = self.align.process(frameset)
        color, depth = aligned.get_color_frame(), aligned.get_depth_frame()
        if not color or not depth:
            return None
        fmt = color.get_profile().format()
        pixels = np.asanyarray(color.get_data())
        if fmt == rs.format.bgr8:
            rgb = pixels[:, :, ::-1]
        elif fmt == rs.format.rgb8:
            rgb = pixels
        else:
            fail(f"the colour stream is {fmt}; record it as rgb8 or bgr8")
        depth_units = np.asanyarray(depth.get_data()).astype(np.uint16)
        if depth_units.shape != rgb.shape[:2]:
            fail(f"the aligned depth is {depth_units.shape[1]}x{depth_units.shape[0]} but the colour is "
                 f"{rgb.shape[1]}x{rgb.shape[0]}")
        intrinsics = color.get_profile().as_video_stream_profile().get_intrinsics()
        name = f"frame_{self.count:06d}"
        base = os.path.join(self.out_dir, name)
        try:
            Image.fromarray(np.ascontiguousarray(rgb)).save(base + "_color.png")
            Image.fromarray(np.ascontiguousarray(depth_units)).save(base + "_depth.png")
            with open(base + "_intrinsics.yaml", "w", encoding="utf-8") as f:
                f.write(intrinsics_yaml(intrinsics, self.depth_scale))
        except OSError as e:
            fail(f"{base}: cannot write the frame: {e}")
        self.count += 1
        return name


def record_camera(args):
    pipeline = rs.pipeline()
    config = rs.config()
    if args.serial:
        config.enable_device(args.serial)
    config.enable_stream(rs.stream.color, args.width, args.height, rs.format.bgr8, args.fps)
    config.enable_stream(rs.stream.depth, args.depth_width, args.depth_height, rs.format.z16, args.fps)
    try:
        profile = pipeline.start(config)
    except RuntimeError as e:
        fail(f"cannot start the camera: {e}")
    try:
        depth_scale = profile.get_device().first_depth_sensor().get_depth_scale()
        recorder = Recorder(args.out, depth_scale)
        for _ in range(args.skip):  # auto-exposure settles
            pipeline.wait_for_frames()
        while recorder.count < args.frames:
            recorder.write(pipeline.wait_for_frames())
    finally:
        pipeline.stop()
    print(f"record_realsense: wrote {recorder.count} frames to {args.out} (depth_scale {depth_scale} m)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="the folder of the frames")
    parser.add_argument("--frames", type=int, default=30, help="framesets to write (default 30)")
    parser.add_argument("--width", type=int, default=1280, help="colour width (default 1280)")
    parser.add_argument("--height", type=int, default=720, help="colour height (default 720)")
    parser.add_argument("--depth-width", type=int, default=848, help="depth width (default 848)")
    parser.add_argument("--depth-height", type=int, default=480, help="depth height (default 480)")
    parser.add_argument("--fps", type=int, default=30)
    parser.add_argument("--skip", type=int, default=30, help="framesets dropped first, for auto-exposure")
    parser.add_argument("--serial", help="the camera's serial number, when several are connected")
    args = parser.parse_args()
    if args.frames < 1:
        fail(f"--frames must be >= 1, got {args.frames}")
    record_camera(args)


if __name__ == "__main__":
    main()
