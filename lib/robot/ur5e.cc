#include "lib/robot/ur5e.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpVelocityTwistMatrix.h>

#include "lib/robot/visp_pose.h"

namespace unveil {
namespace {

Eigen::Isometry3d DhTransform(double theta, double d, double a, double alpha) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  T.linear() << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca;
  T.translation() << a * ct, a * st, d;
  return T;
}

}  // namespace

std::array<Eigen::Isometry3d, 7> LinkFrames(const Ur5eModel& model, const Joints& q) {
  std::array<Eigen::Isometry3d, 7> X;
  X[0] = model.X_WB;
  for (int i = 0; i < 6; ++i) X[i + 1] = X[i] * DhTransform(q[i], model.d[i], model.a[i], model.alpha[i]);
  return X;
}

Eigen::Isometry3d FlangePose(const Ur5eModel& model, const Joints& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) X = X * DhTransform(q[i], model.d[i], model.a[i], model.alpha[i]);
  return X;
}

Eigen::Isometry3d CameraPose(const Ur5eModel& model, const Joints& q) {
  return model.X_WB * FlangePose(model, q) * model.X_EC;
}

Jacobian6 CameraJacobian(const Ur5eModel& model, const Joints& q) {
  // Joint i turns about z_{i-1} through o_{i-1} (frame i−1 of the DH chain).
  std::array<Eigen::Vector3d, 6> z, o;
  Eigen::Isometry3d X = model.X_WB;
  for (int i = 0; i < 6; ++i) {
    z[i] = X.linear().col(2);
    o[i] = X.translation();
    X = X * DhTransform(q[i], model.d[i], model.a[i], model.alpha[i]);
  }
  const Eigen::Vector3d p_WC = (X * model.X_EC).translation();
  Jacobian6 J;
  for (int i = 0; i < 6; ++i) {
    J.block<3, 1>(0, i) = z[i].cross(p_WC - o[i]);
    J.block<3, 1>(3, i) = z[i];
  }
  return J;
}

Twist CameraTwistInWorld(const Ur5eModel& model, const Joints& q, const Twist& V_C) {
  // ViSP: the flange's body twist from the camera's, V_E = eVc V_C, then both
  // parts rotated into the world; the camera origin's velocity follows from
  // the flange's by v_C = v_E + ω × p_EC (in the world).
  const vpHomogeneousMatrix eMc = ToVisp(model.X_EC);
  const vpVelocityTwistMatrix eVc(eMc);
  vpColVector v_c(6);
  for (int i = 0; i < 6; ++i) v_c[i] = V_C[i];
  const vpColVector v_e = eVc * v_c;
  const Eigen::Isometry3d X_WE = model.X_WB * FlangePose(model, q);
  const Eigen::Matrix3d& R_WE = X_WE.linear();
  const Eigen::Vector3d v_E(v_e[0], v_e[1], v_e[2]), w_E(v_e[3], v_e[4], v_e[5]);
  const Eigen::Vector3d w_W = R_WE * w_E;
  const Eigen::Vector3d p_EC_W = R_WE * model.X_EC.translation();
  Twist V_W;
  V_W << R_WE * v_E + w_W.cross(p_EC_W), w_W;
  return V_W;
}

namespace {

// λ² = damping_max² (1 − (σ_min/singular_zone)²) below the singular zone.
double Damping(const Ur5eModel& model, double sigma_min) {
  if (sigma_min >= model.singular_zone) return 0.0;
  const double ratio = sigma_min / model.singular_zone;
  return model.damping_max * model.damping_max * (1.0 - ratio * ratio);
}

double SigmaMin(const Jacobian6& JJt) {
  // σ_min² is the smallest eigenvalue of the symmetric J Jᵀ.
  const Eigen::SelfAdjointEigenSolver<Jacobian6> eigen(JJt, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eigen.eigenvalues()[0]));
}

}  // namespace

