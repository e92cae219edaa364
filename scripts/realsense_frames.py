"""What the scripts on the RealSense SDK (record_realsense.py, unveil_camera.py) share: a camera or a
recording opened as the SDK's pipeline, and a frameset's colour and depth, the depth aligned to the
colour stream."""
import os

import numpy as np
import pyrealsense2 as rs


class RealSenseError(Exception):
    """A one-line reason the camera, the recording or a frame cannot be used."""


def open_pipeline(bag=None, serial=None, color=(848, 480), depth=(848, 480), fps=30, real_time=False):
    """The started pipeline of the camera (`serial`, or the first), or of the recording `bag` (a .bag
    of SDK 2.55 and before, the RealSense Viewer's; a .db3 of SDK 2.56 and later: played once, at its
    recorded pace with `real_time`, else as fast as the frames are taken), and its depth scale (m)."""
    config = rs.config()
    if bag:
        if not os.path.isfile(bag):
            raise RealSenseError(f"--bag {bag}: no such file")
        config.enable_device_from_file(bag, repeat_playback=False)
    else:
        if serial:
            config.enable_device(serial)
        config.enable_stream(rs.stream.color, color[0], color[1], rs.format.bgr8, fps)
        config.enable_stream(rs.stream.depth, depth[0], depth[1], rs.format.z16, fps)
    pipeline = rs.pipeline()
    try:
        profile = pipeline.start(config)
    except RuntimeError as e:
        raise RealSenseError(f"{'--bag ' + bag if bag else 'the camera'}: {e}") from None
    device = profile.get_device()
    if bag:
        device.as_playback().set_real_time(real_time)
    return pipeline, device.first_depth_sensor().get_depth_scale()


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
