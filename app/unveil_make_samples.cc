/// unveil-make-samples DIR: writes the sample frames shipped in data/samples/
/// (a red tube partly behind a green leaf that moves aside over 3 frames):
///   DIR/frames/vine_00N_{color.png,depth.png,intrinsics.yaml}
///   DIR/pcd/vine_00N.pcd (labelled clouds of the same frames at stride 5;
///   frames 0 and 1 binary, frame 2 ASCII)
/// scripts/make_samples.sh regenerates data/samples; a test checks that the
/// shipped files are what this program writes.

#include <cstdio>
#include <filesystem>
#include <string>

#include "lib/common/check.h"
#include "lib/perception/pcd_file.h"
#include "lib/perception/rgbd_frame_file.h"
#include "lib/perception/segmentation.h"
#include "lib/perception/rgbd_to_cloud.h"
#include "sim/synthetic_frames.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: unveil-make-samples DIR\n");
    return 2;
  }
  try {
    const std::string dir = argv[1];
    std::filesystem::create_directories(dir + "/frames");
    std::filesystem::create_directories(dir + "/pcd");
    const double offsets[] = {0.0, 0.012, 0.03};
    for (int i = 0; i < 3; ++i) {
      unveil::SyntheticFrameSpec spec;
      spec.leaf_offset = offsets[i];
      const unveil::SyntheticFrame synthetic = unveil::RenderSyntheticFrame(spec);
      const std::string stem = "vine_00" + std::to_string(i);
      unveil::RgbdFrame frame{synthetic.bgr, synthetic.depth, spec.intrinsics};
      const std::string base = dir + "/frames/" + stem;
      unveil::SaveRgbdFrame({base + "_color.png", base + "_depth.png", base + "_intrinsics.yaml"},
                            frame);
      unveil::CloudOptions options;
      options.stride = 5;
      const cv::Mat mask = unveil::Segment(frame.bgr, unveil::SegmentationParams());
      const auto cloud = unveil::RgbdToCloud(frame.bgr, frame.depth, mask, frame.intrinsics, options);
      unveil::SaveLabelledPcd(dir + "/pcd/" + stem + ".pcd", *cloud,
                              i < 2 ? unveil::PcdFormat::kBinary : unveil::PcdFormat::kAscii);
    }
    std::printf("unveil-make-samples: wrote %s/frames and %s/pcd\n", dir.c_str(), dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unveil-make-samples: error: %s\n", e.what());
    return 1;
  }
}
