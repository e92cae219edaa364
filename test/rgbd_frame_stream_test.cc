#include "lib/perception/rgbd_frame_stream.h"

#include <cstring>
#include <memory>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <unistd.h>

#include "lib/common/check.h"

namespace unveil {
namespace {

StampedRgbdFrame Frame(int w, int h, std::int64_t number) {
  StampedRgbdFrame f;
  f.frame.bgr.create(h, w, CV_8UC3);
  f.frame.depth.create(h, w, CV_16UC1);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      f.frame.bgr.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uchar>(r + number), static_cast<uchar>(c), 7);
      f.frame.depth.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(1000 * r + c + number);
    }
  }
  f.frame.intrinsics = CameraIntrinsics{421.5, 420.25, 424.0, 239.5, 0.001};
  f.utime = 1700000000123456 + number;
  f.number = number;
  return f;
}

// A reader over a string that gives at most `chunk` bytes a call (a pipe's
// short reads).
RgbdFrameStreamReader Over(const std::string* bytes, std::size_t chunk) {
  auto at = std::make_shared<std::size_t>(0);
  return RgbdFrameStreamReader(
      [bytes, chunk, at](char* buffer, std::size_t n) {
        const std::size_t k = std::min({n, chunk, bytes->size() - *at});
        std::memcpy(buffer, bytes->data() + *at, k);
        *at += k;
        return k;
      },
      "test stream");
}

void ExpectSame(const StampedRgbdFrame& a, const StampedRgbdFrame& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.number, b.number);
  EXPECT_EQ(a.frame.intrinsics.fx, b.frame.intrinsics.fx);
  EXPECT_EQ(a.frame.intrinsics.fy, b.frame.intrinsics.fy);
  EXPECT_EQ(a.frame.intrinsics.cx, b.frame.intrinsics.cx);
  EXPECT_EQ(a.frame.intrinsics.cy, b.frame.intrinsics.cy);
  EXPECT_EQ(a.frame.intrinsics.depth_scale, b.frame.intrinsics.depth_scale);
  ASSERT_EQ(a.frame.bgr.size(), b.frame.bgr.size());
  EXPECT_EQ(cv::norm(a.frame.bgr, b.frame.bgr, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.frame.depth, b.frame.depth, cv::NORM_INF), 0.0);
}

TEST(RgbdFrameStream, FramesReadBackAsWrittenThroughShortReads) {
  const StampedRgbdFrame a = Frame(16, 9, 1), b = Frame(5, 3, 2);
  const std::string bytes = EncodeRgbdFrame(a) + EncodeRgbdFrame(b);
  EXPECT_EQ(bytes.size(), 2 * kFrameStreamHeaderBytes + 16 * 9 * 5 + 5 * 3 * 5);
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{1} << 20}) {
    RgbdFrameStreamReader reader = Over(&bytes, chunk);
    const auto first = reader.Next(), second = reader.Next();
    ASSERT_TRUE(first && second) << "chunk " << chunk;
    ExpectSame(*first, a);
    ExpectSame(*second, b);
    EXPECT_FALSE(reader.Next().has_value());  // the end, between frames
    EXPECT_EQ(reader.frames_read(), 2);
  }
}

TEST(RgbdFrameStream, APipeCarriesThem) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string bytes = EncodeRgbdFrame(Frame(8, 6, 3));
  ASSERT_EQ(::write(fds[1], bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  ::close(fds[1]);
  RgbdFrameStreamReader reader = RgbdFrameStreamReader::FromDescriptor(fds[0], "pipe");
  const auto frame = reader.Next();
  ASSERT_TRUE(frame.has_value());
  ExpectSame(*frame, Frame(8, 6, 3));
  EXPECT_FALSE(reader.Next().has_value());
  ::close(fds[0]);
}

std::string ErrorOf(const std::string& bytes) {
  RgbdFrameStreamReader reader = Over(&bytes, 1 << 20);
  try {
    while (reader.Next()) {
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RgbdFrameStream, BadStreamsAreNamed) {
  const std::string good = EncodeRgbdFrame(Frame(4, 3, 0));
  const auto with = [&](std::size_t offset, const void* value, std::size_t n) {
    std::string s = good;
    std::memcpy(&s[offset], value, n);
    return s;
  };
  EXPECT_NE(ErrorOf(good + good.substr(0, 40)).find("test stream: frame 1: the stream ends inside its header (40 of 80 bytes)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(good.substr(0, 100)).find("frame 0: the stream ends inside its colour image (20 of 36 bytes)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(good.substr(0, good.size() - 1)).find("inside its depth image (23 of 24 bytes)"), std::string::npos);
  EXPECT_NE(ErrorOf(with(0, "UVRG", 4)).find("frame 0: not a frame (no UVRF at its start)"), std::string::npos);
  const std::uint32_t two = 2, zero = 0, huge = 9000;
  EXPECT_NE(ErrorOf(with(4, &two, 4)).find("version 2, this reader reads 1"), std::string::npos);
  EXPECT_NE(ErrorOf(with(24, &zero, 4)).find("width and height must be 1-8192, got 0 x 3"), std::string::npos);
  EXPECT_NE(ErrorOf(with(28, &huge, 4)).find("got 4 x 9000"), std::string::npos);
  const double nan = std::nan(""), negative = -1.0, big = 2.0;
  EXPECT_NE(ErrorOf(with(32, &nan, 8)).find("fx and fy must be finite and > 0, got nan"), std::string::npos);
  EXPECT_NE(ErrorOf(with(40, &negative, 8)).find("fx and fy must be finite and > 0"), std::string::npos);
  EXPECT_NE(ErrorOf(with(56, &nan, 8)).find("cx and cy must be finite"), std::string::npos);
  EXPECT_NE(ErrorOf(with(64, &big, 8)).find("depth_scale must be in (0, 1] m, got 2"), std::string::npos);
  EXPECT_EQ(ErrorOf(""), "(no error)");  // no frame at all: an empty stream
}

}  // namespace
}  // namespace unveil
