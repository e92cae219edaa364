#pragma once
/// @file
/// Reading a YAML file with every error on one line that names the file, the
/// line and the field: "data/scenes/vine.yaml:24: roi: radius must be > 0,
/// got -1". For the structured files (scenes, experiment descriptions); flat
/// parameter files use lib/common/yaml_fields.h.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "lib/common/check.h"

namespace unveil {

/// Loads `path`; throws InputError "PATH: cannot open the WHAT",
/// "PATH:LINE: not valid YAML: ...", or, for a key given twice in one map
/// (at any depth), "PATH:LINE: 'KEY' is given twice (first on line N)".
YAML::Node LoadYamlFile(const std::string& path, const std::string& what);

/// The reading context: the file, and each node's line for every error.
struct YamlReader {
  std::string path;
  std::string At(const YAML::Node& node) const {
    return path + ":" + std::to_string(node.Mark().line + 1);
  }
  void Map(const YAML::Node& node, const std::string& where) const {
    UNVEIL_THROW_UNLESS(node.IsMap(), At(node) << ": " << where << ": expected a map of fields");
  }
  YAML::Node Required(const YAML::Node& map, const std::string& key, const std::string& where) const {
    Map(map, where);
    const YAML::Node node = map[key];
    UNVEIL_THROW_UNLESS(node.IsDefined() && !node.IsNull(),
                        At(map) << ": " << where << ": missing field '" << key << "'");
    return node;
  }
  double Number(const YAML::Node& node, const std::string& field) const {
    UNVEIL_THROW_UNLESS(node.IsScalar(), At(node) << ": " << field << ": expected a number");
    try {
      const double value = node.as<double>();
      UNVEIL_THROW_UNLESS(std::isfinite(value), At(node) << ": " << field << ": must be finite, got "
                                                         << node.Scalar());
      return value;
    } catch (const YAML::Exception&) {
      UNVEIL_THROW_UNLESS(false, At(node) << ": " << field << ": expected a number, got '"
                                          << node.Scalar() << "'");
    }
    return 0.0;
  }
  double Number(const YAML::Node& map, const std::string& key, const std::string& where,
                double fallback) const {
    const YAML::Node node = map[key];
    if (!node.IsDefined()) return fallback;
    return Number(node, where + ": " + key);
  }
  // An integer field in [lo, hi], or `fallback` when absent.
  int Integer(const YAML::Node& map, const std::string& key, const std::string& where, int fallback,
              int lo, int hi) const {
    const YAML::Node node = map[key];
    if (!node.IsDefined()) return fallback;
    const double value = Number(node, where + ": " + key);
    UNVEIL_THROW_UNLESS(value == std::floor(value) && value >= lo && value <= hi,
                        At(node) << ": " << where << ": " << key << " must be an integer in [" << lo << ", "
                                 << hi << "], got " << node.Scalar());
    return static_cast<int>(value);
  }
  std::string Text(const YAML::Node& node, const std::string& field) const {
    UNVEIL_THROW_UNLESS(node.IsScalar(), At(node) << ": " << field << ": expected a name");
    return node.Scalar();
  }
  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const YAML::Node& node, const std::string& field) const {
    UNVEIL_THROW_UNLESS(node.IsSequence() && static_cast<int>(node.size()) == N,
                        At(node) << ": " << field << ": expected a list of " << N << " numbers");
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = Number(node[i], field);
    return v;
  }
  void OnlyKeys(const YAML::Node& map, const std::vector<std::string>& keys, const std::string& where) const {
    Map(map, where);
    for (const auto& entry : map) {
      const std::string key = Text(entry.first, where);
      bool known = false;
      for (const auto& k : keys) known = known || k == key;
      UNVEIL_THROW_UNLESS(known, At(entry.first) << ": " << where << ": unknown field '" << key << "'");
    }
  }
  /// The pose of `map`'s position (m, within 1 km) and rpy (degrees; see
  /// RotationFromRpyDegrees), each identity when absent; with
  /// `only_pose`, other fields are an error.
  Eigen::Isometry3d Pose(const YAML::Node& map, const std::string& where, bool only_pose = true) const;
};

/// rpy is roll, pitch, yaw about fixed x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RotationFromRpyDegrees(const Eigen::Vector3d& rpy_deg);
/// Its inverse: the rpy (degrees) of R, pitch in [−90°, 90°] (at ±90°, roll 0).
Eigen::Vector3d RpyDegreesFromRotation(const Eigen::Matrix3d& R);
/// The pose of six numbers x, y, z (m), roll, pitch, yaw (degrees), as a
/// command line gives them; InputError naming `flag` unless there are six,
/// all finite.
Eigen::Isometry3d PoseFromXyzRpyDegrees(const std::vector<double>& values, const std::string& flag);

}  // namespace unveil
