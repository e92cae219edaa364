#include "sim/perception_faults.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "lib/common/check.h"

namespace unveil {
namespace {

// A depth edge: the left half at 0.5 m, the right half at 1 m.
cv::Mat Edge() {
  cv::Mat depth(20, 20, CV_32FC1, cv::Scalar(1.0f));
  depth(cv::Rect(0, 0, 10, 20)).setTo(0.5f);
  return depth;
}

// Flying pixels: with fraction 1 each pixel of the near side at the edge
// takes a depth between the two surfaces; nothing else changes (the far
// side's pixels have no farther neighbour, a jump under edge_jump is no
// edge); the draw is the frame's, repeatable.
TEST(PerceptionFaults, FlyingPixelsAtDepthEdges) {
  PerceptionFaults faults;
  faults.flying_fraction = 1.0;
  cv::Mat depth = Edge();
  AddFlyingPixels(faults, 3, &depth);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      const float z = depth.at<float>(r, c);
      if (c == 9) {
        EXPECT_GT(z, 0.5f) << r;
        EXPECT_LT(z, 1.0f) << r;
      } else {
        EXPECT_EQ(z, Edge().at<float>(r, c)) << r << "," << c;
      }
    }
  }
  cv::Mat again = Edge(), other = Edge();
  AddFlyingPixels(faults, 3, &again);
  AddFlyingPixels(faults, 4, &other);
  EXPECT_EQ(cv::norm(depth, again, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(depth, other, cv::NORM_INF), 0.0);
  faults.edge_jump = 0.6;  // more than the step
  cv::Mat no_edge = Edge();
  AddFlyingPixels(faults, 3, &no_edge);
  EXPECT_EQ(cv::norm(no_edge, Edge(), cv::NORM_INF), 0.0);
}

// Segmentation errors: missed OOI pixels at their rate; false blobs only
// on pixels with a return, as squares of false_blob_size.
TEST(PerceptionFaults, MissedAndFalseOoiPixels) {
  PerceptionFaults faults;
  faults.miss_fraction = 0.25;
  const cv::Mat depth(100, 100, CV_32FC1, cv::Scalar(0.7f));
  cv::Mat mask(100, 100, CV_8UC1, cv::Scalar(255));
  AddSegmentationErrors(faults, 1, depth, &mask);
  const int kept = cv::countNonZero(mask);
  EXPECT_GT(kept, 7000);  // 7500 expected; ±7σ
  EXPECT_LT(kept, 8000);

  faults.miss_fraction = 0.0;
  faults.false_blobs = 4.0;
  faults.false_blob_size = 3;
  int blobs_pixels = 0;
  for (std::uint64_t frame = 0; frame < 50; ++frame) {
    cv::Mat clean(100, 100, CV_8UC1, cv::Scalar(0));
    AddSegmentationErrors(faults, frame, depth, &clean);
    blobs_pixels += cv::countNonZero(clean);
    cv::Mat no_return(100, 100, CV_32FC1, cv::Scalar(0.0f));
    cv::Mat none(100, 100, CV_8UC1, cv::Scalar(0));
    AddSegmentationErrors(faults, frame, no_return, &none);
    EXPECT_EQ(cv::countNonZero(none), 0);
  }
  // About 4 blobs of 9 pixels a frame (fewer where they overlap or leave the image).
  EXPECT_GT(blobs_pixels, 50 * 4 * 9 / 2);
  EXPECT_LE(blobs_pixels, 50 * 4 * 9 * 2);
}

TEST(PerceptionFaults, Validation) {
  PerceptionFaults faults;
  EXPECT_FALSE(faults.any());
  faults.Validate();
  faults.miss_fraction = 1.5;
  EXPECT_THROW(faults.Validate(), InputError);
  faults = PerceptionFaults();
  faults.false_blob_size = 0;
  EXPECT_THROW(faults.Validate(), InputError);
  faults = PerceptionFaults();
  faults.flying_fraction = 0.5;
  EXPECT_TRUE(faults.any());
}

}  // namespace
}  // namespace unveil
