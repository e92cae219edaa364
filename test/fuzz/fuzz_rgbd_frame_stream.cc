// The camera pipe's frame stream (lib/perception/rgbd_frame_stream.h): the
// input's bytes, handed over in short reads, read frame by frame; every
// frame read has images of its header's size, and a refusal is one line
// naming the stream.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "lib/common/check.h"
#include "lib/perception/rgbd_frame_stream.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  std::size_t at = 0;
  RgbdFrameStreamReader reader(
      [&](char* buffer, std::size_t n) {
        // Short reads of 1-64 KiB, their length set by the data itself.
        const std::size_t k = std::min({n, size - at, std::size_t{1} + (at * 2654435761u) % 65536});
        std::memcpy(buffer, data + at, k);
        at += k;
        return k;
      },
      "fuzz stream");
  try {
    while (const std::optional<StampedRgbdFrame> f = reader.Next()) {
      if (f->frame.bgr.size() != f->frame.depth.size() || f->frame.bgr.empty() ||
          !(f->frame.intrinsics.fx > 0) || !(f->frame.intrinsics.depth_scale > 0)) {
        std::abort();
      }
    }
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz stream: frame ", 0) != 0 || what.find('\n') != std::string::npos) {
      std::fprintf(stderr, "fuzz: the refusal is not one line naming the stream: %s\n", what.c_str());
      std::abort();
    }
  }
  return 0;
}
