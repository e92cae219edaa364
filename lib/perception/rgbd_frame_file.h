#pragma once
/// @file
/// Recorded RGB-D frames: a colour PNG, a 16-bit depth PNG and an intrinsics
/// YAML per frame. Every error is an InputError whose message names the file
/// and what is wrong, on one line. A PNG is checked chunk by chunk (lengths,
/// CRCs, the end chunk) before OpenCV decodes it, so that a cut or damaged
/// file is refused by us rather than reported by libpng on stderr; OpenCV's
/// own log is silenced through its logging API.

#include <string>

#include <opencv2/core/mat.hpp>

#include "lib/perception/intrinsics.h"

namespace unveil {

/// One recorded RGB-D frame, depth aligned to colour.
struct RgbdFrame {
  cv::Mat bgr;    ///< CV_8UC3
  cv::Mat depth;  ///< CV_16UC1, units of intrinsics.depth_scale
  CameraIntrinsics intrinsics;
};

/// The files of frame `stem` in a folder: stem_color.png, stem_depth.png and
/// stem_intrinsics.yaml (or, when absent, one intrinsics.yaml for the folder).
struct RgbdFramePaths {
  std::string color, depth, intrinsics;
};

/// Reads and checks a frame: both images must be images, the depth 16-bit
/// single-channel and the size of the colour image.
RgbdFrame LoadRgbdFrame(const RgbdFramePaths& paths);
/// Writes a frame (PNG, lossless; the depth as 16-bit).
void SaveRgbdFrame(const RgbdFramePaths& paths, const RgbdFrame& frame);

}  // namespace unveil
