#pragma once
/// @file
/// An aligned RGB-D frame and its OOI mask to a labelled cloud in the camera
/// frame: p_C = z·[(u − cx)/fx, (v − cy)/fy, 1] for pixel (u, v) at depth z.

#include <opencv2/core/mat.hpp>

#include "lib/perception/depth_cleaning.h"
#include "lib/perception/intrinsics.h"
#include "lib/perception/labelled_cloud.h"

namespace unveil {

/// The paper's cloud: every 5th pixel of the image in u and v.
inline constexpr int kPaperStride = 5;

struct CloudOptions {
  double min_depth{0.1};  ///< m; nearer pixels are dropped
  double max_depth{3.0};  ///< m; farther pixels are dropped
  int stride{1};          ///< keep every stride-th pixel in u and v (the paper: 5)
  double voxel_leaf{0.0}; ///< m; > 0: voxel-grid down-sampling (label by majority)
  /// The depth-cleaning stage (lib/perception/depth_cleaning.h), before the
  /// points are made; off by default.
  DepthCleaning cleaning;
  void Validate() const;
};

/// What the conversion dropped.
struct CloudStats {
  int pixels{0};          ///< pixels visited (after the stride)
  int invalid_depth{0};   ///< depth 0, NaN or infinite
  int out_of_range{0};    ///< outside [min_depth, max_depth]
  int depth_edge{0};      ///< dropped by the cleaning's range test
  int speckle{0};         ///< dropped by the cleaning's speckle filter
  int points{0};          ///< points in the output cloud
  int ooi_points{0};      ///< of which labelled OOI
};

/// `bgr` is CV_8UC3; `depth` is CV_16UC1 (units of intrinsics.depth_scale)
/// or CV_32FC1 (metres), the same size; `mask` is CV_8UC1 of that size
/// (non-zero = OOI) or empty (everything "other"). Throws InputError on a
/// type or size mismatch, naming both sizes.
LabelledCloudPtr RgbdToCloud(const cv::Mat& bgr, const cv::Mat& depth, const cv::Mat& mask,
                             const CameraIntrinsics& intrinsics, const CloudOptions& options,
                             CloudStats* stats = nullptr);

}  // namespace unveil
