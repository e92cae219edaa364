#pragma once
/// @file
/// Synthetic RGB-D frames with a known OOI mask, drawn directly with OpenCV:
/// a red tube (the paper's red-covered stalk) partly behind a green leaf, in
/// front of a vine cane (brown wood), purple grapes and a background. Used
/// for the shipped samples (data/samples/) and the perception tests, until
/// the Bullet ray-cast camera renders real scenes.

#include <opencv2/core/mat.hpp>

#include "lib/perception/intrinsics.h"

namespace unveil {

struct SyntheticFrameSpec {
  int width{640};
  int height{360};
  CameraIntrinsics intrinsics{455.0, 455.0, 320.0, 180.0, 0.001};
  double leaf_offset{0.0};  ///< m, leaf centre shift along camera x (uncovers the tube)
  double brightness{1.0};   ///< scales every colour (dimmed < 1 < brightened)
  double noise_sigma{0.0};  ///< colour noise (8-bit levels), seeded
  int red_hue{0};           ///< tube hue in OpenCV units: 0..8 or 172..179
  unsigned seed{1};
};

struct SyntheticFrame {
  cv::Mat bgr;        ///< CV_8UC3
  cv::Mat depth;      ///< CV_16UC1, millimetres; 0 = no return
  cv::Mat ooi_mask;   ///< CV_8UC1, 255 where the tube is visible
  cv::Mat distractor_mask;  ///< CV_8UC1, 255 on brown wood and purple grapes
};

SyntheticFrame RenderSyntheticFrame(const SyntheticFrameSpec& spec);

}  // namespace unveil
