#pragma once
/// @file
/// The robot seam of the servo loop, after ViSP's vpRobot (which a simulator
/// and a real arm both offer): the camera pose, a camera-frame velocity
/// command, and time passing. Implementations: the free camera of the
/// paper's study (sim/free_camera), the simulated UR5e (sim/ur5e_robot, also
/// behind unveil-sim's LCM node), the camera of a replay that does not move
/// (StaticCamera); a real driver is one more.

#include <optional>

#include <Eigen/Geometry>

#include "lib/controller/types.h"

namespace unveil {

struct StepRecord;

class Robot {
 public:
  virtual ~Robot() = default;
  /// X_WC: the camera in the world, now.
  virtual Eigen::Isometry3d X_WC() const = 0;
  /// vpRobot::setVelocity(CAMERA_FRAME, V_C): the command from now on (an
  /// arm works out its joint velocities here, for the record).
  virtual void SetVelocity(const Twist& V_C) = 0;
  /// Lets dt pass under the current command (a simulator integrates).
  virtual void Advance(double dt) = 0;
  /// Adds what the robot knows of this step to the record (joints, ...).
  virtual void Record(StepRecord* /*record*/) const {}
  /// The joint positions (rad), for a robot that has joints.
  virtual std::optional<Joints> joints() const { return std::nullopt; }
};

/// A camera that never moves, at X_WC (a replay of recorded frames).
class StaticCamera final : public Robot {
 public:
  explicit StaticCamera(const Eigen::Isometry3d& X_WC = Eigen::Isometry3d::Identity()) : X_WC_(X_WC) {}
  Eigen::Isometry3d X_WC() const override { return X_WC_; }
  void SetVelocity(const Twist&) override {}
  void Advance(double) override {}

 private:
  Eigen::Isometry3d X_WC_;
};

}  // namespace unveil
