#pragma once
/// @file
/// Finds the object of interest by colour: the paper's stem is covered by a
/// red tube. HSV thresholds with the two hue bands red needs (OpenCV's hue is
/// 0..179 and wraps at 0/180), morphological opening then closing, and a
/// minimum blob area.

#include <string>

#include <opencv2/core/mat.hpp>

namespace unveil {

/// Every threshold of the segmentation (data/params/red_segmentation.yaml).
struct RedSegmentationParams {
  int hue_low_max{8};       ///< red band 1: hue in [0, hue_low_max]
  int hue_high_min{172};    ///< red band 2: hue in [hue_high_min, 179]
  int saturation_min{120};  ///< 0..255
  int value_min{50};        ///< 0..255
  int open_kernel{3};       ///< elliptical kernel size (px, odd); 1 = none
  int close_kernel{5};      ///< elliptical kernel size (px, odd); 1 = none
  int min_blob_area{30};    ///< connected components smaller than this (px) are dropped

  /// Throws InputError naming the first invalid field and its value.
  void Validate() const;
};

RedSegmentationParams LoadRedSegmentationParams(
    const std::string& path, const RedSegmentationParams& base = RedSegmentationParams());
void SaveRedSegmentationParams(const std::string& path, const RedSegmentationParams& params);

/// The OOI mask of an 8-bit BGR image: CV_8UC1, 255 on the OOI, 0 elsewhere.
/// Throws InputError unless `bgr` is a non-empty CV_8UC3 image. The colour
/// thresholds are applied through a 2^24-entry table built once per set of
/// thresholds (16 MB, ~0.1 s on first use, thread-safe).
cv::Mat SegmentRed(const cv::Mat& bgr, const RedSegmentationParams& params);

/// The plain colour thresholds alone (cvtColor to HSV, the two hue bands,
/// saturation and value minima), no morphology: the reference the table is
/// built from.
cv::Mat ThresholdRedHsv(const cv::Mat& bgr, const RedSegmentationParams& params);

}  // namespace unveil
