#include "lib/robot/ur5e.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "sim/se3.h"
#include "sim/ur5e_robot.h"

namespace unveil {
namespace {

// q = 0, worked by hand through the DH chain: the flange at
// (a2 + a3, −(d4 + d6), d1 − d5) = (−0.8172, −0.2329, 0.0628), with
// x_E = x_B, y_E = z_B, z_E = −y_B.
TEST(Ur5e, ForwardKinematicsAtZero) {
  const Ur5eModel model;
  const Eigen::Isometry3d X = FlangePose(model, Joints::Zero());
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(-0.8172, -0.2329, 0.0628), 1e-12))
      << X.translation().transpose();
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_TRUE(X.linear().isApprox(R, 1e-12)) << X.linear();
}

// The upright pose q = (0, −90°, 0, −90°, 0, 0), by hand: the arm straight
// up, the flange at (0, −(d4 + d6), d1 − a2 − a3 + d5) = (0, −0.2329, 1.0794)
// with x_E = −x_B, y_E = −z_B, z_E = −y_B.
TEST(Ur5e, ForwardKinematicsUpright) {
  const Ur5eModel model;
  Joints q;
  q << 0, -M_PI / 2, 0, -M_PI / 2, 0, 0;
  const Eigen::Isometry3d X = FlangePose(model, q);
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(0, -0.2329, 1.0794), 1e-12))
      << X.translation().transpose();
  Eigen::Matrix3d R;
  R << -1, 0, 0, 0, 0, -1, 0, -1, 0;
  EXPECT_TRUE(X.linear().isApprox(R, 1e-12)) << X.linear();
}

Ur5eModel ModelWithMountAndBase() {
  Ur5eModel model;
  model.X_EC = Eigen::Translation3d(0.03, -0.05, 0.08) *
               Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  model.X_WB = Eigen::Translation3d(0.5, -0.2, 0.8) * Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ());
  return model;
}

// The Jacobian against central differences of the forward kinematics, at
// random configurations: the camera origin's velocity and the angular
// velocity from (R(q + h e_i) − R(q − h e_i)) Rᵀ / 2h.
TEST(Ur5e, JacobianMatchesFiniteDifferences) {
  const Ur5eModel model = ModelWithMountAndBase();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uni(-M_PI, M_PI);
  for (int trial = 0; trial < 20; ++trial) {
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = uni(rng);
    const Jacobian6 J = CameraJacobian(model, q);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Joints qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d Xp = CameraPose(model, qp), Xm = CameraPose(model, qm);
      const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
      const Eigen::Matrix3d W = (Xp.linear() - Xm.linear()) / (2 * h) * CameraPose(model, q).linear().transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      const Eigen::Vector3d J_v = J.block(0, i, 3, 1), J_w = J.block(3, i, 3, 1);
      EXPECT_TRUE(J_v.isApprox(v, 1e-6)) << "trial " << trial << " joint " << i;
      EXPECT_TRUE(J_w.isApprox(w, 1e-6)) << "trial " << trial << " joint " << i;
    }
  }
}

// Away from singularities, following a camera twist with the arm moves the
// camera as the free camera of the study would: the same pose after a short
// motion (the frame of the command is right).
TEST(Ur5e, CameraFollowsItsBodyTwist) {
  const Ur5eModel model = ModelWithMountAndBase();
  Joints q;
  q << 0.3, -1.2, 1.5, -1.4, -1.5, 0.2;
  Twist V_C;
  V_C << 0.05, -0.02, 0.03, 0.1, -0.2, 0.15;
  Eigen::Isometry3d X_free = CameraPose(model, q);
  const double dt = 0.002;
  for (int step = 0; step < 250; ++step) {  // 0.5 s at 500 Hz
    const JointCommand c = StepJoints(model, V_C, dt, &q);
    ASSERT_EQ(c.damping, 0.0);
    ASSERT_EQ(c.speed_scale, 1.0);
    IntegrateBodyTwist(V_C, dt, &X_free);
  }
  const Eigen::Isometry3d X_arm = CameraPose(model, q);
  EXPECT_LT((X_arm.translation() - X_free.translation()).norm(), 1e-4);
  EXPECT_LT(Eigen::AngleAxisd(X_arm.linear().transpose() * X_free.linear()).angle(), 1e-3);
}

