"""What the scripts on the RealSense SDK (record_realsense.py, unveil_camera.py, record_handeye_pairs.py)
share: a camera or a recording opened, its framesets, and a frameset's colour and depth, the depth
aligned to the colour stream."""
import os

import numpy as np
import pyrealsense2 as rs


class RealSenseError(Exception):
    """A one-line reason the camera, the recording or a frame cannot be used."""


def open_pipeline(bag=None, serial=None, color=(848, 480), depth=(848, 480), fps=30, real_time=False):
    """The started pipeline of the camera (`serial`, or the first), or a Recording of `bag`, and its
    depth scale (m)."""
    if bag:
        recording = Recording(bag, real_time)
        return recording, recording.depth_scale
    config = rs.config()
    if serial:
        config.enable_device(serial)
    config.enable_stream(rs.stream.color, color[0], color[1], rs.format.bgr8, fps)
    config.enable_stream(rs.stream.depth, depth[0], depth[1], rs.format.z16, fps)
    pipeline = rs.pipeline()
    try:
        profile = pipeline.start(config)
    except RuntimeError as e:
        raise RealSenseError(f"the camera: {e}") from None
    return pipeline, profile.get_device().first_depth_sensor().get_depth_scale()


def framesets(pipeline, from_file):
    """The pipeline's (or Recording's) framesets until a recording (`from_file`) ends; RealSenseError
    when a camera gives none for 5 s."""
    while True:
        try:
            yield pipeline.wait_for_frames(5000)
        except RuntimeError:
            if from_file:
                return  # the end of the recording
            raise RealSenseError("no frames from the camera for 5 s") from None


class Recording:
    """A recording (a .bag of SDK 2.55 and before, the RealSense Viewer's; a .db3 of SDK 2.56 and
    later) played once, like a pipeline: at its recorded pace with `real_time`, else as fast as its
    framesets are taken. Its sensors feed a syncer directly: the SDK's pipeline starts playing
    before its first wait_for_frames and drops the first frames of a recording (0 to 2 of 8 in a
    test). The syncer's matcher leaves the first frame of each stream unpaired, so a recording of N
    framesets gives N - 1 on a quiet machine; on a loaded one it has left more unpaired (3 of 8
    pairs made in one run)."""

    def __init__(self, path, real_time=False):
        if not os.path.isfile(path):
            raise RealSenseError(f"--bag {path}: no such file")
        try:
            self.device = rs.context().load_device(path)
        except RuntimeError as e:
            raise RealSenseError(f"--bag {path}: {e}") from None
        self.playback = self.device.as_playback()
        self.playback.set_real_time(real_time)
        self.depth_scale = self.device.first_depth_sensor().get_depth_scale()
        self.syncer = rs.syncer(4)
        self.sensors = self.device.query_sensors()
        for sensor in self.sensors:
            sensor.open(sensor.get_stream_profiles())
            sensor.start(self.syncer)

    def wait_for_frames(self, timeout_ms=5000):
        """The next frameset; RuntimeError at the end of the recording (as a pipeline's on a timeout)."""
        waited = 0
        while True:
            ok, frameset = self.syncer.try_wait_for_frames(100)
            if ok:
                return frameset
            waited += 100
            if self.playback.current_status() == rs.playback_status.stopped or waited >= timeout_ms:
                raise RuntimeError("the end of the recording")

    def stop(self):
        for sensor in self.sensors:
            sensor.stop()
            sensor.close()


class Aligner:
    """A frameset's colour (BGR) and its depth aligned to the colour (rs.align), then through `filters`
    (the SDK's post-processing blocks, on the aligned depth)."""

    def __init__(self, filters=()):
        self.align = rs.align(rs.stream.color)
        self.filters = list(filters)
        self.last_number = None

    def __call__(self, frameset):
        """(bgr HxWx3 uint8, depth HxW uint16, the colour stream's intrinsics, the colour frame), or
        None when the frameset lacks colour or depth (the SDK's syncer may give one alone), or holds
        the colour frame of the last one again (its syncer pairs each new frame of either stream
        with the other's newest: a recording played faster than real time gives such pairs)."""
        aligned = self.align.process(frameset)
        color, depth = aligned.get_color_frame(), aligned.get_depth_frame()
        if not color or not depth or color.get_frame_number() == self.last_number:
            return None
        self.last_number = color.get_frame_number()
        for f in self.filters:
            depth = f.process(depth)
        fmt = color.get_profile().format()
        pixels = np.asanyarray(color.get_data())
        if fmt == rs.format.rgb8:
            pixels = pixels[:, :, ::-1]
        elif fmt != rs.format.bgr8:
            raise RealSenseError(f"the colour stream is {fmt}; unveil takes bgr8 or rgb8")
        depth_units = np.asanyarray(depth.get_data())
        if depth_units.shape != pixels.shape[:2] or depth_units.dtype != np.uint16:
            raise RealSenseError(f"the aligned depth is {depth_units.shape[1]}x{depth_units.shape[0]} "
                                 f"{depth_units.dtype} but the colour is {pixels.shape[1]}x{pixels.shape[0]}")
        intrinsics = color.get_profile().as_video_stream_profile().get_intrinsics()
        return np.ascontiguousarray(pixels), np.ascontiguousarray(depth_units), intrinsics, color
