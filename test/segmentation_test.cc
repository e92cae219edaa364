#include "lib/perception/segmentation.h"

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "lib/common/check.h"
#include "sim/synthetic_frames.h"

namespace unveil {
namespace {

struct Score {
  double precision, recall;
  int distractor_hits;
};

Score Evaluate(const SyntheticFrameSpec& spec) {
  const SyntheticFrame frame = RenderSyntheticFrame(spec);
  const cv::Mat mask = Segment(frame.bgr, SegmentationParams());
  const int truth = cv::countNonZero(frame.ooi_mask);
  const int predicted = cv::countNonZero(mask);
  const int tp = cv::countNonZero(mask & frame.ooi_mask);
  const int distractor = cv::countNonZero(mask & frame.distractor_mask);
  return {predicted > 0 ? static_cast<double>(tp) / predicted : 0.0,
          truth > 0 ? static_cast<double>(tp) / truth : 0.0, distractor};
}

struct Case {
  const char* name;
  SyntheticFrameSpec spec;
  double min_precision, min_recall;
};

SyntheticFrameSpec Spec(int hue, double brightness, double noise) {
  SyntheticFrameSpec s;
  s.red_hue = hue;
  s.brightness = brightness;
  s.noise_sigma = noise;
  s.leaf_offset = 0.012;
  return s;
}

class RedSegmentation : public ::testing::TestWithParam<Case> {};

// Precision and recall against the known mask, printed and recorded (the
// XML report holds them), with bounds a regression would break. Brown wood
// and purple grapes are in every image and must never be taken.
TEST_P(RedSegmentation, PrecisionAndRecall) {
  const Case& c = GetParam();
  const Score s = Evaluate(c.spec);
  std::printf("[ %-22s ] precision %.4f recall %.4f distractor pixels %d\n", c.name, s.precision,
              s.recall, s.distractor_hits);
  RecordProperty("precision", std::to_string(s.precision));
  RecordProperty("recall", std::to_string(s.recall));
  EXPECT_GE(s.precision, c.min_precision);
  EXPECT_GE(s.recall, c.min_recall);
  EXPECT_EQ(s.distractor_hits, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Images, RedSegmentation,
    ::testing::Values(Case{"clean_hue0", Spec(0, 1.0, 0.0), 0.99, 0.97},
                      Case{"clean_hue4", Spec(4, 1.0, 0.0), 0.99, 0.97},
                      Case{"clean_hue175", Spec(175, 1.0, 0.0), 0.99, 0.97},
                      Case{"clean_hue179", Spec(179, 1.0, 0.0), 0.99, 0.97},
                      Case{"dimmed_x0.5", Spec(0, 0.5, 0.0), 0.99, 0.97},
                      Case{"brightened_x1.3", Spec(177, 1.3, 0.0), 0.99, 0.97},
                      Case{"noisy_sigma12", Spec(2, 1.0, 12.0), 0.97, 0.93},
                      Case{"dim_noisy", Spec(178, 0.6, 8.0), 0.97, 0.93}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string name = info.param.name;
      for (char& ch : name) {
        if (ch == '.') ch = '_';
      }
      return name;
    });

// Red-ish colours that are not the tube: brown wood (hue 10–20), purple and
// magenta grapes (hue 140–165), pale pink (low saturation), dark red in deep
// shadow (low value). None is taken.
TEST(RedSegmentationDistractors, NotTaken) {
  cv::Mat hsv(100, 800, CV_8UC3);
  const cv::Scalar colours[] = {{12, 150, 110}, {18, 200, 90},  {150, 170, 90}, {160, 200, 120},
                                {165, 150, 140}, {0, 60, 230},   {176, 220, 30}, {90, 30, 200}};
  for (int i = 0; i < 8; ++i) hsv.colRange(100 * i, 100 * (i + 1)).setTo(colours[i]);
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  EXPECT_EQ(cv::countNonZero(Segment(bgr, SegmentationParams())), 0);
}

// The colour table gives exactly the plain cvtColor + inRange thresholds, on
// random colours and for several sets of thresholds (morphology off).
TEST(RedSegmentationTable, MatchesThePlainThresholds) {
  cv::Mat bgr(240, 320, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  for (const SegmentationParams& base :
       {SegmentationParams(), SegmentationParams::Hsv(12, 165, 60, 30, 1, 1, 0),
        SegmentationParams::Hsv(0, 180, 200, 200, 1, 1, 0)}) {
    SegmentationParams p = base;
    p.open_kernel = p.close_kernel = 1;
    p.min_blob_area = 0;
    const cv::Mat plain = ClassifyColours(bgr, p);
    const cv::Mat table = Segment(bgr, p);
    EXPECT_EQ(cv::countNonZero(plain != table), 0) << p.hue_low_max << " " << p.hue_high_min;
    EXPECT_GT(cv::countNonZero(plain), 0);
  }
  // And at the edges of each threshold, one step inside and one outside
  // (hue 8 | 9, 171 | 172, saturation 119 | 120, value 49 | 50).
  cv::Mat hsv(1, 8, CV_8UC3);
  const cv::Vec3b edges[] = {{8, 200, 200}, {9, 200, 200}, {172, 200, 200}, {171, 200, 200},
                             {2, 120, 200}, {2, 119, 200}, {2, 200, 50},   {2, 200, 49}};
  for (int i = 0; i < 8; ++i) hsv.at<cv::Vec3b>(0, i) = edges[i];
  cv::Mat edge_bgr;
  cv::cvtColor(hsv, edge_bgr, cv::COLOR_HSV2BGR);
  SegmentationParams p;
  p.open_kernel = p.close_kernel = 1;
  p.min_blob_area = 0;
  const cv::Mat plain = ClassifyColours(edge_bgr, p), table = Segment(edge_bgr, p);
  EXPECT_EQ(cv::countNonZero(plain != table), 0);
  cv::Mat back;
  cv::cvtColor(edge_bgr, back, cv::COLOR_BGR2HSV);  // the round trip may move a value by one
  for (int i = 0; i < 8; ++i) {
    const cv::Vec3b v = back.at<cv::Vec3b>(0, i);
    const bool inside = (v[0] <= 8 || v[0] >= 172) && v[1] >= 120 && v[2] >= 50;
    EXPECT_EQ(table.at<std::uint8_t>(0, i) != 0, inside) << "hsv " << int(v[0]) << " " << int(v[1]) << " " << int(v[2]);
  }
}

// Specks below the blob area are dropped; a blob above it is kept whole.
TEST(RedSegmentationBlobs, MinimumArea) {
  cv::Mat bgr(120, 120, CV_8UC3, cv::Scalar(80, 90, 70));
  const cv::Scalar red(0, 0, 230);
  cv::rectangle(bgr, cv::Rect(10, 10, 4, 4), red, cv::FILLED);     // 16 px < 30
  cv::rectangle(bgr, cv::Rect(60, 60, 20, 20), red, cv::FILLED);   // 400 px
  const cv::Mat mask = Segment(bgr, SegmentationParams());
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(0, 0, 40, 40))), 0);
  EXPECT_GE(cv::countNonZero(mask(cv::Rect(60, 60, 20, 20))), 390);  // the opening rounds corners
}

// The perception file holds the depth cleaning's fields beside the
// segmentation's; they read back, and a bad one names its line.
TEST(SegmentationParamsTest, PerceptionFileHoldsTheDepthCleaning) {
  const std::string path = ::testing::TempDir() + "/perception_file_test_" + std::to_string(::getpid()) + ".yaml";
  DepthCleaning cleaning;
  cleaning.edge_ratio = 0.03;
  cleaning.speckle_max_area = 4;
  cleaning.speckle_max_step = 0.015;
  SaveSegmentationParams(path, SegmentationParams(), &cleaning);
  DepthCleaning read;
  const SegmentationParams params = LoadSegmentationParams(path, SegmentationParams(), &read);
  EXPECT_EQ(params.saturation_min, SegmentationParams().saturation_min);
  EXPECT_EQ(read.edge_ratio, 0.03);
  EXPECT_EQ(read.speckle_max_area, 4);
  EXPECT_EQ(read.speckle_max_step, 0.015);
  std::ofstream(path) << "saturation_min: 60\nspeckle_max_area: -2\n";
  try {
    LoadSegmentationParams(path, SegmentationParams(), &read);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), path + ":2: speckle_max_area must be in [0, 1e6] px, got -2");
  }
}

TEST(SegmentationParamsTest, ValidationNamesTheField) {
  SegmentationParams p;
  p.open_kernel = 4;
  try {
    p.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "open_kernel must be odd in [1, 31], got 4");
  }
  EXPECT_THROW(Segment(cv::Mat(10, 10, CV_8UC1), SegmentationParams()), InputError);
  const SegmentationParams shipped =
      LoadSegmentationParams(UNVEIL_DATA_DIR "/params/red_segmentation.yaml",
                                SegmentationParams::Hsv(0, 90, 0, 0, 1, 1, 0));
  const SegmentationParams defaults;
  EXPECT_EQ(shipped.hue_low_max, defaults.hue_low_max);
  EXPECT_EQ(shipped.hue_high_min, defaults.hue_high_min);
  EXPECT_EQ(shipped.saturation_min, defaults.saturation_min);
  EXPECT_EQ(shipped.value_min, defaults.value_min);
  EXPECT_EQ(shipped.open_kernel, defaults.open_kernel);
  EXPECT_EQ(shipped.close_kernel, defaults.close_kernel);
  EXPECT_EQ(shipped.min_blob_area, defaults.min_blob_area);
}

}  // namespace
}  // namespace unveil
