"""A RealSense camera made of the SDK's software device, for the tests of the camera scripts: a depth
and a colour sensor with the same intrinsics and identity extrinsics, into whose streams a test injects
frames, which the SDK's syncer pairs (and, with `record`, the SDK's recorder writes to a file)."""
import sqlite3
import time

import numpy as np
import pyrealsense2 as rs


class SoftwareCamera:
    def __init__(self, width, height, fps, fx, fy, ppx, ppy, depth_scale, record=None, queue_size=1,
                 domain=rs.timestamp_domain.hardware_clock):
        self.width, self.height, self.domain = width, height, domain
        k = rs.intrinsics()
        k.width, k.height = width, height
        k.fx, k.fy, k.ppx, k.ppy = fx, fy, ppx, ppy
        k.model, k.coeffs = rs.distortion.none, [0.0] * 5
        self.device = rs.software_device()
        self.depth_sensor, self.color_sensor = self.device.add_sensor("Depth"), self.device.add_sensor("Color")
        self.depth_profile = self.depth_sensor.add_video_stream(self._stream(rs.stream.depth, 0, 2, rs.format.z16, k, fps))
        self.color_profile = self.color_sensor.add_video_stream(self._stream(rs.stream.color, 1, 3, rs.format.bgr8, k, fps))
        self.depth_sensor.add_read_only_option(rs.option.depth_units, depth_scale)
        identity = rs.extrinsics()
        identity.rotation, identity.translation = [1, 0, 0, 0, 1, 0, 0, 0, 1], [0, 0, 0]
        self.depth_profile.register_extrinsics_to(self.color_profile, identity)
        self.device.create_matcher(rs.matchers.default)
        self.recorder = rs.recorder(record, self.device) if record else None
        self.syncer = rs.syncer(queue_size)
        self.depth_sensor.open(self.depth_profile)
        self.color_sensor.open(self.color_profile)
        self.depth_sensor.start(self.syncer)
        self.color_sensor.start(self.syncer)

    def _stream(self, kind, uid, bpp, fmt, intrinsics, fps):
        s = rs.video_stream()
        s.type, s.index, s.uid = kind, 0, uid
        s.width, s.height, s.fps, s.bpp, s.fmt = self.width, self.height, fps, bpp, fmt
        s.intrinsics = intrinsics
        return s

    def _frame(self, profile, pixels, bpp, number, timestamp_ms):
        f = rs.software_video_frame()
        f.pixels = pixels.tobytes()
        f.bpp, f.stride = bpp, self.width * bpp
        f.timestamp, f.domain, f.frame_number = timestamp_ms, self.domain, number
        f.profile = profile.as_video_stream_profile()
        return f

    def inject(self, number, depth, bgr, timestamp_ms):
        """One depth (uint16 HxW) and colour (uint8 HxWx3 BGR) frame, both with this number and time stamp."""
        self.depth_sensor.on_video_frame(self._frame(self.depth_profile, depth, 2, number, timestamp_ms))
        self.color_sensor.on_video_frame(self._frame(self.color_profile, bgr, 3, number, timestamp_ms))

    def close(self):
        """Stops the sensors; with `record`, the file is complete afterwards."""
        for s in (self.depth_sensor, self.color_sensor):
            s.stop()
            s.close()
        self.recorder = None


def wall_scene(number, width=848, height=480):
    """(depth, bgr) of frame `number`: a wall at 0.9 m, a nearer square at 0.6 m, no depth on the right;
    a red patch that moves 2 px a frame (its corner pixels, which the segmentation's opening removes,
    off a stride-5 grid: rows 102 and 217)."""
    depth = np.full((height, width), 900, np.uint16)
    depth[150:300, 100:250] = 600
    depth[:, width - 88:] = 0
    bgr = np.zeros((height, width, 3), np.uint8)
    bgr[:, :, 1] = 140
    bgr[102:218, 300 + 2 * number:420 + 2 * number] = (20, 20, 220)
    return depth, bgr


def record_wall(path, frames, fps=30, width=848, height=480, fx=611.0, fy=612.0, depth_scale=0.001):
    """`frames` frames of wall_scene written by the SDK's recorder to `path` (.db3), injected at the
    stream's rate (the SDK's matcher pairs by time stamp) and stamped with the host's clock."""
    camera = SoftwareCamera(width, height, fps, fx, fy, (width - 1) / 2.0, (height - 1) / 2.0, depth_scale,
                            record=path, domain=rs.timestamp_domain.global_time)
    start = time.monotonic()
    for n in range(frames):
        time.sleep(max(0.0, start + n / fps - time.monotonic()))
        depth, bgr = wall_scene(n, width, height)
        camera.inject(n, depth, bgr, time.time_ns() / 1e6)
        camera.syncer.try_wait_for_frames(0)
    camera.close()


def recorded_frames(path):
    """How many framesets a recording of the SDK's recorder (.db3: rosbag2's SQLite) holds: the fewer
    of its colour and its depth images. A playback may leave its first frame unpaired (the SDK's
    matcher starting), so a player of it gives this many framesets, or one fewer."""
    with sqlite3.connect(path) as db:
        counts = dict(db.execute("SELECT t.name, COUNT(*) FROM messages m JOIN topics t ON m.topic_id = t.id "
                                 "GROUP BY t.name").fetchall())
    color = sum(n for name, n in counts.items() if "/Color_0/image/data" in name)
    depth = sum(n for name, n in counts.items() if "/Depth_0/image/data" in name)
    return min(color, depth)
