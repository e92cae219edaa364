#pragma once
/// @file
/// The free-flying camera of the paper's simulation study: a rigid body on
/// SE(3) that follows its camera-frame twist exactly (the exponential map),
/// behind the robot interface of the servo loop.

#include "lib/loop/robot.h"

namespace unveil {

class FreeCamera final : public Robot {
 public:
  explicit FreeCamera(const Eigen::Isometry3d& X_WC0) : X_WC_(X_WC0) {}
  Eigen::Isometry3d X_WC() const override { return X_WC_; }
  void SetVelocity(const Twist& V_C) override { V_C_ = V_C; }
  /// X_WC ← X_WC · exp(V_C dt).
  void Advance(double dt) override;

 private:
  Eigen::Isometry3d X_WC_;
  Twist V_C_{Twist::Zero()};
};

}  // namespace unveil
