// Segmentation parameter files (--segmentation), then used on an image.
#include <opencv2/core.hpp>

#include "lib/perception/segmentation.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  fuzz::ParseFile(fuzz::WriteInput("segmentation.yaml", data, size), [](const std::string& path) {
    const SegmentationParams params = LoadSegmentationParams(path);
    // What was accepted segments an image.
    cv::Mat bgr(24, 32, CV_8UC3, cv::Scalar(20, 20, 230));
    Segment(bgr, params);
  });
  return 0;
}
