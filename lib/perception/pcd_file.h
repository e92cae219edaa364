#pragma once
/// @file
/// Labelled clouds in PCD files (the format of PCL's own tools: pcl_viewer,
/// pcl_pcd2ply). Every error is an InputError whose message names the file
/// and what is wrong, on one line; PCL's own console messages are silenced
/// through its verbosity API.

#include <string>

#include "lib/perception/labelled_cloud.h"

namespace unveil {

enum class PcdFormat { kBinary, kAscii };

/// Reads a PCD with fields x y z, rgb or rgba, and label (binary, ASCII or
/// binary_compressed). Refuses a file that is missing, not a PCD, truncated
/// or corrupt, lacks one of those fields, or has a NaN/inf coordinate.
LabelledCloudPtr LoadLabelledPcd(const std::string& path);

/// Writes fields x y z rgba label.
void SaveLabelledPcd(const std::string& path, const LabelledCloud& cloud, PcdFormat format);

}  // namespace unveil
