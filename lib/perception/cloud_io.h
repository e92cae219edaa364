#pragma once
/// @file
/// Labelled clouds in PCD files (the format of PCL's own tools: pcl_viewer,
/// pcl_pcd2ply), and recorded RGB-D frames: a colour PNG, a 16-bit depth PNG
/// and an intrinsics YAML per frame.
///
/// Every error is an InputError whose message names the file and what is
/// wrong, on one line; PCL's and OpenCV's own console messages are silenced.

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "lib/perception/intrinsics.h"
#include "lib/perception/labelled_cloud.h"

namespace unveil {

enum class PcdFormat { kBinary, kAscii };

/// Reads a PCD with fields x y z, rgb or rgba, and label (binary, ASCII or
/// binary_compressed). Refuses a file that is missing, not a PCD, truncated
/// or corrupt, lacks one of those fields, or has a NaN/inf coordinate.
LabelledCloudPtr LoadLabelledPcd(const std::string& path);

/// Writes fields x y z rgba label.
void SaveLabelledPcd(const std::string& path, const LabelledCloud& cloud, PcdFormat format);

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

/// One input of a replay, in name order.
struct ReplayInput {
  std::string name;  ///< file stem, for the CSV's `file` column
  bool is_pcd{false};
  std::string pcd;      ///< when is_pcd
  RgbdFramePaths rgbd;  ///< otherwise
};

/// PATH is a .pcd file, or a folder of .pcd files or of RGB-D frames
/// (*_color.png with their *_depth.png), played in name order. Throws
/// InputError for a missing path, an empty folder or a folder holding both.
std::vector<ReplayInput> ListReplayInputs(const std::string& path);

}  // namespace unveil
