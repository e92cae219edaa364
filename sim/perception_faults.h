#pragma once
/// @file
/// The imperfections of a real RGB-D camera and of a real segmentation that
/// the `vine-noisy` protocol adds to the simulated camera (whose own depth
/// noise is RaycastCameraParams::depth_noise): flying pixels at depth edges,
/// OOI pixels the segmentation misses and false OOI blobs. All off by
/// default. Each frame's faults are drawn from (seed, frame number), so a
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
  std::uint64_t seed{1};

  bool any() const { return flying_fraction > 0.0 || miss_fraction > 0.0 || false_blobs > 0.0; }
  /// Throws InputError naming the first invalid field and its value.
  void Validate() const;
};

/// Flying pixels in `depth` (CV_32FC1, 0 = no return), in place.
void AddFlyingPixels(const PerceptionFaults& faults, std::uint64_t frame, cv::Mat* depth);

/// Segmentation errors in `mask` (CV_8UC1, 255 = OOI), in place: missed
/// pixels, then false blobs on pixels of `depth` with a return.
void AddSegmentationErrors(const PerceptionFaults& faults, std::uint64_t frame, const cv::Mat& depth,
                           cv::Mat* mask);

}  // namespace unveil
