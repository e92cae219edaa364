#pragma once
/// @file
/// The imperfections of a real RGB-D camera and of a real segmentation that
/// the simulator adds to its renders (its own depth noise, σ growing with
/// z², is RaycastCameraParams::depth_noise): flying pixels at depth edges,
/// holes (the stereo shadow beside near objects, and dropouts), OOI pixels
/// the segmentation misses and false OOI blobs. All off by default; the
/// `vine-noisy` protocol turns on the flying pixels and the segmentation's
/// errors, `--depth-artefacts d435` (unveil-experiment) every depth one. Each frame's faults are drawn from (seed, frame number), so a
/// run is repeatable.

#include <cstdint>

#include <opencv2/core/mat.hpp>

namespace unveil {

struct PerceptionFaults {
  /// Flying pixels: a pixel with a return whose 4-neighbour lies more than
  /// edge_jump farther takes, with probability flying_fraction, a depth
  /// drawn uniformly between its own and that neighbour's (the mixed return
  /// of a stereo or time-of-flight camera at a depth edge). A pixel whose
  /// neighbour has no return is left alone.
  double flying_fraction{0.0};
  double edge_jump{0.02};  ///< m
  /// Missed OOI pixels: each pixel the segmentation labelled OOI loses its
  /// label with probability miss_fraction.
  double miss_fraction{0.0};
  /// False OOI pixels: per frame, a Poisson number of mean false_blobs of
  /// squares of false_blob_size pixels (of the rendered image) labelled OOI
  /// at random pixels with a return (a red-brown leaf, a specular glint).
  double false_blobs{0.0};
  int false_blob_size{2};
  /// The stereo shadow (a hole, 0): a D4xx measures depth from its left
  /// imager, so the background just left of a near object, hidden from the
  /// right imager, has no depth: a band fx·B·(1/z_near − 1/z_far) pixels
  /// wide (disparity of the near minus the far surface) for baseline B =
  /// shadow_baseline (m; the D435's is 0.05). 0: off.
  double shadow_baseline{0.0};
  /// Dropouts: per frame a Poisson number of mean hole_blobs of squares of
  /// hole_blob_size pixels set to 0 (no texture, specular or dark surfaces).
  double hole_blobs{0.0};
  int hole_blob_size{3};
  std::uint64_t seed{1};

  /// A RealSense D435's depth: flying pixels on half of the edge pixels,
  /// its stereo shadow (for the rendered image's fx, given to
  /// AddDepthHoles()) and dropouts, a Poisson number of mean 2 per frame
  /// (with RaycastCameraParams::depth_noise = D435DepthNoise()).
  static PerceptionFaults D435Depth(std::uint64_t seed);
  /// σ/z² of a D435 at `fx`: Intel's RMS model, subpixel 0.1 over f·B.
  static double D435DepthNoise(double fx) { return 0.1 / (fx * 0.05); }

  bool any() const {
    return flying_fraction > 0.0 || miss_fraction > 0.0 || false_blobs > 0.0 || shadow_baseline > 0.0 ||
           hole_blobs > 0.0;
  }
  /// Throws InputError naming the first invalid field and its value.
  void Validate() const;
};

/// Flying pixels in `depth` (CV_32FC1, 0 = no return), in place.
void AddFlyingPixels(const PerceptionFaults& faults, std::uint64_t frame, cv::Mat* depth);

/// Holes in `depth` (CV_32FC1, 0 = no return), in place: the stereo shadow
/// for the image's focal length `fx` (px), then the dropouts.
void AddDepthHoles(const PerceptionFaults& faults, std::uint64_t frame, double fx, cv::Mat* depth);

/// Segmentation errors in `mask` (CV_8UC1, 255 = OOI), in place: missed
/// pixels, then false blobs on pixels of `depth` with a return.
void AddSegmentationErrors(const PerceptionFaults& faults, std::uint64_t frame, const cv::Mat& depth,
                           cv::Mat* mask);

}  // namespace unveil
