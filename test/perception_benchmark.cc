// Segmentation plus cloud conversion of a 1280x720 frame, on one core
// (cv::setNumThreads(1)). The baseline, measured in the same run, is one
// cv::cvtColor(BGR -> HSV) of the frame: the least any HSV segmentation does.
//   build/bin/unveil-perception-benchmark
// reports each case's time; compare them with BM_Baseline_CvtColorHsv.

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "lib/perception/segmentation.h"
#include "lib/perception/rgbd_to_cloud.h"
#include "sim/synthetic_frames.h"

namespace {

const unveil::SyntheticFrame& Frame() {
  static const unveil::SyntheticFrame frame = [] {
    cv::setNumThreads(1);
    unveil::SyntheticFrameSpec spec;
    spec.width = 1280;
    spec.height = 720;
    spec.intrinsics = unveil::CameraIntrinsics{910.0, 910.0, 640.0, 360.0, 0.001};
    spec.noise_sigma = 6.0;
    unveil::SyntheticFrame f = unveil::RenderSyntheticFrame(spec);
    // Build the colour table (once per thresholds, ~0.1 s) outside the timing.
    unveil::Segment(f.bgr, unveil::SegmentationParams());
    return f;
  }();
  return frame;
}

void BM_Baseline_CvtColorHsv(benchmark::State& state) {
  const auto& frame = Frame();
  cv::Mat hsv;
  for (auto _ : state) {
    cv::cvtColor(frame.bgr, hsv, cv::COLOR_BGR2HSV);
    benchmark::DoNotOptimize(hsv.data);
  }
}
BENCHMARK(BM_Baseline_CvtColorHsv)->Unit(benchmark::kMillisecond);

void BM_Segment(benchmark::State& state) {
  const auto& frame = Frame();
  const unveil::SegmentationParams params;
  for (auto _ : state) benchmark::DoNotOptimize(unveil::Segment(frame.bgr, params).data);
}
BENCHMARK(BM_Segment)->Unit(benchmark::kMillisecond);

void BM_RgbdToCloud(benchmark::State& state) {
  const auto& frame = Frame();
  unveil::CloudOptions options;
  options.stride = static_cast<int>(state.range(0));
  const unveil::CameraIntrinsics k{910.0, 910.0, 640.0, 360.0, 0.001};
  for (auto _ : state) {
    benchmark::DoNotOptimize(unveil::RgbdToCloud(frame.bgr, frame.depth, frame.ooi_mask, k, options));
  }
}
BENCHMARK(BM_RgbdToCloud)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond);

// The whole stage, as the replay and the servo run it.
void BM_SegmentAndConvert(benchmark::State& state) {
  const auto& frame = Frame();
  unveil::CloudOptions options;
  options.stride = static_cast<int>(state.range(0));
  const unveil::SegmentationParams params;
  const unveil::CameraIntrinsics k{910.0, 910.0, 640.0, 360.0, 0.001};
  for (auto _ : state) {
    const cv::Mat mask = unveil::Segment(frame.bgr, params);
    benchmark::DoNotOptimize(unveil::RgbdToCloud(frame.bgr, frame.depth, mask, k, options));
  }
}
BENCHMARK(BM_SegmentAndConvert)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
