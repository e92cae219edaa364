#include "sim/ur5e_robot.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "lib/loop/step_record.h"

namespace unveil {

double Manipulability(const Ur5eModel& model, const Joints& q) {
  return std::abs(CameraJacobian(model, q).determinant());
}

double ManipulabilityViewScorer::Score(const Eigen::Isometry3d& X_WC) const {
  const Ur5eModel& model = arm_->model();
  const Joints& q = arm_->q();
  const Eigen::Isometry3d X_now = CameraPose(model, q);
  Eigen::Matrix<double, 6, 1> dx;
  dx.head<3>() = X_WC.translation() - X_now.translation();
  const Eigen::AngleAxisd turn(X_WC.linear() * X_now.linear().transpose());
  dx.tail<3>() = turn.angle() * turn.axis();
  const Jacobian6 J = CameraJacobian(model, q);
  const Jacobian6 normal = J.transpose() * J + 1e-6 * Jacobian6::Identity();
  const Joints q_view = q + normal.ldlt().solve(J.transpose() * dx);
  const double now = Manipulability(model, q);
  const double ratio = now > 0.0 ? Manipulability(model, q_view) / now : 1.0;
  return views_->Score(X_WC) + weight_ * ratio;
}

void SimulatedUr5e::Record(StepRecord* record) const {
  ArmStep arm;
  arm.q = q_;
  arm.sigma_min = command_.sigma_min;
  arm.joint_speed_scale = command_.speed_scale;
  arm.at_position_limit = command_.at_position_limit;
  record->arm = arm;
  if (!scene_) return;
  record->contact = ContactAt(*scene_, model_, bodies_, self_pairs_, q_);
}

void SimulatedUr5e::MonitorCollisions(std::shared_ptr<const SceneCollision> scene, const Ur5eBodyParams& params) {
  scene_ = std::move(scene);
  bodies_ = Ur5eBodies(model_, params);
  self_pairs_ = SelfCollisionPairs(model_, bodies_);
}

std::vector<std::string> MovingBodyNames(const std::vector<RobotBody>& bodies) {
  std::vector<std::string> names;
  for (const RobotBody& b : bodies) {
    if (!b.fixed()) names.push_back(b.name);
  }
  return names;
}

}  // namespace unveil
