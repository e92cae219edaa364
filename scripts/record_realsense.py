#!/usr/bin/env python3
"""Records aligned colour and depth from an Intel RealSense camera as unveil's RGB-D frame files.

For each frameset the depth is aligned to the colour stream by the SDK (rs.align), then written as

  OUT/frame_NNNNNN_color.png       8-bit colour
  OUT/frame_NNNNNN_depth.png       16-bit depth, aligned to colour, in units of depth_scale
  OUT/frame_NNNNNN_intrinsics.yaml fx fy cx cy of the colour stream, depth_scale of the depth sensor

which `unveil-replay --input OUT` reads (docs/perception.md); the names'
order is time order.

Setup, once (pyrealsense2 is the SDK's own wheel on PyPI; Debian 12 packages no librealsense):

  bash scripts/python_venv.sh realsense ~/.venvs/unveil-realsense

Then, with a camera on USB 3:

  ~/.venvs/unveil-realsense/bin/python scripts/record_realsense.py --out out/rec --frames 100

or, to convert a recording of the RealSense Viewer or the SDK's recorder (.bag, or .db3 of SDK 2.56
and later) to frame files, every frameset of it:

  ~/.venvs/unveil-realsense/bin/python scripts/record_realsense.py --bag rec.db3 --out out/rec

The same recording code is tested without a camera through the SDK's software device
(test/record_realsense_test.py, ctest record_realsense), which injects frames into the real
SDK and records them with its recorder: scripts/python_venv.sh realsense DIR makes the test's
virtual environment.
"""
import argparse
import os
import sys


def fail(message):
    print(f"record_realsense: {message}", file=sys.stderr)
    sys.exit(1)


try:
    import numpy as np
    from PIL import Image
    from realsense_frames import Aligner, RealSenseError, framesets, open_pipeline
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
        self.aligned = Aligner()
        self.count = 0
        os.makedirs(out_dir, exist_ok=True)

    def write(self, frameset):
        """Writes one frameset; returns the frame's name, or None when it lacks colour or depth."""
        try:
            frame = self.aligned(frameset)
        except RealSenseError as e:
            fail(str(e))
        if frame is None:
            return None
        bgr, depth_units, intrinsics, _ = frame
        rgb = bgr[:, :, ::-1]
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


def record(args):
    try:
        pipeline, depth_scale = open_pipeline(args.bag, args.serial, (args.width, args.height),
                                              (args.depth_width, args.depth_height), args.fps)
    except RealSenseError as e:
        fail(str(e))
    try:
        recorder = Recorder(args.out, depth_scale)
        for _ in range(0 if args.bag else args.skip):  # auto-exposure settles
            pipeline.wait_for_frames()
        for frameset in framesets(pipeline, from_file=bool(args.bag)):
            if args.frames is not None and recorder.count >= args.frames:
                break
            recorder.write(frameset)
    except RealSenseError as e:
        fail(str(e))
    finally:
        pipeline.stop()
    print(f"record_realsense: wrote {recorder.count} frames to {args.out} (depth_scale {depth_scale} m)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="the folder of the frames")
    parser.add_argument("--frames", type=int, help="framesets to write (default 30 from a camera, all of a --bag)")
    parser.add_argument("--bag", help="convert this recording (.bag or .db3) instead of recording a camera")
    parser.add_argument("--width", type=int, default=1280, help="colour width (default 1280)")
    parser.add_argument("--height", type=int, default=720, help="colour height (default 720)")
    parser.add_argument("--depth-width", type=int, default=848, help="depth width (default 848)")
    parser.add_argument("--depth-height", type=int, default=480, help="depth height (default 480)")
    parser.add_argument("--fps", type=int, default=30)
    parser.add_argument("--skip", type=int, default=30, help="framesets dropped first, for auto-exposure")
    parser.add_argument("--serial", help="the camera's serial number, when several are connected")
    args = parser.parse_args()
    if args.frames is None and not args.bag:
        args.frames = 30
    if args.frames is not None and args.frames < 1:
        fail(f"--frames must be >= 1, got {args.frames}")
    record(args)


if __name__ == "__main__":
    main()
