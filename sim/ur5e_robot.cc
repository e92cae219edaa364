#include "sim/ur5e_robot.h"

#include "lib/loop/step_record.h"

namespace unveil {

void SimulatedUr5e::Record(StepRecord* record) const {
  ArmStep arm;
  arm.q = q_;
  arm.sigma_min = command_.sigma_min;
  arm.joint_speed_scale = command_.speed_scale;
  arm.at_position_limit = command_.at_position_limit;
  record->arm = arm;
}

}  // namespace unveil
