#include "lib/perception/rgbd_to_cloud.h"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "lib/common/check.h"

namespace unveil {
namespace {

CameraIntrinsics SmallCamera() { return CameraIntrinsics{2.0, 4.0, 1.5, 1.0, 0.001}; }

// A 4x3 frame, every pixel different, worked by hand:
// pixel (u, v) at depth z maps to (z (u − 1.5)/2, z (v − 1)/4, z).
TEST(RgbdToCloud, HandComputedPoints) {
  cv::Mat bgr(3, 4, CV_8UC3), depth(3, 4, CV_16UC1, cv::Scalar(0)), mask(3, 4, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(10 * u, 20 * v, 200);
  }
  depth.at<std::uint16_t>(2, 3) = 1500;  // (1.125, 0.375, 1.5), OOI
  depth.at<std::uint16_t>(0, 0) = 800;   // (−0.6, −0.2, 0.8), other
  depth.at<std::uint16_t>(1, 1) = 50;    // 5 cm: nearer than min_depth
  depth.at<std::uint16_t>(1, 2) = 5000;  // 5 m: beyond max_depth
  mask.at<std::uint8_t>(2, 3) = 255;
  mask.at<std::uint8_t>(1, 2) = 255;     // out of range: dropped whatever its label
  CloudStats stats;
  const auto cloud = RgbdToCloud(bgr, depth, mask, SmallCamera(), CloudOptions(), &stats);
  ASSERT_EQ(cloud->size(), 2u);
  EXPECT_EQ(stats.pixels, 12);
  EXPECT_EQ(stats.invalid_depth, 8);
  EXPECT_EQ(stats.out_of_range, 2);
  EXPECT_EQ(stats.points, 2);
  EXPECT_EQ(stats.ooi_points, 1);
  const pcl::PointXYZRGBL& a = (*cloud)[0];  // row-major order: (0, 0) first
  EXPECT_FLOAT_EQ(a.x, -0.6f);
  EXPECT_FLOAT_EQ(a.y, -0.2f);
  EXPECT_FLOAT_EQ(a.z, 0.8f);
  EXPECT_EQ(a.label, kLabelOther);
  EXPECT_EQ(a.b, 0); EXPECT_EQ(a.g, 0); EXPECT_EQ(a.r, 200);
  const pcl::PointXYZRGBL& b = (*cloud)[1];
  EXPECT_FLOAT_EQ(b.x, 1.125f);
  EXPECT_FLOAT_EQ(b.y, 0.375f);
  EXPECT_FLOAT_EQ(b.z, 1.5f);
  EXPECT_EQ(b.label, kLabelOoi);
  EXPECT_EQ(b.b, 30); EXPECT_EQ(b.g, 40); EXPECT_EQ(b.r, 200);

  const ClassifiedPoints split = SplitByLabel(*cloud);
  ASSERT_EQ(split.ooi_C.cols(), 1);
  ASSERT_EQ(split.obstacle_C.cols(), 1);
  EXPECT_NEAR(split.ooi_C(0, 0), 1.125, 1e-6);
  EXPECT_NEAR(split.obstacle_C(2, 0), 0.8, 1e-6);
  // Given the stats' count, the one pass gives the same; a wrong count is refused.
  const ClassifiedPoints counted = SplitByLabel(*cloud, stats.ooi_points);
  EXPECT_EQ(counted.ooi_C, split.ooi_C);
  EXPECT_EQ(counted.obstacle_C, split.obstacle_C);
  EXPECT_THROW(SplitByLabel(*cloud, 0), std::logic_error);
  EXPECT_THROW(SplitByLabel(*cloud, 2), std::logic_error);
  EXPECT_THROW(SplitByLabel(*cloud, 3), std::logic_error);
  EXPECT_THROW(SplitByLabel(*cloud, -1), std::logic_error);
}

// Float depth in metres: NaN, inf, 0 and negative are invalid.
TEST(RgbdToCloud, FloatDepthAndInvalidValues) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  cv::Mat bgr(1, 5, CV_8UC3, cv::Scalar(1, 2, 3));
  cv::Mat depth = (cv::Mat_<float>(1, 5) << nan, inf, 0.0f, -1.0f, 2.0f);
  CloudStats stats;
  const auto cloud = RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), CloudOptions(), &stats);
  EXPECT_EQ(stats.invalid_depth, 4);
  ASSERT_EQ(cloud->size(), 1u);
  EXPECT_FLOAT_EQ((*cloud)[0].x, 2.0f * (4 - 1.5f) / 2.0f);
  EXPECT_EQ((*cloud)[0].label, kLabelOther);  // no mask: everything is "other"
}

