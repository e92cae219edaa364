#pragma once
/// @file
/// The ROI of an experiment, apart from the scene's geometry: what the servo,
/// the replay and a real robot need to know of the scene, read from the `roi`
/// map of a YAML file (a scene file has one; a file holding only
///   roi: {center: [x, y, z], radius: r}      # metres, world frame
/// is enough for a real cell). No simulator is linked to read it.

#include <string>

#include <Eigen/Core>

namespace YAML {
class Node;
}

namespace unveil {

struct YamlReader;

struct RoiDescription {
  Eigen::Vector3d center_W{Eigen::Vector3d::Zero()};  ///< p_r in the world (m)
  double radius{0.5};                                 ///< r (m)
};

/// The `roi` map of `root` (other top-level keys are the caller's);
/// InputError "FILE:LINE: roi: ..." for a missing or bad field.
RoiDescription ReadRoi(const YamlReader& reader, const YAML::Node& root);
/// The ROI of the YAML file `path` (a scene file or an experiment file).
RoiDescription LoadRoiFile(const std::string& path);

}  // namespace unveil
