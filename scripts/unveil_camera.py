#!/usr/bin/env python3
"""unveil-camera: an Intel RealSense camera's frames, live or from a .bag, into unveil's perception and
onto the cloud channel (UNVEIL_CLOUD).

  unveil_camera.py [--serial S] [--width 848 --height 480 --fps 30] [--filters spatial,hole_filling]
                   [--frames N] [--node PATH] [-- NODE_FLAGS...]
  unveil_camera.py --bag FILE [--real-time] [--keep-time] [--frames N] [-- NODE_FLAGS...]

Two processes. This script holds the camera (pyrealsense2, the SDK's own bindings): colour and depth,
the depth aligned to the colour stream (rs.align), then post-processed by the SDK's filters that
--filters names, in the SDK's order (spatial, temporal, hole_filling; none by default: the temporal
filter smears a moving eye-in-hand view, and none was measured on a real camera here; the SDK's
decimation is not offered, as it would break the pixel-for-pixel match of depth and colour: the
node's --stride thins the cloud instead); each frameset goes with the colour stream's intrinsics and its exposure's time stamp to the C++ node,
unveil-camera-node, through its standard input (lib/perception/rgbd_frame_stream.h). The node
segments it, makes the cloud, and publishes it with the camera's pose at the exposure, from the
robot's states (lib/camera/camera_node.h). The flags after "--" are the node's (unveil-camera-node
--help): the perception file, the stride, --lcm-url, --log, --camera-pose for a camera that does not
move.

The time stamp is the colour frame's, in the host's clock: the SDK's global time (on by default for
the D400 series), which converts the camera's hardware clock to the host's. A frame whose time stamp
is in another domain is stamped when it arrives (said once on stderr). A .bag's frames are stamped
when they are played (their recorded times are in the past, which no robot state matches) unless
--keep-time; --real-time plays it at its recorded pace, else as fast as the node takes the frames.

Setup, once: bash scripts/python_venv.sh realsense ~/.venvs/unveil-realsense (pyrealsense2 from PyPI;
Debian 12 packages no librealsense).

Tested without a camera through the SDK's software device (test/unveil_camera_test.py, ctest
unveil_camera): frames injected at 848x480 and 30 Hz, and recorded to a .bag by the SDK's recorder
and played back.
"""
import argparse
import signal
import struct
import subprocess
import sys
import threading
import time

try:
    import pyrealsense2 as rs
    from realsense_frames import Aligner, RealSenseError, framesets, open_pipeline
    from unveil_nodes import find_node
except ImportError as e:  # pragma: no cover - depends on the environment
    print(f"unveil-camera: {e.name} is not installed here: make the virtual environment with "
          "scripts/python_venv.sh realsense DIR", file=sys.stderr)
    sys.exit(1)

# lib/perception/rgbd_frame_stream.h
HEADER = struct.Struct("<4sIqqII5dII")
assert HEADER.size == 80
FILTERS = ("spatial", "temporal", "hole_filling")


def fail(message):
    print(f"unveil-camera: {message}", file=sys.stderr)
    sys.exit(1)


def host_utime():
    return time.time_ns() // 1000


class Streamer:
    """Aligns each frameset's depth to its colour and writes it to the node's pipe."""

    def __init__(self, pipe, depth_scale, filters=(), restamp=False):
        self.pipe = pipe
        self.depth_scale = float(depth_scale)
        self.aligned = Aligner(self._filter(name) for name in filters)
        self.restamp = restamp
        self.sent = 0
        self.said_domain = False

    @staticmethod
    def _filter(name):
        return {"spatial": rs.spatial_filter, "temporal": rs.temporal_filter,
                "hole_filling": rs.hole_filling_filter}[name]()

    def utime_of(self, color):
        if self.restamp:
            return host_utime()
        domain = color.get_frame_timestamp_domain()
        if domain in (rs.timestamp_domain.global_time, rs.timestamp_domain.system_time):
            return int(round(color.get_timestamp() * 1000.0))
        if not self.said_domain:
            print(f"unveil-camera: the colour frames' time stamps are in the {domain} domain, not the host's: "
                  "each frame is stamped when it arrives", file=sys.stderr)
            self.said_domain = True
        return host_utime()

    def send(self, frameset):
        """Writes one frameset; False when it lacks colour or depth (the SDK's syncer may give one alone)."""
        try:
            frame = self.aligned(frameset)
        except RealSenseError as e:
            fail(str(e))
        if frame is None:
            return False
        bgr, depth, k, color = frame
        h, w = depth.shape
        header = HEADER.pack(b"UVRF", 1, self.utime_of(color), color.get_frame_number(), w, h, k.fx, k.fy, k.ppx,
                             k.ppy, self.depth_scale, 0, 0)
        # A raw pipe may take part of 2 MB at a time (a signal in between): write until all is in.
        data = memoryview(header + bgr.tobytes() + depth.tobytes())
        while data:
            data = data[self.pipe.write(data):]
        self.sent += 1
        return True