// Stride s keeps pixels (u, v) with u % s == 0 and v % s == 0.
TEST(RgbdToCloud, StrideKeepsEverySthPixel) {
  cv::Mat bgr(7, 11, CV_8UC3, cv::Scalar(0, 0, 0)), depth(7, 11, CV_16UC1, cv::Scalar(1000));
  CloudOptions options;
  options.stride = 5;
  CloudStats stats;
  const auto cloud = RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), options, &stats);
  EXPECT_EQ(stats.pixels, 3 * 2);  // u ∈ {0, 5, 10}, v ∈ {0, 5}
  ASSERT_EQ(cloud->size(), 6u);
  EXPECT_FLOAT_EQ((*cloud)[5].x, (10 - 1.5f) / 2.0f);
  EXPECT_FLOAT_EQ((*cloud)[5].y, (5 - 1.0f) / 4.0f);
}

// The voxel grid merges points of one voxel and keeps the majority label.
TEST(RgbdToCloud, VoxelGridMajorityLabel) {
  cv::Mat bgr(1, 3, CV_8UC3, cv::Scalar(0, 0, 255)), depth(1, 3, CV_16UC1, cv::Scalar(1000));
  cv::Mat mask = (cv::Mat_<std::uint8_t>(1, 3) << 255, 255, 0);
  CameraIntrinsics k{1000.0, 1000.0, -110.0, 0.0, 0.001};  // x = 110, 111, 112 mm
  CloudOptions options;
  options.voxel_leaf = 0.05;
  const auto cloud = RgbdToCloud(bgr, depth, mask, k, options);
  ASSERT_EQ(cloud->size(), 1u);
  EXPECT_EQ((*cloud)[0].label, kLabelOoi);
}

// The depth-edge filter: a step from 0.5 m to 1 m between columns 4 and 5
// drops both columns (and nothing when off, or when the step is under the
// ratio); a neighbour without a return is no edge.
TEST(RgbdToCloud, DepthEdgeFilterDropsBothSidesOfAnEdge) {
  cv::Mat bgr(6, 10, CV_8UC3, cv::Scalar(0, 0, 0)), depth(6, 10, CV_32FC1, cv::Scalar(1.0f));
  depth(cv::Rect(0, 0, 5, 6)).setTo(0.5f);
  depth.at<float>(0, 0) = 0.0f;  // a hole: its neighbours keep
  CloudOptions options;
  CloudStats stats;
  EXPECT_EQ(RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), options, &stats)->size(), 59u);
  EXPECT_EQ(stats.depth_edge, 0);
  options.cleaning.edge_ratio = 0.03;
  const auto cloud = RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), options, &stats);
  EXPECT_EQ(stats.depth_edge, 12);
  ASSERT_EQ(cloud->size(), 47u);
  for (const auto& p : cloud->points) EXPECT_TRUE(p.z == 0.5f ? p.x < (4 - 1.5) / 2.0 * 0.5 - 1e-6 : true);
  options.cleaning.edge_ratio = 0.99;  // a step of 100 % of 0.5 m, 50 % of 1 m: only the near side goes
  RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), options, &stats);
  EXPECT_EQ(stats.depth_edge, 6);
  options.cleaning.edge_ratio = 1.0;
  EXPECT_THROW(options.Validate(), InputError);
}