// Pushing the camera through the wrist singularity (q5 = 0, joints 4 and 6
// aligned) and the elbow's reach: damping grows, no joint ever exceeds
// 180 °/s or its position limits, nothing is NaN.
TEST(Ur5e, LimitsHoldThroughASingularity) {
  const Ur5eModel model;
  Joints q;
  q << 0.0, -1.0, 1.0, -1.5, 0.05, 0.0;  // near q5 = 0
  Twist V_C;
  V_C << 0.0, 0.0, 0.8, 0.0, 2.0, 0.0;  // fast, through the singular set
  double largest_damping = 0.0, smallest_scale = 1.0;
  for (int step = 0; step < 2000; ++step) {
    const Joints before = q;
    const JointCommand c = StepJoints(model, V_C, 0.002, &q);
    ASSERT_TRUE(q.allFinite());
    ASSERT_LE(c.qdot.cwiseAbs().maxCoeff(), model.max_joint_speed * (1 + 1e-12));
    ASSERT_LE(((q - before) / 0.002).cwiseAbs().maxCoeff(), model.max_joint_speed * (1 + 1e-9));
    ASSERT_TRUE((q.array() <= model.q_max.array()).all() && (q.array() >= model.q_min.array()).all());
    largest_damping = std::max(largest_damping, c.damping);
    smallest_scale = std::min(smallest_scale, c.speed_scale);
  }
  EXPECT_GT(largest_damping, 0.0);   // it did get near a singularity
  EXPECT_LT(smallest_scale, 1.0);    // and the speed limit acted
}

// Driven into a position limit over many steps: the joint stops at it, stays
// within it, and the other joints keep the camera moving (its column is
// removed and the rest re-solved, not merely zeroed).
TEST(Ur5e, RunningIntoALimitKeepsTheOthersTracking) {
  Ur5eModel model;
  Joints q;
  q << 0.3, -1.2, 1.5, -1.4, -1.5, 0.2;
  model.q_max[5] = 0.25;  // the wrist's last joint, 0.05 rad from its limit
  Twist V_C;
  V_C << 0.0, 0.0, 0.0, 0.0, 0.0, 0.5;  // roll about the optical axis: mostly joint 6
  int held = 0;
  for (int step = 0; step < 200; ++step) {
    const Eigen::Isometry3d before = CameraPose(model, q);
    const JointCommand c = StepJoints(model, V_C, 0.002, &q);
    ASSERT_LE(q[5], 0.25 + 1e-12);
    if (c.at_position_limit) {
      ++held;
      EXPECT_EQ(c.qdot[5], 0.0);
      // The camera still turns about its axis, by the other joints.
      const Eigen::AngleAxisd turn(before.linear().transpose() * CameraPose(model, q).linear());
      EXPECT_GT((turn.angle() * turn.axis()).z(), 0.5 * 0.5 * 0.002) << step;
    }
  }
  EXPECT_GT(held, 100);
}

// The joint speed limit scales q̇ as a whole: its direction is kept.
TEST(Ur5e, SpeedLimitKeepsTheDirection) {
  const Ur5eModel model;
  Joints q;
  q << 0.3, -1.2, 1.5, -1.4, -1.5, 0.2;
  Twist V_C;
  V_C << 0.4, -0.3, 0.5, 2.0, -1.0, 3.0;
  const JointCommand fast = ComputeJointVelocity(model, q, V_C);
  const JointCommand slow = ComputeJointVelocity(model, q, 1e-3 * V_C);
  ASSERT_LT(fast.speed_scale, 1.0);
  ASSERT_EQ(slow.speed_scale, 1.0);
  EXPECT_NEAR(fast.qdot.cwiseAbs().maxCoeff(), model.max_joint_speed, 1e-12);
  EXPECT_TRUE(fast.qdot.normalized().isApprox(slow.qdot.normalized(), 1e-9));
}

