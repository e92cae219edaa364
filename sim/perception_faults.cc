#include "sim/perception_faults.h"

#include <cmath>

#include <opencv2/core.hpp>

#include "lib/common/check.h"

namespace unveil {
namespace {

// The frame's generator: one stream per (seed, frame, purpose).
cv::RNG FrameRng(const PerceptionFaults& faults, std::uint64_t frame, std::uint64_t purpose) {
  return cv::RNG(faults.seed * 1000003ULL + frame * 8ULL + purpose);
}

// A Poisson draw of mean `mean` (Knuth's product of uniforms; means here are small).
int Poisson(cv::RNG* rng, double mean) {
  const double limit = std::exp(-mean);
  int k = 0;
  for (double product = rng->uniform(0.0, 1.0); product > limit; product *= rng->uniform(0.0, 1.0)) ++k;
  return k;
}

}  // namespace

void PerceptionFaults::Validate() const {
  auto fraction = [](const char* name, double value) {
    UNVEIL_THROW_UNLESS(value >= 0.0 && value <= 1.0, name << " must be in [0, 1], got " << value);
  };
  fraction("flying_fraction", flying_fraction);
  fraction("miss_fraction", miss_fraction);
  UNVEIL_THROW_UNLESS(std::isfinite(edge_jump) && edge_jump > 0.0, "edge_jump must be > 0 m, got " << edge_jump);
  UNVEIL_THROW_UNLESS(false_blobs >= 0.0 && false_blobs <= 100.0,
                      "false_blobs must be in [0, 100] per frame, got " << false_blobs);
  UNVEIL_THROW_UNLESS(false_blob_size >= 1 && false_blob_size <= 64,
                      "false_blob_size must be in [1, 64] pixels, got " << false_blob_size);
  UNVEIL_THROW_UNLESS(std::isfinite(shadow_baseline) && shadow_baseline >= 0.0 && shadow_baseline <= 1.0,
                      "shadow_baseline must be in [0, 1] m, got " << shadow_baseline);
  UNVEIL_THROW_UNLESS(hole_blobs >= 0.0 && hole_blobs <= 100.0,
                      "hole_blobs must be in [0, 100] per frame, got " << hole_blobs);
  UNVEIL_THROW_UNLESS(hole_blob_size >= 1 && hole_blob_size <= 64,
                      "hole_blob_size must be in [1, 64] pixels, got " << hole_blob_size);
}

PerceptionFaults PerceptionFaults::D435Depth(std::uint64_t seed) {
  PerceptionFaults f;
  f.flying_fraction = 0.5;
  f.edge_jump = 0.02;
  f.shadow_baseline = 0.05;
  f.hole_blobs = 2.0;
  f.hole_blob_size = 3;
  f.seed = seed;
  return f;
}

void AddDepthHoles(const PerceptionFaults& faults, std::uint64_t frame, double fx, cv::Mat* depth) {
  CV_Assert(depth->type() == CV_32FC1);
  if (faults.shadow_baseline > 0.0) {
    // Per row, from each pixel leftwards: the farther pixels within the
    // near pixel's shadow lose their return. Judged on the depth as it was.
    const cv::Mat original = depth->clone();
    const double fb = fx * faults.shadow_baseline;
    for (int r = 0; r < original.rows; ++r) {
      const float* z = original.ptr<float>(r);
      float* out = depth->ptr<float>(r);
      for (int c = 1; c < original.cols; ++c) {
        const float near = z[c];
        if (near <= 0.0f || !(z[c - 1] > near + faults.edge_jump)) continue;  // a near object's left edge
        for (int k = c - 1; k >= 0; --k) {
          if (!(z[k] > near + faults.edge_jump)) break;  // back on something as near
          const double band = fb * (1.0 / near - 1.0 / z[k]);
          if (c - k > band) break;
          out[k] = 0.0f;
        }
      }
    }
  }
  if (faults.hole_blobs > 0.0) {
    cv::RNG rng = FrameRng(faults, frame, 4);
    const int blobs = Poisson(&rng, faults.hole_blobs), size = faults.hole_blob_size;
    for (int b = 0; b < blobs; ++b) {
      const int r0 = rng.uniform(0, depth->rows), c0 = rng.uniform(0, depth->cols);
      (*depth)(cv::Rect(c0, r0, std::min(size, depth->cols - c0), std::min(size, depth->rows - r0))).setTo(0.0f);
    }
  }
}

void AddFlyingPixels(const PerceptionFaults& faults, std::uint64_t frame, cv::Mat* depth) {
  if (faults.flying_fraction <= 0.0) return;
  CV_Assert(depth->type() == CV_32FC1);
  cv::RNG rng = FrameRng(faults, frame, 1);
  const cv::Mat original = depth->clone();  // every pixel judged on the rendered depth
  const int rows = original.rows, cols = original.cols;
  const int dr[4] = {-1, 1, 0, 0}, dc[4] = {0, 0, -1, 1};
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const float z = original.at<float>(r, c);
      if (z <= 0.0f) continue;
      float farthest = z;  // the neighbour across the largest jump behind this pixel
      for (int k = 0; k < 4; ++k) {
        const int rr = r + dr[k], cc = c + dc[k];
        if (rr < 0 || rr >= rows || cc < 0 || cc >= cols) continue;
        const float n = original.at<float>(rr, cc);
        if (n > farthest) farthest = n;
      }
      if (farthest - z <= faults.edge_jump) continue;
      if (rng.uniform(0.0, 1.0) >= faults.flying_fraction) continue;
      depth->at<float>(r, c) = static_cast<float>(z + rng.uniform(0.0, 1.0) * (farthest - z));
    }
  }
}

void AddSegmentationErrors(const PerceptionFaults& faults, std::uint64_t frame, const cv::Mat& depth,
                           cv::Mat* mask) {
  CV_Assert(mask->type() == CV_8UC1 && depth.type() == CV_32FC1 && depth.size() == mask->size());
  if (faults.miss_fraction > 0.0) {
    cv::RNG rng = FrameRng(faults, frame, 2);
    for (int r = 0; r < mask->rows; ++r) {
      std::uint8_t* row = mask->ptr<std::uint8_t>(r);
      for (int c = 0; c < mask->cols; ++c) {
        if (row[c] != 0 && rng.uniform(0.0, 1.0) < faults.miss_fraction) row[c] = 0;
      }
    }
  }
  if (faults.false_blobs > 0.0) {
    cv::RNG rng = FrameRng(faults, frame, 3);
    const int blobs = Poisson(&rng, faults.false_blobs);
    const int size = faults.false_blob_size;
    for (int b = 0; b < blobs; ++b) {
      const int r0 = rng.uniform(0, mask->rows), c0 = rng.uniform(0, mask->cols);
      for (int r = r0; r < std::min(mask->rows, r0 + size); ++r) {
        for (int c = c0; c < std::min(mask->cols, c0 + size); ++c) {
          if (depth.at<float>(r, c) > 0.0f) mask->at<std::uint8_t>(r, c) = 255;
        }
      }
    }
  }
}

}  // namespace unveil
