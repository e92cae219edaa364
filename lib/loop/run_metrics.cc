#include "lib/loop/run_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/controller/region_reaching.h"
#include "lib/controller/unveil_plus.h"
#include "lib/loop/step_record.h"

namespace unveil {

RunMetrics::RunMetrics()
    : min_r_hat(std::numeric_limits<double>::infinity()), nearest_obstacle(std::numeric_limits<double>::infinity()) {}

void RunMetrics::Add(const StepRecord& s) {
  ++steps;
  const UnveilDiagnostics& d = s.diagnostics;
  if (std::isfinite(d.min_r_hat)) min_r_hat = std::min(min_r_hat, d.min_r_hat);
  if (d.saturation_scale < 1.0) ++saturated_steps;
  max_linear_speed = std::max(max_linear_speed, s.twist.head<3>().norm());
  max_angular_speed = std::max(max_angular_speed, s.twist.tail<3>().norm());
  nearest_obstacle = std::min(nearest_obstacle, d.nearest_obstacle);
  if (!time_to_unveil && s.unveiled.value_or(false)) time_to_unveil = s.t;
  if (s.arm) joint_limit_steps = joint_limit_steps.value_or(0) + (s.arm->at_position_limit ? 1 : 0);
  if (s.safety) {
    safety_changed_steps = safety_changed_steps.value_or(0) + (s.safety->changed ? 1 : 0);
    safety_infeasible_steps = safety_infeasible_steps.value_or(0) + (s.safety->feasible ? 0 : 1);
  }
  if (s.contact) {
    if (!collisions) collisions.emplace();
    collisions->Add(*s.contact, s.t);
  }
  const Eigen::Vector3d position = s.X_WC.translation();
  if (!have_first_) {
    have_first_ = true;
    first_down_W_ = s.X_WC.linear().col(1);
  } else {
    path_length += (position - last_position_).norm();
  }
  last_position_ = position;
  max_roll_change = std::max(max_roll_change, std::abs(RollAngle(s.X_WC.linear(), first_down_W_)));
}

FinalPose ComputeFinalPose(const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& roi_center_W) {
  const Eigen::Vector3d p_r_C = X_WC.inverse() * roi_center_W;
  return {p_r_C.norm(), AngleToRoi(p_r_C)};
}

}  // namespace unveil
