#pragma once
/// @file
/// Fitting the segmentation's colour model to labelled images
/// (unveil-fit-segmentation), and scoring a segmentation against them.
///
/// A label mask is 8-bit, the image's size: 255 = the object, 0 = not the
/// object, any other value = ignored (scripts/box_masks.py writes them from
/// box annotations). Both models are fitted by the same criterion on the
/// labelled pixels, the F-beta score of the colour rule alone (no
/// morphology), F_β = (1 + β²)·TP / ((1 + β²)·TP + β²·FN + FP): β < 1
/// weighs precision above recall, which suits a servo that needs some of the
/// object's pixels and no false ones.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "lib/perception/segmentation.h"

namespace unveil {

/// A colour image and its label mask.
struct LabelledImage {
  std::string name;  ///< for reports (the image's path)
  cv::Mat bgr;       ///< CV_8UC3
  cv::Mat mask;      ///< CV_8UC1, same size
};

/// Reads an image and its mask; throws InputError naming the file for an
/// unreadable image, a mask that is not 8-bit single-channel, a size
/// mismatch, or a mask with no object or no non-object pixel.
LabelledImage LoadLabelledImage(const std::string& image_path, const std::string& mask_path);

/// Pixel counts of a labelling (non-zero = labelled) against a mask.
struct SegmentationScore {
  std::int64_t true_positive{0};   ///< labelled, mask 255
  std::int64_t false_positive{0};  ///< labelled, mask 0
  std::int64_t false_negative{0};  ///< not labelled, mask 255
  std::int64_t labelled{0};        ///< all labelled pixels, ignored ones too
  double Precision() const;        ///< TP / (TP + FP); NaN when nothing counted is labelled
  double Recall() const;           ///< TP / (TP + FN)
  double FBeta(double beta) const;
  SegmentationScore& operator+=(const SegmentationScore& o);
};
SegmentationScore ScoreSegmentation(const cv::Mat& labels, const cv::Mat& mask);

struct SegmentationFitOptions {
  std::string model{"hsv"};   ///< "hsv" or "gmm"
  double beta{0.5};           ///< the F-beta criterion's β, > 0
  int object_components{4};   ///< gmm: components of the object's mixture
  int other_components{8};    ///< gmm: of everything else's
  std::uint64_t seed{1};      ///< gmm: EM's initialisation (k-means++)
  void Validate() const;
};

/// What a fit found, for the report.
struct SegmentationFitReport {
  double objective{0.0};       ///< F_β of the colour rule on all the labelled pixels
  std::int64_t object_pixels{0}, other_pixels{0};
};

/// Fits the colour model of `options.model` to `images`; the result keeps
/// `base`'s morphology (open, close, blob area). hsv: the two hue bands and
/// the saturation and value ranges, by coordinate descent from 25 starts (the base and 24 others) on
/// exact pixel counts (a summed-volume table over hue x saturation x value).
/// gmm: EM on every labelled pixel of each class (as the 64^3 colour cells,
/// weighted by count; k-means++ initialisation from the seed), the identity
/// (Lab units²: a cell's own spread) added to each covariance, then
/// log_ratio_min by an exhaustive sweep over the cells. Deterministic for a given input and options. Throws InputError on
/// invalid options or images.
SegmentationParams FitSegmentation(const std::vector<LabelledImage>& images, const SegmentationFitOptions& options,
                                   const SegmentationParams& base, SegmentationFitReport* report = nullptr);

/// The image with the segmentation drawn on it, for a person: the mask's
/// object outlined in yellow, labelled pixels on the object tinted green,
/// false positives (labelled, mask 0) magenta, misses (mask 255, not
/// labelled) cyan; ignored pixels keep their colour unless labelled (then
/// tinted grey-green).
cv::Mat SegmentationOverlay(const cv::Mat& bgr, const cv::Mat& mask, const cv::Mat& labels);

}  // namespace unveil
