// RGB-D frame files: a colour PNG, a 16-bit depth PNG and an intrinsics YAML,
// the three parts of the input (fuzz_input.h's separator), read as
// unveil-replay reads a recorded frame and turned into a labelled cloud.
#include "lib/perception/segmentation.h"
#include "lib/perception/rgbd_frame_file.h"
#include "lib/perception/rgbd_to_cloud.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  const std::vector<std::string> parts = fuzz::SplitInput(data, size, 3);
  RgbdFramePaths paths;
  const char* names[3] = {"color.png", "depth.png", "intrinsics.yaml"};
  std::string* files[3] = {&paths.color, &paths.depth, &paths.intrinsics};
  for (int i = 0; i < 3; ++i) {
    *files[i] = fuzz::WriteInput(names[i], reinterpret_cast<const std::uint8_t*>(parts[i].data()), parts[i].size());
  }
  try {
    const RgbdFrame frame = LoadRgbdFrame(paths);
    const cv::Mat mask = Segment(frame.bgr, SegmentationParams());
    CloudOptions options;
    options.cleaning.edge_ratio = 0.03;
    options.cleaning.speckle_max_area = 4;
    RgbdToCloud(frame.bgr, frame.depth, mask, frame.intrinsics, options);
  } catch (const InputError& e) {
    // The refusal names one of the three files.
    const std::string what = e.what();
    bool named = false;
    for (const std::string* file : files) named = named || what.find(*file) != std::string::npos;
    if (!named || what.find('\n') != std::string::npos) {
      std::fprintf(stderr, "fuzz: the refusal is not one line naming a file: %s\n", what.c_str());
      std::abort();
    }
  }
  return 0;
}