Jacobian6 JointVelocityMap(const Ur5eModel& model, const Joints& q) {
  const Jacobian6 J = CameraJacobian(model, q);
  const Jacobian6 JJt0 = J * J.transpose();
  const Jacobian6 JJt = JJt0 + Damping(model, SigmaMin(JJt0)) * Jacobian6::Identity();
  Jacobian6 T;
  for (int i = 0; i < 6; ++i) T.col(i) = CameraTwistInWorld(model, q, Twist::Unit(i));
  return J.transpose() * JJt.ldlt().solve(T);
}

Eigen::Matrix<double, 3, 6> PointJacobian(const Ur5eModel& model, const Joints& q, int frame, const Eigen::Vector3d& p_W) {
  const std::array<Eigen::Isometry3d, 7> X = LinkFrames(model, q);
  Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
  for (int i = 0; i < frame && i < 6; ++i) {
    // Joint i+1 turns about z of frame i through its origin.
    J.col(i) = X[static_cast<std::size_t>(i)].linear().col(2).cross(p_W - X[static_cast<std::size_t>(i)].translation());
  }
  return J;
}

JointCommand ComputeJointVelocity(const Ur5eModel& model, const Joints& q, const Twist& V_C) {
  JointCommand command;
  Jacobian6 J = CameraJacobian(model, q);
  const Twist x = CameraTwistInWorld(model, q, V_C);
  // A joint at a position limit that the solution pushes further is held:
  // its column is removed and the rest re-solved, so that the other joints
  // still follow the twist as well as they can (at most 6 rounds).
  for (int round = 0; round < 6; ++round) {
    const Jacobian6 JJt0 = J * J.transpose();
    command.sigma_min = SigmaMin(JJt0);
    command.damping = Damping(model, command.sigma_min);
    const Jacobian6 JJt = JJt0 + command.damping * Jacobian6::Identity();
    command.qdot = J.transpose() * JJt.ldlt().solve(x);
    bool newly_held = false;
    for (int i = 0; i < 6; ++i) {
      if (J.col(i).isZero(0.0)) continue;  // held already
      if ((q[i] >= model.q_max[i] && command.qdot[i] > 0.0) ||
          (q[i] <= model.q_min[i] && command.qdot[i] < 0.0)) {
        J.col(i).setZero();
        newly_held = true;
        command.at_position_limit = true;
      }
    }
    if (!newly_held) break;
  }
  // The joint speed limit, by one factor for all joints.
  const double fastest = command.qdot.cwiseAbs().maxCoeff();
  if (fastest > model.max_joint_speed) {
    command.speed_scale = model.max_joint_speed / fastest;
    command.qdot *= command.speed_scale;
  }
  if (!command.qdot.allFinite()) command.qdot.setZero();  // never move on NaN
  return command;
}

void ApplyJointCommand(const Ur5eModel& model, const JointCommand& command, double dt, Joints* q) {
  *q = (*q + command.qdot * dt).cwiseMax(model.q_min).cwiseMin(model.q_max);
}

JointCommand StepJoints(const Ur5eModel& model, const Twist& V_C, double dt, Joints* q) {
  const JointCommand command = ComputeJointVelocity(model, *q, V_C);
  ApplyJointCommand(model, command, dt, q);
  return command;
}

std::optional<Joints> SolveCameraPose(const Ur5eModel& model, const Eigen::Isometry3d& X_WC, const Joints& q_start,
                                      int iterations) {
  Joints q = q_start;
  for (int i = 0; i < iterations; ++i) {
    const Eigen::Isometry3d X = CameraPose(model, q);
    Twist error;  // [position; rotation vector] to go, in the world
    error.head<3>() = X_WC.translation() - X.translation();
    const Eigen::AngleAxisd turn(X_WC.linear() * X.linear().transpose());
    error.tail<3>() = turn.angle() * turn.axis();
    if (error.head<3>().norm() < 1e-6 && error.tail<3>().norm() < 1e-6) return q;
    const Jacobian6 J = CameraJacobian(model, q);
    const Jacobian6 JJt = J * J.transpose() + 1e-6 * Jacobian6::Identity();
    Joints step = J.transpose() * JJt.ldlt().solve(error);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > 0.2) step *= 0.2 / largest;  // at most 0.2 rad a step: stay on this branch
    q += step;
    if ((q.array() < model.q_min.array()).any() || (q.array() > model.q_max.array()).any()) return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace unveil
