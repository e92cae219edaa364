#pragma once
/// @file
/// Finds the object of interest by colour. Two colour models, chosen by the
/// file's `model` field, then the same clean-up:
///  - `hsv` (the default): HSV thresholds with the two hue bands red needs
///    (OpenCV's hue is 0..179 and wraps at 0/180), saturation and value
///    within [min, max]. The paper's stem is covered by a red tube; the
///    simulator's defaults are these.
///  - `gmm`: a colour classifier, two Gaussian mixtures learned from labelled
///    pixels (unveil-fit-segmentation): one of the object's colours, one of
///    everything else, in OpenCV's 8-bit CIE L*a*b*. A pixel is the object
///    when log p(colour | object) − log p(colour | other) ≥ log_ratio_min.
///    Lab, not HSV, because the object's own colour (red) is where HSV's hue
///    wraps, and hue is unstable at the low saturations of real fruit in
///    daylight (45-130 of 255 on the shared D435i images); Lab's a*, b* are
///    continuous there and separate lightness (shade, sun) from chroma, so
///    a mixture of full-covariance Gaussians fits the object's colours as a
///    few ellipsoids.
/// Then morphological opening, closing, and a minimum blob area.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "lib/perception/depth_cleaning.h"

namespace unveil {

/// One component of a Gaussian mixture over colour (Lab, 8-bit scale).
struct GaussianComponent {
  double weight{1.0};
  Eigen::Vector3d mean{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d covariance{Eigen::Matrix3d::Identity()};
};

/// The `gmm` model's parameters.
struct ColourGmm {
  std::vector<GaussianComponent> object;  ///< the object's colours
  std::vector<GaussianComponent> other;   ///< everything else's
  double log_ratio_min{0.0};              ///< the decision threshold (see the file comment)

  /// Throws InputError naming the first invalid component field: weights
  /// > 0, finite means, symmetric positive-definite covariances, at least
  /// one component of each.
  void Validate() const;
  /// log p(lab | object) − log p(lab | other), for a colour in OpenCV's
  /// 8-bit Lab (L*·255/100, a* + 128, b* + 128).
  double LogRatio(const Eigen::Vector3d& lab) const;
};

/// Every parameter of the segmentation (data/params/red_segmentation.yaml).
struct SegmentationParams {
  int hue_low_max{8};       ///< hsv: red band 1, hue in [0, hue_low_max]
  int hue_high_min{172};    ///< hsv: red band 2, hue in [hue_high_min, 179] (180: none)
  int saturation_min{120};  ///< hsv: 0..255
  int value_min{50};        ///< hsv: 0..255
  int open_kernel{3};       ///< elliptical kernel size (px, odd); 1 = none
  int close_kernel{5};      ///< elliptical kernel size (px, odd); 1 = none
  int min_blob_area{30};    ///< connected components smaller than this (px) are dropped
  int saturation_max{255};  ///< hsv: saturation_min..255 (painted posts and tape are more saturated than fruit)
  int value_max{255};       ///< hsv: value_min..255
  std::string model{"hsv"}; ///< "hsv" or "gmm"
  ColourGmm gmm;            ///< the `gmm` model (its own map in the file)

  /// The hsv model with these thresholds (saturation and value up to 255).
  static SegmentationParams Hsv(int hue_low_max, int hue_high_min, int saturation_min, int value_min,
                                int open_kernel, int close_kernel, int min_blob_area) {
    SegmentationParams p;
    p.hue_low_max = hue_low_max;
    p.hue_high_min = hue_high_min;
    p.saturation_min = saturation_min;
    p.value_min = value_min;
    p.open_kernel = open_kernel;
    p.close_kernel = close_kernel;
    p.min_blob_area = min_blob_area;
    return p;
  }
  /// Throws InputError naming the first invalid field and its value.
  void Validate() const;
};

/// Reads a perception file over `base`: the segmentation, and the depth
/// cleaning's fields (DepthCleaningFields()) into `cleaning` when given
/// (read over what it holds; without it they are checked and not kept). The
/// flat fields are those of the structs; `gmm` is a map:
///   model: gmm
///   gmm:
///     log_ratio_min: 1.5
///     object: [{weight: 0.6, mean: [L, a, b], covariance: [xx, xy, xz, yy, yz, zz]}, ...]
///     other: [...]
/// Throws InputError "PATH:LINE: FIELD ..." for anything invalid.
SegmentationParams LoadSegmentationParams(const std::string& path,
                                          const SegmentationParams& base = SegmentationParams(),
                                          DepthCleaning* cleaning = nullptr);
/// Writes what LoadSegmentationParams reads back exactly (`gmm` only for
/// that model; the cleaning's fields when given).
void SaveSegmentationParams(const std::string& path, const SegmentationParams& params,
                            const DepthCleaning* cleaning = nullptr);

/// The OOI mask of an 8-bit BGR image: CV_8UC1, 255 on the OOI, 0 elsewhere.
/// Throws InputError unless `bgr` is a non-empty CV_8UC3 image. The colour
/// model is applied through a 2^24-entry table (16 MB), built once per
/// colour model on first use (thread-safe).
cv::Mat Segment(const cv::Mat& bgr, const SegmentationParams& params);

/// The colour model alone, no morphology: the reference the table is built
/// from. hsv: cvtColor to HSV and the thresholds. gmm: each colour is taken
/// at the centre of its 4x4x4 cell of BGR (the mixture is smooth at that
/// scale; it keeps the table's build to 64^3 evaluations), then to Lab and
/// the log ratio.
cv::Mat ClassifyColours(const cv::Mat& bgr, const SegmentationParams& params);

/// The 4x4x4 cells of 8-bit BGR the `gmm` model is evaluated on: 64^3 of
/// them, the cell of (b, g, r) is (b >> 2) << 12 | (g >> 2) << 6 | (r >> 2).
constexpr int kColourCells = 64 * 64 * 64;
inline int ColourCell(int b, int g, int r) { return (b >> 2) << 12 | (g >> 2) << 6 | (r >> 2); }
/// The Lab (8-bit scale) of each cell's centre, computed once.
const std::vector<Eigen::Vector3f>& ColourCellLab();
/// ColourGmm::LogRatio at each cell's centre.
std::vector<float> ColourCellLogRatios(const ColourGmm& gmm);

}  // namespace unveil
