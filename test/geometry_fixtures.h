#pragma once
// Shared fixtures of the geometry tests: a seeded random pose, the vine
// scene's robot model.

#include <random>

#include <Eigen/Geometry>

#include "lib/robot/ur5e.h"

namespace unveil {

/// A uniformly random rotation and a translation in [-1, 1]³ m.
inline Eigen::Isometry3d RandomPose(std::mt19937* rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  X.translation() = Eigen::Vector3d(uni(*rng), uni(*rng), uni(*rng));
  return X;
}

/// The UR5e with data/scenes/vine.yaml's camera mount.
inline Ur5eModel ModelWithVineMount() {
  Ur5eModel model;
  model.X_EC = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.05, 0.02));
  return model;
}

}  // namespace unveil
