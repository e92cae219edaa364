#pragma once
/// @file
/// The simulated UR5e behind the robot interface of the servo loop: a
/// camera-frame twist becomes joint velocities by damped least squares with
/// the joint limits (sim/ur5e.h), integrated over each control period. The
/// in-process experiment and unveil-sim's LCM node drive the same arm.

#include <memory>
#include <utility>
#include <vector>

#include "lib/controller/view_scorer.h"
#include "lib/loop/robot.h"
#include "lib/robot/ur5e.h"
#include "lib/robot/ur5e_bodies.h"
#include "sim/scene_collision.h"

namespace unveil {

class SimulatedUr5e final : public Robot {
 public:
  SimulatedUr5e(const Ur5eModel& model, const Joints& q0) : model_(model), q_(q0) {}
  Eigen::Isometry3d X_WC() const override { return CameraPose(model_, q_); }
  /// Works out the joint velocities for V_C (ComputeJointVelocity).
  void SetVelocity(const Twist& V_C) override { command_ = ComputeJointVelocity(model_, q_, V_C); }
  /// q ← clamp(q + q̇ dt) (ApplyJointCommand).
  void Advance(double dt) override { ApplyJointCommand(model_, command_, dt, &q_); }
  /// q (before the step's motion), σ_min, the speed scale, a joint at its
  /// limit; with MonitorCollisions(), the clearances of its moving bodies
  /// (all but the base) to the scene and to itself.
  void Record(StepRecord* record) const override;

  /// From now on, each step's record holds the clearances of the bodies
  /// Ur5eBodies(model, params) to `scene`, and to the pairs of
  /// SelfCollisionPairs().
  void MonitorCollisions(std::shared_ptr<const SceneCollision> scene, const Ur5eBodyParams& params = {});
  /// The monitored bodies (empty without MonitorCollisions()).
  const std::vector<RobotBody>& bodies() const { return bodies_; }

  const Joints& q() const { return q_; }
  std::optional<Joints> joints() const override { return q_; }
  /// What the arm makes of the current command.
  const JointCommand& command() const { return command_; }
  const Ur5eModel& model() const { return model_; }

 private:
  Ur5eModel model_;
  Joints q_;
  JointCommand command_;
  std::shared_ptr<const SceneCollision> scene_;
  std::vector<RobotBody> bodies_;
  std::vector<std::pair<int, int>> self_pairs_;
};

/// The moving bodies of `bodies` (all but the fixed ones), in order: the
/// bodies a ContactStep lists.
std::vector<std::string> MovingBodyNames(const std::vector<RobotBody>& bodies);

/// The manipulability |det J(q)| of the arm at joints q (J: the camera
/// Jacobian, 6x6).
double Manipulability(const Ur5eModel& model, const Joints& q);

/// mts's objective where the UR5e is simulated (3D Move to See's second
/// term): a view's score plus weight·m(q_X)/m(q), the manipulability at the
/// joints that reach view X_WC relative to the arm's now. q_X is the
/// first-order step from the arm's q, δq = (JᵀJ + 10⁻⁶I)⁻¹Jᵀ·δx, δx the
/// view's offset from the camera in the world ([δp; log(R_X R_Cᵀ)]). The
/// arm and the views are not owned.
class ManipulabilityViewScorer final : public ViewScorer {
 public:
  ManipulabilityViewScorer(const ViewScorer* views, const SimulatedUr5e* arm, double weight)
      : views_(views), arm_(arm), weight_(weight) {}
  double Score(const Eigen::Isometry3d& X_WC) const override;

 private:
  const ViewScorer* views_;
  const SimulatedUr5e* arm_;
  double weight_;
};

}  // namespace unveil