def start_node(node, node_flags):
    """The node, once it says it is ready (its start would otherwise delay the first frames, and a
    camera drops those that come meanwhile); its messages are passed on to stderr."""
    try:
        proc = subprocess.Popen([node, *node_flags], stdin=subprocess.PIPE, stderr=subprocess.PIPE, bufsize=0)
    except OSError as e:
        fail(f"cannot start {node}: {e}")
    ready = threading.Event()

    def forward():
        for line in iter(proc.stderr.readline, b""):
            text = line.decode(errors="replace")
            sys.stderr.write(text)
            sys.stderr.flush()
            if "unveil-camera-node: ready" in text:
                ready.set()
        ready.set()  # ended before it was ready: the wait below returns, the exit status tells

    forwarder = threading.Thread(target=forward, daemon=True)
    forwarder.start()
    ready.wait(60)
    if proc.poll() is not None:
        forwarder.join(5)
        fail(f"{node} ended before it was ready (exit status {proc.returncode})")
    return proc, forwarder


def main():
    argv = sys.argv[1:]
    node_flags = []
    if "--" in argv:
        node_flags = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    parser = argparse.ArgumentParser(description="unveil-camera: a RealSense camera into unveil (see the docstring)")
    parser.add_argument("--bag", help="play this .bag instead of a live camera")
    parser.add_argument("--real-time", action="store_true", help="a .bag at its recorded pace")
    parser.add_argument("--keep-time", action="store_true", help="a .bag's recorded time stamps, not the host's now")
    parser.add_argument("--serial", help="the camera's serial number (default: the first camera)")
    parser.add_argument("--width", type=int, default=848)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--fps", type=int, default=30)
    parser.add_argument("--filters", default="", help=f"depth filters, comma-separated, of {', '.join(FILTERS)}")
    parser.add_argument("--frames", type=int, help="stop after this many frames (default: the .bag's end, or SIGINT)")
    parser.add_argument("--node", help="the unveil-camera-node executable (default: build/bin's, or on PATH)")
    args = parser.parse_args(argv)
    filters = [f for f in args.filters.split(",") if f]
    for f in filters:
        if f not in FILTERS:
            fail(f"--filters: '{f}' is not one of {', '.join(FILTERS)}")
    filters.sort(key=FILTERS.index)

    try:
        node, forwarder = start_node(find_node("unveil-camera-node", args.node), node_flags)
    except LookupError as e:
        fail(str(e))
    try:
        pipeline, depth_scale = open_pipeline(args.bag, args.serial, (args.width, args.height),
                                              (args.width, args.height), args.fps, args.real_time)
    except RealSenseError as e:
        node.stdin.close()
        node.wait()
        fail(str(e))
    streamer = Streamer(node.stdin, depth_scale, filters, restamp=bool(args.bag) and not args.keep_time)
    stopping = []
    signal.signal(signal.SIGINT, lambda *_: stopping.append(1))
    signal.signal(signal.SIGTERM, lambda *_: stopping.append(1))
    try:
        for frameset in framesets(pipeline, from_file=bool(args.bag)):
            if stopping or (args.frames is not None and streamer.sent >= args.frames):
                break
            try:
                streamer.send(frameset)
            except BrokenPipeError:
                fail("the node has ended")
    except RealSenseError as e:
        fail(str(e))
    finally:
        pipeline.stop()
        try:
            node.stdin.close()
        except BrokenPipeError:
            pass
        node.wait()
        forwarder.join(5)
    print(f"unveil-camera: {streamer.sent} frames sent; the node exited with {node.returncode}", file=sys.stderr)
    return 0 if node.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
