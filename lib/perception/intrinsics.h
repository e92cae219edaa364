#pragma once
/// @file
/// Pinhole intrinsics of an RGB-D camera whose depth is aligned to colour.

#include <string>

namespace unveil {

struct CameraIntrinsics {
  double fx{910.0};  ///< focal length in pixels, along x (columns)
  double fy{910.0};  ///< focal length in pixels, along y (rows)
  double cx{640.0};  ///< principal point, column (pixels)
  double cy{360.0};  ///< principal point, row (pixels)
  /// Metres per unit of a 16-bit depth image (RealSense: 0.001, millimetres).
  double depth_scale{0.001};

  /// Throws InputError naming the first invalid field and its value.
  void Validate() const;
};

/// Reads an intrinsics YAML (fields fx, fy, cx, cy, required, and
/// depth_scale, else `base`'s); errors name the file, line, field and value.
CameraIntrinsics LoadIntrinsics(const std::string& path,
                                const CameraIntrinsics& base = CameraIntrinsics());
void SaveIntrinsics(const std::string& path, const CameraIntrinsics& intrinsics);

}  // namespace unveil
