#include "lib/perception/rgbd_frame_file.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <vector>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include "lib/common/check.h"

namespace unveil {
namespace fs = std::filesystem;
namespace {

void SilenceOpenCv() {
  static std::once_flag once;
  std::call_once(once, []() { cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT); });
}

// CRC-32 of PNG chunks (ISO 3309, polynomial 0xEDB88320).
std::uint32_t Crc32(const unsigned char* data, std::size_t size, std::uint32_t crc = 0xFFFFFFFFu) {
  static const std::array<std::uint32_t, 256> table = []() {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return crc;
}

std::uint32_t BigEndian32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

// A PNG (by its signature) must be whole: every chunk inside the file with
// its CRC right, ending with IEND. libpng would otherwise print its own
// complaint on stderr before OpenCV gives up. (Swapping stderr around the
// decoder instead is unsafe while other threads print.) False: refuse it.
bool IsIntactOrNotPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() < 8 || !std::equal(kSignature, kSignature + 8, bytes.begin())) return true;
  std::size_t at = 8;
  while (at + 12 <= bytes.size()) {
    const std::uint32_t length = BigEndian32(&bytes[at]);
    if (length > bytes.size() - at - 12) return false;
    const unsigned char* type = &bytes[at + 4];
    const std::uint32_t crc = Crc32(type, 4 + static_cast<std::size_t>(length)) ^ 0xFFFFFFFFu;
    if (crc != BigEndian32(&bytes[at + 8 + length])) return false;
    if (std::equal(type, type + 4, "IEND")) return true;
    at += 12 + static_cast<std::size_t>(length);
  }
  return false;
}

std::string TypeName(const cv::Mat& image) {
  const int depth = image.depth();
  const char* bits = depth == CV_8U ? "8-bit" : depth == CV_16U ? "16-bit" : depth == CV_32F ? "32-bit float" : "other-depth";
  return std::string(bits) + " " + std::to_string(image.channels()) + "-channel";
}

cv::Mat ReadImage(const std::string& path, int flags) {
  UNVEIL_THROW_UNLESS(fs::is_regular_file(path), path << ": cannot open: no such file");
  UNVEIL_THROW_UNLESS(cv::haveImageReader(path), path << ": not an image (unknown format)");
  cv::Mat image;
  UNVEIL_THROW_UNLESS(IsIntactOrNotPng(path), path << ": not a readable image (truncated or corrupt)");
  try {
    image = cv::imread(path, flags);
  } catch (const cv::Exception&) {
    image.release();
  }
  UNVEIL_THROW_UNLESS(!image.empty(), path << ": not a readable image (truncated or corrupt)");
  return image;
}

}  // namespace

RgbdFrame LoadRgbdFrame(const RgbdFramePaths& paths) {
  SilenceOpenCv();
  RgbdFrame frame;
  frame.bgr = ReadImage(paths.color, cv::IMREAD_COLOR);
  frame.depth = ReadImage(paths.depth, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  UNVEIL_THROW_UNLESS(frame.depth.type() == CV_16UC1,
                      paths.depth << ": the depth image must be 16-bit single-channel, got "
                                  << TypeName(frame.depth));
  UNVEIL_THROW_UNLESS(frame.depth.size() == frame.bgr.size(),
                      paths.depth << ": the depth image is " << frame.depth.cols << "x"
                                  << frame.depth.rows << " but the colour image " << paths.color
                                  << " is " << frame.bgr.cols << "x" << frame.bgr.rows);
  frame.intrinsics = LoadIntrinsics(paths.intrinsics);
  const CameraIntrinsics& k = frame.intrinsics;
  UNVEIL_THROW_UNLESS(k.cx >= 0 && k.cx <= frame.bgr.cols && k.cy >= 0 && k.cy <= frame.bgr.rows,
                      paths.intrinsics << ": the principal point (" << k.cx << ", " << k.cy
                                       << ") is outside the " << frame.bgr.cols << "x" << frame.bgr.rows
                                       << " image");
  return frame;
}

void SaveRgbdFrame(const RgbdFramePaths& paths, const RgbdFrame& frame) {
  SilenceOpenCv();
  UNVEIL_THROW_UNLESS(frame.depth.type() == CV_16UC1, paths.depth << ": depth must be 16-bit");
  UNVEIL_THROW_UNLESS(cv::imwrite(paths.color, frame.bgr), paths.color << ": cannot write");
  UNVEIL_THROW_UNLESS(cv::imwrite(paths.depth, frame.depth), paths.depth << ": cannot write");
  SaveIntrinsics(paths.intrinsics, frame.intrinsics);
}

}  // namespace unveil
