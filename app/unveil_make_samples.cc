/// unveil-make-samples DIR: writes the sample frames shipped in data/samples/
/// (a red tube partly behind a green leaf that moves aside over 3 frames):
///   DIR/frames/vine_00N_{color.png,depth.png,intrinsics.yaml}
///   DIR/pcd/vine_00N.pcd (labelled clouds of the same frames at stride 5;
///   frames 0 and 1 binary, frame 2 ASCII)
///   DIR/fruit/fruit_N_{color,mask}.png (two orchard pictures and their
///   masks, for unveil-fit-segmentation)
/// scripts/make_samples.sh regenerates data/samples; a test checks that the
/// shipped files are what this program writes.

#include <cstdio>
#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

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
    // Two orchard pictures for fitting a segmentation (unveil-fit-segmentation):
    // the second in other light and with other fruit.
    std::filesystem::create_directories(dir + "/fruit");
    for (int i = 0; i < 2; ++i) {
      unveil::FruitImageSpec spec;
      spec.seed = 11 + static_cast<unsigned>(i);
      spec.brightness = i == 0 ? 1.0 : 0.85;
      const unveil::FruitImage image = unveil::RenderFruitImage(spec);
      const std::string base = dir + "/fruit/fruit_" + std::to_string(i);
      UNVEIL_THROW_UNLESS(cv::imwrite(base + "_color.png", image.bgr) && cv::imwrite(base + "_mask.png", image.mask),
                          base << "_{color,mask}.png: cannot write");
    }
    std::printf("unveil-make-samples: wrote %s/frames, %s/pcd and %s/fruit\n", dir.c_str(), dir.c_str(), dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unveil-make-samples: error: %s\n", e.what());
    return 1;
  }
}
