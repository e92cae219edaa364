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

/// A small daylight orchard picture for fitting a segmentation (the shipped
/// data/samples/fruit): pale red fruit of low saturation (S 60-140, hue from
/// red to orange-red, shaded), among green leaves, brown wood and bright
/// sky, with the false positives real rows have: red-and-white striped posts
/// and red tape, both more saturated than the fruit. Drawn in HSV, then
/// seeded colour noise.
struct FruitImageSpec {
  int width{320};
  int height{240};
  int fruit{9};             ///< fruit discs
  double brightness{1.0};   ///< scales V
  double noise_sigma{4.0};  ///< 8-bit levels, per channel
  unsigned seed{1};
};

struct FruitImage {
  cv::Mat bgr;   ///< CV_8UC3
  cv::Mat mask;  ///< CV_8UC1: 255 visible fruit, 0 not fruit, 128 a one-pixel band at fruit edges (ignored)
};

FruitImage RenderFruitImage(const FruitImageSpec& spec);

}  // namespace unveil
