#pragma once
/// @file
/// The labelled cloud of the perception stage: a pcl::PointCloud of
/// pcl::PointXYZRGBL in the camera frame, label 1 = OOI, 0 = other.
///
/// PCL's headers are slow to compile (~13 s a translation unit), so this
/// header only forward-declares the types: code that touches points includes
/// <pcl/point_types.h> and <pcl/point_cloud.h> itself, and PCL stays inside
/// lib/perception/*.cc and the tests that need it.

#include <cstdint>
#include <memory>

#include "lib/controller/types.h"

namespace pcl {
struct PointXYZRGBL;
template <typename PointT>
class PointCloud;
}  // namespace pcl

namespace unveil {

using LabelledCloud = pcl::PointCloud<pcl::PointXYZRGBL>;
using LabelledCloudPtr = std::shared_ptr<LabelledCloud>;

inline constexpr std::uint32_t kLabelOther = 0;
inline constexpr std::uint32_t kLabelOoi = 1;

/// The two point sets the servo task takes (camera frame, one per column):
/// points labelled kLabelOoi, and every other point.
struct ClassifiedPoints {
  Points3 ooi_C;
  Points3 obstacle_C;
};
ClassifiedPoints SplitByLabel(const LabelledCloud& cloud);
/// The same in one pass, for a cloud known to hold `n_ooi` OOI points (as
/// RgbdToCloud's CloudStats::ooi_points counts them); throws
/// std::logic_error if it does not.
ClassifiedPoints SplitByLabel(const LabelledCloud& cloud, long n_ooi);

}  // namespace unveil