// A wire one pixel wide before a far background (a ridge: both neighbours
// of an axis farther) stays whole, and so does a wide object but its edge
// column, there a flying pixel pushed back 1 % (under the ratio); the
// background beside each goes.
TEST(RgbdToCloud, DepthEdgeFilterKeepsARidgeOnePixelWide) {
  cv::Mat bgr(6, 10, CV_8UC3, cv::Scalar(0, 0, 0)), depth(6, 10, CV_32FC1, cv::Scalar(1.0f));
  depth(cv::Rect(2, 0, 1, 6)).setTo(0.5f);    // the wire: column 2
  depth(cv::Rect(5, 0, 5, 6)).setTo(0.5f);    // a wide object: columns 5-9
  depth(cv::Rect(5, 0, 1, 6)).setTo(0.505f);  // its edge, flying
  CloudOptions options;
  options.cleaning.edge_ratio = 0.03;
  CloudStats stats;
  const auto cloud = RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), options, &stats);
  EXPECT_EQ(stats.depth_edge, 24);  // columns 1, 3, 4 and 5
  ASSERT_EQ(cloud->size(), 36u);
  int wire = 0, wide = 0;
  for (const auto& p : cloud->points) {
    EXPECT_NE(p.z, 0.505f);
    if (p.z == 0.5f) ++(p.x < 0.5 ? wire : wide);  // x = z (u - 1.5) / 2: 0.125 m in column 2
  }
  EXPECT_EQ(wire, 6);
  EXPECT_EQ(wide, 24);
}

// The speckle filter: a 2x2 island of returns 0.3 m in front of a plane
// (flying pixels left in a hole, say) is dropped at an area of 5, kept at 4;
// the plane, one region of close depths, stays whole; at the stride the
// island is one pixel and goes at an area of 2.
TEST(RgbdToCloud, SpeckleFilterDropsSmallRegions) {
  cv::Mat bgr(12, 12, CV_8UC3, cv::Scalar(0, 0, 0)), depth(12, 12, CV_32FC1, cv::Scalar(1.0f));
  depth(cv::Rect(4, 4, 2, 2)).setTo(0.7f);
  for (int r = 0; r < 12; ++r) {  // a slanted plane: steps of 1 mm
    for (int c = 0; c < 12; ++c) depth.at<float>(r, c) += 0.001f * static_cast<float>(c);
  }
  CloudOptions options;
  options.cleaning.speckle_max_area = 5;
  CloudStats stats;
  EXPECT_EQ(RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), options, &stats)->size(), 140u);
  EXPECT_EQ(stats.speckle, 4);
  options.cleaning.speckle_max_area = 4;
  EXPECT_EQ(RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), options, &stats)->size(), 144u);
  EXPECT_EQ(stats.speckle, 0);
  options.stride = 2;
  options.cleaning.speckle_max_area = 2;
  EXPECT_EQ(RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), options, &stats)->size(), 35u);
  EXPECT_EQ(stats.speckle, 1);
  options.cleaning.speckle_max_step = 0.0;
  EXPECT_THROW(options.Validate(), InputError);
}

TEST(RgbdToCloud, SizeMismatchIsAnError) {
  cv::Mat bgr(360, 640, CV_8UC3), depth(180, 320, CV_16UC1);
  try {
    RgbdToCloud(bgr, depth, cv::Mat(), SmallCamera(), CloudOptions());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "the depth image is 320x180 but the colour image is 640x360");
  }
  CloudOptions bad;
  bad.stride = 0;
  EXPECT_THROW(RgbdToCloud(bgr, cv::Mat(360, 640, CV_16UC1), cv::Mat(), SmallCamera(), bad),
               InputError);
}

}  // namespace
}  // namespace unveil
