#pragma once
// How far apart two poses are: the tests' measures of a calibration.
#include <Eigen/Geometry>

namespace unveil::test {

inline double TranslationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
/// rad: the angle of the rotation from a to b.
inline double RotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

}  // namespace unveil::test
