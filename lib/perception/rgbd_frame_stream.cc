#include "lib/perception/rgbd_frame_stream.h"

#include <cmath>
#include <cstring>

#include "lib/common/check.h"

namespace unveil {
namespace {

constexpr char kMagic[4] = {'U', 'V', 'R', 'F'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kMaxSide = 8192;

}  // namespace

bool RgbdFrameStreamReader::Fill(char* buffer, std::size_t n, bool may_end, const char* what) {
  const std::size_t have = source_.Fill(buffer, n);
  if (have == 0 && may_end) return false;
  UNVEIL_THROW_UNLESS(have == n, source_.name() << ": frame " << frames_ << ": the stream ends inside its " << what
                                                << " (" << have << " of " << n << " bytes)");
  return true;
}

std::optional<StampedRgbdFrame> RgbdFrameStreamReader::Next() {
  char header[kFrameStreamHeaderBytes];
  if (!Fill(header, sizeof(header), true, "header")) return std::nullopt;
  const std::string where = source_.name() + ": frame " + std::to_string(frames_);
  UNVEIL_THROW_UNLESS(std::memcmp(header, kMagic, 4) == 0, where << ": not a frame (no UVRF at its start)");
  const auto version = GetLittleEndian<std::uint32_t>(header, 4);
  UNVEIL_THROW_UNLESS(version == kVersion, where << ": version " << version << ", this reader reads " << kVersion);
  StampedRgbdFrame out;
  out.utime = GetLittleEndian<std::int64_t>(header, 8);
  out.number = GetLittleEndian<std::int64_t>(header, 16);
  const auto width = GetLittleEndian<std::uint32_t>(header, 24), height = GetLittleEndian<std::uint32_t>(header, 28);
  UNVEIL_THROW_UNLESS(width >= 1 && height >= 1 && width <= kMaxSide && height <= kMaxSide,
                      where << ": width and height must be 1-" << kMaxSide << ", got " << width << " x " << height);
  CameraIntrinsics& k = out.frame.intrinsics;
  k.fx = GetLittleEndian<double>(header, 32);
  k.fy = GetLittleEndian<double>(header, 40);
  k.cx = GetLittleEndian<double>(header, 48);
  k.cy = GetLittleEndian<double>(header, 56);
  k.depth_scale = GetLittleEndian<double>(header, 64);
  UNVEIL_THROW_UNLESS(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0.0 && k.fy > 0.0,
                      where << ": fx and fy must be finite and > 0, got " << k.fx << ", " << k.fy);
  UNVEIL_THROW_UNLESS(std::isfinite(k.cx) && std::isfinite(k.cy),
                      where << ": cx and cy must be finite, got " << k.cx << ", " << k.cy);
  UNVEIL_THROW_UNLESS(std::isfinite(k.depth_scale) && k.depth_scale > 0.0 && k.depth_scale <= 1.0,
                      where << ": depth_scale must be in (0, 1] m, got " << k.depth_scale);
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  out.frame.bgr.create(h, w, CV_8UC3);
  out.frame.depth.create(h, w, CV_16UC1);
  Fill(reinterpret_cast<char*>(out.frame.bgr.data), static_cast<std::size_t>(w) * h * 3, false, "colour image");
  Fill(reinterpret_cast<char*>(out.frame.depth.data), static_cast<std::size_t>(w) * h * 2, false, "depth image");
  ++frames_;
  return out;
}

std::string EncodeRgbdFrame(const StampedRgbdFrame& f) {
  static_assert(4 + 4 + 8 + 8 + 4 + 4 + 5 * 8 + 2 * 4 == kFrameStreamHeaderBytes, "the header's layout");
  const RgbdFrame& frame = f.frame;
  UNVEIL_THROW_UNLESS(frame.bgr.type() == CV_8UC3 && frame.depth.type() == CV_16UC1 &&
                          frame.bgr.size() == frame.depth.size() && frame.bgr.isContinuous() &&
                          frame.depth.isContinuous(),
                      "frame stream: expected continuous 8-bit BGR and 16-bit depth images of one size");
  std::string out;
  out.append(kMagic, 4);
  PutLittleEndian(&out, kVersion);
  PutLittleEndian(&out, f.utime);
  PutLittleEndian(&out, f.number);
  PutLittleEndian(&out, static_cast<std::uint32_t>(frame.bgr.cols));
  PutLittleEndian(&out, static_cast<std::uint32_t>(frame.bgr.rows));
  for (const double v : {frame.intrinsics.fx, frame.intrinsics.fy, frame.intrinsics.cx, frame.intrinsics.cy,
                         frame.intrinsics.depth_scale}) {
    PutLittleEndian(&out, v);
  }
  PutLittleEndian(&out, std::uint32_t{0});  // reserved[2]
  PutLittleEndian(&out, std::uint32_t{0});
  out.append(reinterpret_cast<const char*>(frame.bgr.data), frame.bgr.total() * 3);
  out.append(reinterpret_cast<const char*>(frame.depth.data), frame.depth.total() * 2);
  return out;
}

}  // namespace unveil
