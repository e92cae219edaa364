#pragma once
// Helpers of the servo task's tests (unveil_task_test, controllers_test).

#include <initializer_list>
#include <limits>

#include <visp3/core/vpColVector.h>

#include "lib/controller/unveil_task.h"

namespace unveil {

/// The points as the columns of a 3xN matrix.
inline Points3 Cols(std::initializer_list<Eigen::Vector3d> points) {
  Points3 m(3, static_cast<Eigen::Index>(points.size()));
  Eigen::Index i = 0;
  for (const auto& p : points) m.col(i++) = p;
  return m;
}

/// The paper's simulation parameters without the filter and with limits far
/// away: the output is u_c itself.
inline UnveilTaskParams Unfiltered(const std::string& kind = "paper") {
  UnveilTaskParams p = UnveilTaskParams::PaperSimulation();
  p.controller = kind;
  p.filter_pole = -std::numeric_limits<double>::infinity();
  p.max_linear_speed = 1e6;
  p.max_angular_speed = 1e6;
  return p;
}

inline Twist ToTwist(const vpColVector& v) {
  Twist t;
  for (int i = 0; i < 6; ++i) t[i] = v[i];
  return t;
}

}  // namespace unveil
