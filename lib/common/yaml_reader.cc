#include "lib/common/yaml_reader.h"

#include <cmath>
#include <map>

namespace unveil {
namespace {

// Every map in `node`, at any depth: a key given twice is refused with both
// lines (yaml-cpp keeps both entries and node["key"] reads the first, so
// the second would be silently ignored).
void RefuseRepeatedKeys(const YAML::Node& node, const std::string& path) {
  if (node.IsSequence()) {
    for (const YAML::Node& item : node) RefuseRepeatedKeys(item, path);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> lines;  // key -> the line it was first given on
  for (const auto& entry : node) {
    if (entry.first.IsScalar()) {
      const int line = entry.first.Mark().line + 1;
      const auto [first, inserted] = lines.emplace(entry.first.Scalar(), line);
      UNVEIL_THROW_UNLESS(inserted, path << ":" << line << ": '" << entry.first.Scalar()
                                         << "' is given twice (first on line " << first->second << ")");
    }
    RefuseRepeatedKeys(entry.second, path);
  }
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& path, const std::string& what) {
  try {
    YAML::Node root = YAML::LoadFile(path);
    RefuseRepeatedKeys(root, path);
    return root;
  } catch (const YAML::BadFile&) {
    UNVEIL_THROW_UNLESS(false, path << ": cannot open the " << what);
  } catch (const YAML::Exception& e) {
    UNVEIL_THROW_UNLESS(false, path << ":" << e.mark.line + 1 << ": not valid YAML: " << e.msg);
  }
  return {};
}

Eigen::Isometry3d YamlReader::Pose(const YAML::Node& map, const std::string& where, bool only_pose) const {
  Map(map, where);
  if (only_pose) OnlyKeys(map, {"position", "rpy"}, where);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (map["position"].IsDefined()) {
    X.translation() = Vector<3>(map["position"], where + ": position");
    UNVEIL_THROW_UNLESS(X.translation().cwiseAbs().maxCoeff() <= 1000.0,
                        At(map["position"]) << ": " << where << ": position must be within 1 km, got "
                                            << X.translation().transpose());
  }
  if (map["rpy"].IsDefined()) X.linear() = RotationFromRpyDegrees(Vector<3>(map["rpy"], where + ": rpy"));
  return X;
}

Eigen::Matrix3d RotationFromRpyDegrees(const Eigen::Vector3d& rpy_deg) {
  constexpr double kDeg = M_PI / 180.0;
  return (Eigen::AngleAxisd(rpy_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RpyDegreesFromRotation(const Eigen::Matrix3d& R) {
  constexpr double kDeg = M_PI / 180.0;
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = −sin p, R(2,1) = cos p sin r, R(2,2) = cos p cos r,
  // R(1,0) = sin y cos p, R(0,0) = cos y cos p.
  // (atan2 rather than asin: exact to rounding near ±90° too.)
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  double roll = 0.0, yaw = 0.0;
  if (cos_pitch > 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // pitch ±90°: only yaw ∓ roll is defined; roll 0
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return Eigen::Vector3d(roll, pitch, yaw) / kDeg;
}

Eigen::Isometry3d PoseFromXyzRpyDegrees(const std::vector<double>& values, const std::string& flag) {
  bool finite = values.size() == 6;
  for (const double v : values) finite = finite && std::isfinite(v);
  UNVEIL_THROW_UNLESS(finite, flag << " must be six finite numbers, x y z (m) roll pitch yaw (degrees), got "
                                   << values.size() << " values");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << values[0], values[1], values[2];
  X.linear() = RotationFromRpyDegrees({values[3], values[4], values[5]});
  return X;
}

}  // namespace unveil
