#include "lib/perception/rgbd_frame_stream.h"

#include <cerrno>
#include <cmath>
#include <cstring>

#include <unistd.h>

#include "lib/common/check.h"

namespace unveil {
namespace {

constexpr char kMagic[4] = {'U', 'V', 'R', 'F'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kMaxSide = 8192;

// Little-endian fields at fixed offsets (the host is little-endian: x86-64,
// aarch64; checked once below).
template <typename T>
T Get(const char* header, std::size_t offset) {
  T value;
  std::memcpy(&value, header + offset, sizeof(T));
  return value;
}
template <typename T>
void Put(std::string* out, T value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

bool LittleEndian() {
  const std::uint16_t one = 1;
  char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

RgbdFrameStreamReader::RgbdFrameStreamReader(Read read, std::string name)
    : read_(std::move(read)), name_(std::move(name)) {
  UNVEIL_THROW_UNLESS(LittleEndian(), "the frame stream is little-endian; this host is not");
}

RgbdFrameStreamReader RgbdFrameStreamReader::FromDescriptor(int fd, std::string name) {
  const std::string who = name;
  return RgbdFrameStreamReader(
      [fd, who](char* buffer, std::size_t n) -> std::size_t {
        for (;;) {
          const ssize_t got = ::read(fd, buffer, n);
          if (got >= 0) return static_cast<std::size_t>(got);
          UNVEIL_THROW_UNLESS(errno == EINTR, who << ": read failed: " << std::strerror(errno));
        }
      },
      std::move(name));
}

bool RgbdFrameStreamReader::Fill(char* buffer, std::size_t n, bool may_end, const char* what) {
  std::size_t have = 0;
  while (have < n) {
    const std::size_t got = read_(buffer + have, n - have);
    if (got == 0) {
      if (have == 0 && may_end) return false;
      UNVEIL_THROW_UNLESS(false, name_ << ": frame " << frames_ << ": the stream ends inside its " << what << " ("
                                       << have << " of " << n << " bytes)");
    }
    have += got;
  }
  return true;
}

std::optional<StampedRgbdFrame> RgbdFrameStreamReader::Next() {
  char header[kFrameStreamHeaderBytes];
  if (!Fill(header, sizeof(header), true, "header")) return std::nullopt;
  const std::string where = name_ + ": frame " + std::to_string(frames_);
  UNVEIL_THROW_UNLESS(std::memcmp(header, kMagic, 4) == 0, where << ": not a frame (no UVRF at its start)");
  const auto version = Get<std::uint32_t>(header, 4);
  UNVEIL_THROW_UNLESS(version == kVersion, where << ": version " << version << ", this reader reads " << kVersion);
  StampedRgbdFrame out;
  out.utime = Get<std::int64_t>(header, 8);
  out.number = Get<std::int64_t>(header, 16);
  const auto width = Get<std::uint32_t>(header, 24), height = Get<std::uint32_t>(header, 28);
  UNVEIL_THROW_UNLESS(width >= 1 && height >= 1 && width <= kMaxSide && height <= kMaxSide,
                      where << ": width and height must be 1-" << kMaxSide << ", got " << width << " x " << height);
  CameraIntrinsics& k = out.frame.intrinsics;
  k.fx = Get<double>(header, 32);
  k.fy = Get<double>(header, 40);
  k.cx = Get<double>(header, 48);
  k.cy = Get<double>(header, 56);
  k.depth_scale = Get<double>(header, 64);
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
  Put(&out, kVersion);
  Put(&out, f.utime);
  Put(&out, f.number);
  Put(&out, static_cast<std::uint32_t>(frame.bgr.cols));
  Put(&out, static_cast<std::uint32_t>(frame.bgr.rows));
  for (const double v : {frame.intrinsics.fx, frame.intrinsics.fy, frame.intrinsics.cx, frame.intrinsics.cy,
                         frame.intrinsics.depth_scale}) {
    Put(&out, v);
  }
  Put(&out, std::uint32_t{0});  // reserved[2]
  Put(&out, std::uint32_t{0});
  out.append(reinterpret_cast<const char*>(frame.bgr.data), frame.bgr.total() * 3);
  out.append(reinterpret_cast<const char*>(frame.depth.data), frame.depth.total() * 2);
  return out;
}

}  // namespace unveil
