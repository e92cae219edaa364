#pragma once
/// @file
/// RGB-D frames as a byte stream: how a camera process (scripts/, on the
/// RealSense SDK) hands its frames to unveil's perception through a pipe.
/// Each frame is a header of 80 bytes, little-endian,
///   char magic[4] "UVRF"; uint32 version (1);
///   int64 utime (µs: the colour exposure's time stamp); int64 frame (the camera's counter);
///   uint32 width, height (pixels, 1-8192 each);
///   float64 fx, fy, cx, cy (pixels), depth_scale (m per depth unit);
///   uint32 reserved[2] (0)
/// then the colour image (width·height·3 bytes, BGR, row by row) and the
/// depth image aligned to it (width·height 16-bit units of depth_scale, 0
/// where there is no return). A 848x480 frame is 2.0 MB.

#include <cstdint>
#include <optional>
#include <string>

#include "lib/common/byte_source.h"
#include "lib/perception/rgbd_frame_file.h"

namespace unveil {

inline constexpr std::size_t kFrameStreamHeaderBytes = 80;

struct StampedRgbdFrame {
  RgbdFrame frame;
  std::int64_t utime{0};
  std::int64_t number{0};
};

/// Reads frames from a source of bytes: read(buffer, n) returns how many it
/// gave (at most n), 0 at the end.
class RgbdFrameStreamReader {
 public:
  using Read = ByteSource::Read;
  /// `name` is the stream's name in every error ("camera pipe").
  RgbdFrameStreamReader(Read read, std::string name) : source_(std::move(read), std::move(name)) {}
  /// A reader of a file descriptor (a pipe), retrying on EINTR.
  static RgbdFrameStreamReader FromDescriptor(int fd, std::string name) {
    return RgbdFrameStreamReader(ByteSource::FromDescriptor(fd, std::move(name)));
  }
  /// The next frame, or nothing when the stream ends between frames;
  /// InputError "NAME: frame N: ..." for a bad header or a stream that ends
  /// inside a frame.
  std::optional<StampedRgbdFrame> Next();
  std::int64_t frames_read() const { return frames_; }

 private:
  explicit RgbdFrameStreamReader(ByteSource source) : source_(std::move(source)) {}
  // Fills n bytes; false when the stream ended before the first (if
  // `may_end`), InputError when it ended after it.
  bool Fill(char* buffer, std::size_t n, bool may_end, const char* what);
  ByteSource source_;
  std::int64_t frames_{0};
};

/// The bytes of one frame, as the stream holds them (the writer of tests and
/// tools; the camera scripts write the same from Python).
std::string EncodeRgbdFrame(const StampedRgbdFrame& frame);

}  // namespace unveil
