#include "lib/loop/control_step.h"

#include <limits>

namespace unveil {

ControlStep::ControlStep(const Eigen::Vector3d& roi_center_W, double settle_threshold, double settle_hold,
                         double control_period)
    : roi_center_W_(roi_center_W),
      settle_(SettleDetector::ForDuration(settle_threshold, settle_hold, control_period)) {}

void ControlStep::TakeCloud(const ClassifiedCloud& cloud, ServoController* controller) {
  controller->setPointsAt(cloud.X_WC, cloud.ooi_C, cloud.obstacle_C);
}

bool ControlStep::Command(long long step, const Eigen::Isometry3d& X_WC, ServoController* controller,
                          StepRecord* record, bool judge) {
  p_r_C_ = X_WC.inverse() * roi_center_W_;
  controller->setRoiCenter(p_r_C_);
  controller->setCameraPose(X_WC);
  controller->computeControlLaw();
  if (record != nullptr) {
    record->dist_roi = p_r_C_.norm();
    RecordController(*controller, record);
  }
  // A step that commands zero for a reason (stale or invalid input) is not
  // a settled motion.
  if (!judge) return settle_.settled();
  const bool ok = controller->diagnostics().status == TaskStatus::kOk;
  return settle_.Update(step, ok ? controller->twist().norm() : std::numeric_limits<double>::infinity());
}

}  // namespace unveil
