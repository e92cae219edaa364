#pragma once
/// @file
/// The simulated UR5e behind the robot interface of the servo loop: a
/// camera-frame twist becomes joint velocities by damped least squares with
/// the joint limits (sim/ur5e.h), integrated over each control period. The
/// in-process experiment and unveil-sim's LCM node drive the same arm.

#include "lib/loop/robot.h"
#include "sim/ur5e.h"

namespace unveil {

class SimulatedUr5e final : public Robot {
 public:
  SimulatedUr5e(const Ur5eModel& model, const Joints& q0) : model_(model), q_(q0) {}
  Eigen::Isometry3d X_WC() const override { return CameraPose(model_, q_); }
  /// Works out the joint velocities for V_C (ComputeJointVelocity).
  void SetVelocity(const Twist& V_C) override { command_ = ComputeJointVelocity(model_, q_, V_C); }
  /// q ← clamp(q + q̇ dt) (ApplyJointCommand).
  void Advance(double dt) override { ApplyJointCommand(model_, command_, dt, &q_); }
  /// q (before the step's motion), σ_min, the speed scale, a joint at its limit.
  void Record(StepRecord* record) const override;

  const Joints& q() const { return q_; }
  /// What the arm makes of the current command.
  const JointCommand& command() const { return command_; }
  const Ur5eModel& model() const { return model_; }

 private:
  Ur5eModel model_;
  Joints q_;
  JointCommand command_;
};

}  // namespace unveil