// A joint at its position limit is held when the command pushes further.
TEST(Ur5e, PositionLimitHoldsTheJoint) {
  Ur5eModel model;
  model.q_max[0] = 0.1;
  Joints q;
  q << 0.1, -1.2, 1.5, -1.4, -1.5, 0.2;
  Twist V_C = Twist::Zero();
  // Find a twist that turns joint 1 positively: the base's rotation.
  const Jacobian6 J = CameraJacobian(model, q);
  const Twist x = J.col(0);  // world twist of joint 1 alone
  const Eigen::Isometry3d X_WC = CameraPose(model, q);
  V_C << X_WC.linear().transpose() * x.head<3>(), X_WC.linear().transpose() * x.tail<3>();
  const JointCommand c = StepJoints(model, 0.1 * V_C, 0.002, &q);
  EXPECT_TRUE(c.at_position_limit);
  EXPECT_EQ(c.qdot[0], 0.0);
  EXPECT_LE(q[0], 0.1);
}

// mts's manipulability term: at the arm's own pose a view scores its
// pixels + weight (the ratio is 1); a view aside scores pixels + weight·m(q')/m(q)
// with q' the first-order joints reaching it, which is neither 1 nor the
// same on both sides of the camera; a weight of 0 leaves the pixels alone.
class ConstantScorer final : public ViewScorer {
 public:
  double Score(const Eigen::Isometry3d&) const override { return 5.0; }
};

TEST(Ur5e, ManipulabilityViewScorer) {
  const Ur5eModel model = ModelWithMountAndBase();
  Joints q;
  q << 0.3, -1.2, 1.5, -1.9, -1.4, 0.2;
  const SimulatedUr5e arm(model, q);
  const ConstantScorer pixels;
  const ManipulabilityViewScorer scorer(&pixels, &arm, 2.0);
  const Eigen::Isometry3d X_WC = arm.X_WC();
  EXPECT_NEAR(scorer.Score(X_WC), 7.0, 1e-12);
  const Eigen::Isometry3d left = X_WC * Eigen::Translation3d(-0.03, 0.0, 0.0);
  const Eigen::Isometry3d right = X_WC * Eigen::Translation3d(0.03, 0.0, 0.0);
  EXPECT_NE(scorer.Score(left), 7.0);
  EXPECT_NE(scorer.Score(left), scorer.Score(right));
  // First order: the two sides move the ratio by opposite amounts (to 25 %: 3 cm
  // is not infinitesimal).
  EXPECT_NEAR(scorer.Score(left) - 7.0, -(scorer.Score(right) - 7.0), 0.25 * std::abs(scorer.Score(right) - 7.0));
  EXPECT_EQ(ManipulabilityViewScorer(&pixels, &arm, 0.0).Score(left), 5.0);
  EXPECT_NEAR(Manipulability(model, q), std::abs(CameraJacobian(model, q).determinant()), 0.0);
}

}  // namespace
}  // namespace unveil

namespace unveil {
namespace {

// Inverse kinematics: to poses near a start (forward kinematics of nearby
// joints), exactly; to a pose out of reach, nothing.
TEST(Ur5e, SolveCameraPoseReachesNearbyPosesAndRefusesFarOnes) {
  Ur5eModel model;
  model.X_EC.translation() = Eigen::Vector3d(0, 0.05, 0.02);
  const Joints q0 = (Joints() << -1.8, -1.66, 1.68, -0.44, -2.71, 2.75).finished();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4);
  int solved = 0;
  for (int k = 0; k < 20; ++k) {
    Joints q_goal = q0;
    for (int i = 0; i < 6; ++i) q_goal[i] += jitter(rng);
    const Eigen::Isometry3d X_goal = CameraPose(model, q_goal);
    const auto q = SolveCameraPose(model, X_goal, q0);
    if (!q) continue;
    ++solved;
    const Eigen::Isometry3d X = CameraPose(model, *q);
    EXPECT_LT((X.translation() - X_goal.translation()).norm(), 1e-6);
    EXPECT_LT(Eigen::AngleAxisd(X.linear() * X_goal.linear().transpose()).angle(), 1e-6);
  }
  EXPECT_GE(solved, 18);
  Eigen::Isometry3d far = CameraPose(model, q0);
  far.translation() += Eigen::Vector3d(2.0, 0, 0);  // beyond the arm's 0.85 m reach
  EXPECT_FALSE(SolveCameraPose(model, far, q0));
}

}  // namespace
}  // namespace unveil
