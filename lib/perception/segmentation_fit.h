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
  /// The F-beta criterion's β, > 0; the one default (unveil-fit-segmentation's
  /// --help prints it from here). 0.7: the held-out check of
  /// scripts/real_fruit_figures.sh (fit on one real orchard frame, score the
  /// other, both ways, β in {0.5, 0.7, 0.85, 1}): the largest β at which both
  /// models find every hand-boxed fruit of the held-out frames with a box
  /// precision (both ways pooled) within 0.02 of the model's best on the grid.
  /// At 0.5 the gmm missed a fruit and both labelled 30 to 40 % fewer of the
  /// fruit's pixels; at 0.85 and 1 hsv's precision fell to 0.712 and 0.705
  /// (0.758 at 0.5, 0.743 at 0.7).
  double beta{0.7};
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

/// One fold of a leave-one-image-out cross-validation: the segmentation
/// fitted on every image but `held_out`, scored on it.
struct CrossValidationFold {
  std::string held_out;      ///< the held-out image's name
  SegmentationScore score;   ///< the fold's segmentation (morphology included) on the held-out image
};

/// A leave-one-image-out cross-validation of a fit.
struct CrossValidation {
  std::vector<CrossValidationFold> folds;  ///< one per image, in the images' order
  SegmentationScore pooled;                ///< the folds' counts summed (precision and recall over every held-out pixel)
};

/// Leave-one-image-out: for each image, FitSegmentation() with `options`
/// and `base` on all the other images (the held-out one is not in the fit's
/// input), then Segment() and ScoreSegmentation() on the held-out image.
/// Costs one fit per image (each on n - 1 of them). Throws InputError for
/// fewer than two images, or as FitSegmentation() does.
CrossValidation CrossValidateSegmentation(const std::vector<LabelledImage>& images,
                                          const SegmentationFitOptions& options, const SegmentationParams& base);

/// The image with the segmentation drawn on it, for a person: the mask's
/// object outlined in yellow, labelled pixels on the object tinted green,
/// false positives (labelled, mask 0) magenta, misses (mask 255, not
/// labelled) cyan; ignored pixels keep their colour unless labelled (then
/// tinted grey-green).
cv::Mat SegmentationOverlay(const cv::Mat& bgr, const cv::Mat& mask, const cv::Mat& labels);

}  // namespace unveil
