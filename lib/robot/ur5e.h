#pragma once
/// @file
/// A UR5e arm: forward kinematics from Universal Robots' DH table, the
/// geometric Jacobian, a flange-to-camera mount, damped least squares with
/// damping that grows near singularities, joint position and speed limits,
/// and integration of a camera-frame twist command (a velocity-controlled
/// UR's speed interface). A fixed model plus free functions, after Pinocchio.
///
/// Frames: W world, B robot base, E flange (tool0), C camera.
/// At the ViSP boundary: ViSP's eMc is our X_EC, and its cVe / eVc are
/// velocity twist matrices between E and C.

#include <array>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lib/controller/types.h"

namespace unveil {

using Jacobian6 = Eigen::Matrix<double, 6, 6>;

/// The fixed model: DH table, limits, mount, base pose.
struct Ur5eModel {
  // Universal Robots' published DH parameters (standard convention):
  // T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
  std::array<double, 6> d{0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996};
  std::array<double, 6> a{0.0, -0.425, -0.3922, 0.0, 0.0, 0.0};
  std::array<double, 6> alpha{M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0};
  Joints q_min{(Joints() << -2 * M_PI, -2 * M_PI, -M_PI, -2 * M_PI, -2 * M_PI, -2 * M_PI).finished()};
  Joints q_max{(Joints() << 2 * M_PI, 2 * M_PI, M_PI, 2 * M_PI, 2 * M_PI, 2 * M_PI).finished()};
  double max_joint_speed{M_PI};  ///< rad/s, every joint (180 °/s)
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};  ///< base in the world
  Eigen::Isometry3d X_EC{Eigen::Isometry3d::Identity()};  ///< camera on the flange
  /// Damped least squares: λ² = damping_max² (1 − (σ_min/singular_zone)²)
  /// when the smallest singular value σ_min of J is below singular_zone.
  double damping_max{0.05};
  double singular_zone{0.05};
};

/// The frames of the DH chain in the world: [0] the base (X_WB), [i] the
/// frame after joint i (carried by link i), [6] the flange (X_WE).
std::array<Eigen::Isometry3d, 7> LinkFrames(const Ur5eModel& model, const Joints& q);

/// X_BE(q): the flange in the base frame.
Eigen::Isometry3d FlangePose(const Ur5eModel& model, const Joints& q);
/// X_WC(q): the camera in the world.
Eigen::Isometry3d CameraPose(const Ur5eModel& model, const Joints& q);

/// The geometric Jacobian of the camera frame, expressed in the world:
/// [v_WC; ω_WC] = J(q) q̇, v being the velocity of the camera's origin.
Jacobian6 CameraJacobian(const Ur5eModel& model, const Joints& q);

/// The camera-frame body twist V_C expressed in the world: [R_WC v; R_WC ω].
/// (The mapping through the flange uses ViSP's vpVelocityTwistMatrix.)
Twist CameraTwistInWorld(const Ur5eModel& model, const Joints& q, const Twist& V_C);

/// What one velocity command does to the joints.
struct JointCommand {
  Joints qdot{Joints::Zero()};
  double damping{0.0};     ///< λ² used
  double sigma_min{0.0};   ///< smallest singular value of J
  double speed_scale{1.0}; ///< factor applied for the joint speed limit (1 = none)
  bool at_position_limit{false};  ///< some joint was held at its limit
};

/// q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ x for the camera twist V_C (camera frame); a joint at
/// a position limit that the solution pushes further is held (its column
/// removed, the rest re-solved), and q̇ is scaled as a whole (keeping its
/// direction) to the joint speed limit.
JointCommand ComputeJointVelocity(const Ur5eModel& model, const Joints& q, const Twist& V_C);

/// The linear map ComputeJointVelocity() applies away from the limits:
/// q̇ = M V_C, M = Jᵀ(JJᵀ + λ²I)⁻¹ T with T the camera twist in the world
/// (CameraTwistInWorld) and λ² the same damping (the safety filter's model
/// of the arm).
Jacobian6 JointVelocityMap(const Ur5eModel& model, const Joints& q);

/// The velocity of world point p_W carried by frame `frame` of LinkFrames()
/// (moved by joints 1..frame): v = Σ_{i<frame} z_i × (p − o_i) q̇_i, as a
/// 3x6 matrix of q̇ (columns of joints beyond `frame` zero).
Eigen::Matrix<double, 3, 6> PointJacobian(const Ur5eModel& model, const Joints& q, int frame, const Eigen::Vector3d& p_W);

/// q ← clamp(q + q̇·dt) to the position limits.
void ApplyJointCommand(const Ur5eModel& model, const JointCommand& command, double dt, Joints* q);

/// One control step: ComputeJointVelocity, then ApplyJointCommand.
JointCommand StepJoints(const Ur5eModel& model, const Twist& V_C, double dt, Joints* q);

/// Inverse kinematics by damped least squares from `q_start`: joints that
/// put the camera at X_WC (within 1e-6 m and 1e-6 rad), keeping to the
/// joint limits, in at most `iterations` steps; nothing when it gets no
/// nearer (an unreachable pose, a limit in the way).
std::optional<Joints> SolveCameraPose(const Ur5eModel& model, const Eigen::Isometry3d& X_WC, const Joints& q_start,
                                      int iterations = 300);

}  // namespace unveil
