#pragma once
/// @file
/// The inputs of a replay: a .pcd file, or a folder of .pcd files or of
/// RGB-D frames, in name order.

#include <string>
#include <vector>

#include "lib/perception/rgbd_frame_file.h"

namespace unveil {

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
