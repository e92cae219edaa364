#include "lib/controller/occlusion_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace unveil {
namespace {

OcclusionFieldParams Params() {
  OcclusionFieldParams p;
  p.d_c = 0.1;
  p.d_0 = 0.3;
  p.k = 0.04;
  return p;
}

Points3 Cols(std::initializer_list<Eigen::Vector3d> points) {
  Points3 m(3, static_cast<Eigen::Index>(points.size()));
  Eigen::Index i = 0;
  for (const auto& p : points) m.col(i++) = p;
  return m;
}

// The camera moves by the body twist V for dt, by ViSP's exponential map (an
// implementation independent of the code under test). The initial camera
// frame is the world frame.
vpHomogeneousMatrix Motion(const Twist& V, double dt) {
  vpColVector v(6);
  for (int i = 0; i < 6; ++i) v[i] = V[i];
  return vpExponentialMap::direct(v, dt);  // c0Mc1
}

Eigen::Vector3d Apply(const vpHomogeneousMatrix& M, const Eigen::Vector3d& p) {
  vpColVector h(4);
  h[0] = p.x(); h[1] = p.y(); h[2] = p.z(); h[3] = 1.0;
  const vpColVector q = M * h;
  return {q[0], q[1], q[2]};
}

// A world-fixed point, seen from the camera after the motion.
Eigen::Vector3d AfterMotion(const Twist& V, double dt, const Eigen::Vector3d& p_C) {
  return Apply(Motion(V, dt).inverse(), p_C);
}

// A camera-fixed point, in the world after the motion.
Eigen::Vector3d CarriedByCamera(const Twist& V, double dt, const Eigen::Vector3d& p_C) {
  return Apply(Motion(V, dt), p_C);
}

// The potential's value, worked by hand: V(0.05) with d_0 = 0.3:
// g = 0.09 − 0.0625 = 0.0275, ln(0.09/0.0275) = 1.18562..., V = ½ ln² = 0.70285...
TEST(BarrierPotential, HandComputedAndLimits) {
  EXPECT_NEAR(BarrierPotential(0.3, 0.05), 0.7028517382838476, 1e-14);
  EXPECT_EQ(BarrierPotential(0.3, 0.3), 0.0);
  EXPECT_EQ(BarrierPotential(0.3, 0.5), 0.0);
  EXPECT_TRUE(std::isinf(BarrierPotential(0.3, 0.0)));
  EXPECT_GT(BarrierPotential(0.3, 1e-6), BarrierPotential(0.3, 1e-3));  // grows to ∞
  EXPECT_NEAR(BarrierPotential(0.3, 0.3 - 1e-6), 0.0, 1e-9);            // continuous at d_0
}

// One pair by hand: p_i = (0, 0, 2), p_o = (0.15, 0, 1).
// Projection 1 ∈ (0, 2): p̂ = (0, 0, 1); p̂ − p_o = (−0.15, 0, 0), r̂ = 0.05.
// u = 2/g·ln(d_0²/g)·(d_0 − r̂)·(−1, 0, 0) = (−21.5567939..., 0, 0).
// ω = S(p̂ − p_i) u / ‖p̂ − p_i‖² = (0, 0, −1) × u = (0, 21.5567939..., 0).
TEST(RayObstaclePair, HandComputed) {
  const auto pair = ComputeRayObstaclePair(Params(), {0, 0, 2}, {0.15, 0, 1});
  EXPECT_EQ(pair.nearest_case, NearestCase::kAlongRay);
  EXPECT_TRUE(pair.p_hat.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_NEAR(pair.r_hat, 0.05, 1e-15);
  EXPECT_FALSE(pair.inside);
  EXPECT_NEAR(pair.u.x(), -21.55679392104981, 1e-11);
  EXPECT_NEAR(pair.u.y(), 0.0, 1e-15);
  EXPECT_NEAR(pair.u.z(), 0.0, 1e-15);
  EXPECT_NEAR(pair.omega.x(), 0.0, 1e-15);
  EXPECT_NEAR(pair.omega.y(), 21.55679392104981, 1e-11);
  EXPECT_NEAR(pair.omega.z(), 0.0, 1e-15);
}

// The three branches of eq. (nearest); only the middle one rotates.
TEST(RayObstaclePair, NearestCases) {
  const Eigen::Vector3d p_i(0, 0, 2);
  const auto behind = ComputeRayObstaclePair(Params(), p_i, {0.1, 0, -0.5});
  EXPECT_EQ(behind.nearest_case, NearestCase::kBehindCamera);
  EXPECT_TRUE(behind.p_hat.isZero(0.0));
  EXPECT_TRUE(behind.omega.isZero(0.0));
  const auto beyond = ComputeRayObstaclePair(Params(), p_i, {0.15, 0, 2.5});
  EXPECT_EQ(beyond.nearest_case, NearestCase::kBeyondPivot);
  EXPECT_TRUE(beyond.p_hat.isApprox(p_i));
  EXPECT_TRUE(beyond.omega.isZero(0.0));
  // Outside the influence zone: r̂ = 0.5 − 0.1 = 0.4 ≥ d_0.
  const auto far = ComputeRayObstaclePair(Params(), p_i, {0.5, 0, 1});
  EXPECT_EQ(far.nearest_case, NearestCase::kAlongRay);
  EXPECT_NEAR(far.r_hat, 0.4, 1e-15);
  EXPECT_TRUE(far.u.isZero(0.0));
  EXPECT_TRUE(far.omega.isZero(0.0));
}

// u_ij = −∂V/∂p̂, checked by central differences of V(‖p̂ − p_o‖ − d_c) at
// random pairs inside the influence zone.
TEST(RayObstaclePair, RepulsionIsMinusGradientOfPotential) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const OcclusionFieldParams p = Params();
  int checked = 0;
  while (checked < 200) {
    const Eigen::Vector3d p_i(uni(rng), uni(rng), 2.0 + uni(rng));
    const double s = 0.5 + 0.4 * uni(rng);  // foot of the normal along the ray
    Eigen::Vector3d normal = Eigen::Vector3d(uni(rng), uni(rng), uni(rng)).cross(p_i).normalized();
    const double distance = p.d_c + 0.01 + 0.28 * (0.5 + 0.5 * uni(rng));  // r̂ ∈ (0.01, 0.29)
    const Eigen::Vector3d p_o = s * p_i + distance * normal;
    const auto pair = ComputeRayObstaclePair(p, p_i, p_o);
    ASSERT_EQ(pair.nearest_case, NearestCase::kAlongRay);
    auto V = [&](const Eigen::Vector3d& p_hat) {
      return BarrierPotential(p.d_0, (p_hat - p_o).norm() - p.d_c);
    };
    const double h = 1e-7;
    Eigen::Vector3d gradient;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step[a] = h;
      gradient[a] = (V(pair.p_hat + step) - V(pair.p_hat - step)) / (2 * h);
    }
    EXPECT_TRUE(pair.u.isApprox(-gradient, 1e-5))
        << "u = " << pair.u.transpose() << ", -dV/dp = " << -gradient.transpose();
    ++checked;
  }
}

// For one pivot the camera motion k[S(p_i); I]ω_i keeps p_i fixed in the
// camera frame, moves the ray point p̂ (a camera-fixed point) through the
// world with velocity k·u, away from the obstacle, and increases r̂.
TEST(OcclusionField, OnePivotRotatesTheRayAwayFromTheObstacle) {
  const OcclusionFieldParams p = Params();
  const Eigen::Vector3d p_i(0.2, -0.1, 2.0);
  const Eigen::Vector3d p_o = 0.6 * p_i + 0.2 * Eigen::Vector3d(1, 2, 0.1).cross(p_i).normalized();
  const auto pair = ComputeRayObstaclePair(p, p_i, p_o);
  ASSERT_GT(pair.u.norm(), 0.0);
  const auto field = ComputeOcclusionField(p, Cols({p_i}), Cols({p_o}));
  const double dt = 1e-5;

  // p_i (a world point) seen from the moved camera is where it was.
  EXPECT_LT((AfterMotion(field.v_c2, dt, p_i) - p_i).norm(), 1e-9);
  // The ray point p̂ (fixed in the camera frame) moves through the world with
  // velocity k·u, along the normal away from the obstacle.
  const Eigen::Vector3d p_hat_velocity =
      (CarriedByCamera(field.v_c2, dt, pair.p_hat) - pair.p_hat) / dt;
  EXPECT_TRUE(p_hat_velocity.isApprox(p.k * pair.u, 1e-4))
      << p_hat_velocity.transpose() << " vs " << (p.k * pair.u).transpose();
  EXPECT_GT(p_hat_velocity.dot(pair.p_hat - p_o), 0.0);
  const Eigen::Vector3d p_o_after = AfterMotion(field.v_c2, dt, p_o);
  // and r̂ grows.
  const auto after = ComputeRayObstaclePair(p, AfterMotion(field.v_c2, dt, p_i), p_o_after);
  EXPECT_GT(after.r_hat, pair.r_hat);
}

// v_c2 = 0 when no OOI point is visible, whatever the obstacles.
TEST(OcclusionField, ZeroWithoutOoiPoints) {
  const auto field = ComputeOcclusionField(Params(), Points3(3, 0), Cols({{0.1, 0, 1}, {0, 0.05, 2}}));
  EXPECT_EQ(field.n, 0);
  EXPECT_EQ(field.m, 2);
  EXPECT_TRUE(field.v_c2.isZero(0.0));
  EXPECT_TRUE(field.omega_norm.empty());
}

// v_c2 is k times the sum over pivots of [S(p_i); I] ω_i, ω_i the sum over
// obstacles: two pivots give the sum of their one-pivot fields.
TEST(OcclusionField, SuperposesPivots) {
  const Eigen::Vector3d a(0, 0, 2), b(0.3, 0.1, 1.5);
  const Points3 obstacles = Cols({{0.15, 0, 1}, {0.25, 0.2, 0.9}, {-0.1, 0.1, 0.5}});
  const auto both = ComputeOcclusionField(Params(), Cols({a, b}), obstacles);
  const auto only_a = ComputeOcclusionField(Params(), Cols({a}), obstacles);
  const auto only_b = ComputeOcclusionField(Params(), Cols({b}), obstacles);
  EXPECT_TRUE(both.v_c2.isApprox(only_a.v_c2 + only_b.v_c2, 1e-12));
  EXPECT_EQ(both.active_pairs, only_a.active_pairs + only_b.active_pairs);
  ASSERT_EQ(both.omega_norm.size(), 2u);
  // The linear part is S(p_i)ω_i: each pivot's share is orthogonal to p_i.
  EXPECT_NEAR(only_a.v_c2.head<3>().dot(a), 0.0, 1e-12);
  EXPECT_NEAR(both.omega_norm[0], only_a.v_c2.tail<3>().norm() / Params().k, 1e-9);
}

// r̂ ≤ 0 (a ray inside the d_c sphere) and 0 < r̂ below the floor: the
// barrier is evaluated at the floor, stays finite, is never stronger than
// at the floor, and still pushes away from the obstacle centre.
TEST(OcclusionField, BarrierFloorNearAndInsideTheSphere) {
  const OcclusionFieldParams p = Params();
  const Eigen::Vector3d p_i(0, 0, 2);
  const double floor = p.r_hat_floor_ratio * p.d_0;
  const double at_floor = BarrierGain(p.d_0, floor) * (p.d_0 - floor);
  const auto inside = ComputeRayObstaclePair(p, p_i, {0.05, 0, 1});  // r̂ = −0.05
  EXPECT_TRUE(inside.inside);
  EXPECT_NEAR(inside.r_hat, -0.05, 1e-15);
  EXPECT_TRUE(inside.u.allFinite());
  EXPECT_LT(inside.u.x(), 0.0);  // away from p_o, which is at +x
  EXPECT_NEAR(inside.u.norm(), at_floor, 1e-6 * at_floor);
  // Just outside the surface, r̂ ∈ (0, floor): the same bounded push (an
  // unguarded r̂ = 1e-17 gives d_0 − r̂ = d_0 in floating point, g = 0, inf).
  for (const double x : {std::nextafter(0.1, 1.0), 0.1 + 1e-17, 0.1 + 1e-6, 0.1 + 0.5 * floor}) {
    const auto near = ComputeRayObstaclePair(p, p_i, {x, 0, 1});
    EXPECT_FALSE(near.inside) << x;
    ASSERT_TRUE(near.u.allFinite() && near.omega.allFinite()) << x;
    EXPECT_NEAR(near.u.norm(), at_floor, 1e-6 * at_floor) << x;
  }
  // Above the floor the push is weaker, and grows monotonically toward it.
  double previous = 0.0;
  for (const double r_hat : {0.2, 0.1, 0.03, 0.01, 3 * floor, 1.5 * floor}) {
    const double push = ComputeRayObstaclePair(p, p_i, {0.1 + r_hat, 0, 1}).u.norm();
    EXPECT_GT(push, previous) << r_hat;
    EXPECT_LT(push, at_floor) << r_hat;
    previous = push;
  }
  const auto field = ComputeOcclusionField(p, Cols({p_i}), Cols({{0.05, 0, 1}}));
  EXPECT_EQ(field.inside_pairs, 1);
  EXPECT_NEAR(field.min_r_hat, -0.05, 1e-15);
  EXPECT_TRUE(field.v_c2.allFinite());
  // The ray straight through the obstacle point: no direction, no push.
  const auto through = ComputeRayObstaclePair(p, p_i, {0, 0, 1});
  EXPECT_TRUE(through.inside);
  EXPECT_TRUE(through.omega.isZero(0.0));
}

// p̂ near the pivot: ω_ij grows as 1/‖p̂ − p_i‖ until the lever reaches its
// floor pivot_lever_ratio·‖p_i‖, and then shrinks continuously to 0 at the
// pivot, never exceeding ‖u‖ / (pivot_lever_ratio·‖p_i‖).
TEST(OcclusionField, RotationNearThePivotIsBounded) {
  const OcclusionFieldParams p = Params();
  const Eigen::Vector3d p_i(0, 0, 2);
  const double lever_floor = p.pivot_lever_ratio * 2.0;  // 2 mm
  double at_floor = 0.0;
  for (const double lever : {0.5, 0.1, 0.01, lever_floor, 1e-3, 1e-6, 1e-12}) {
    const auto pair = ComputeRayObstaclePair(p, p_i, {0.15, 0, 2.0 - lever});
    ASSERT_EQ(pair.nearest_case, NearestCase::kAlongRay) << lever;
    ASSERT_TRUE(pair.omega.allFinite()) << lever;
    const double bound = pair.u.norm() / lever_floor;
    EXPECT_LE(pair.omega.norm(), bound * (1 + 1e-12)) << lever;
    if (lever > lever_floor) {
      EXPECT_NEAR(pair.omega.norm(), pair.u.norm() / lever, 1e-9 * bound) << lever;
    } else if (lever == lever_floor) {
      at_floor = pair.omega.norm();
    } else {
      EXPECT_NEAR(pair.omega.norm(), pair.u.norm() * lever / (lever_floor * lever_floor),
                  1e-6 * bound) << lever;
      EXPECT_LT(pair.omega.norm(), at_floor) << lever;
    }
  }
}

// NaN and infinite points are skipped and counted, as are OOI points at the
// camera centre; the result equals the one without them.
TEST(OcclusionField, SkipsNonFinitePointsAndCameraCentre) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Points3 clean_ooi = Cols({{0, 0, 2}});
  const Points3 clean_obstacles = Cols({{0.15, 0, 1}});
  const auto clean = ComputeOcclusionField(Params(), clean_ooi, clean_obstacles);
  const auto dirty = ComputeOcclusionField(
      Params(), Cols({{nan, 0, 1}, {0, 0, 2}, {0, 0, 0}, {0, inf, 1}}),
      Cols({{0.15, 0, 1}, {nan, nan, nan}, {-inf, 0, 1}}));
  EXPECT_EQ(dirty.skipped_ooi, 3);
  EXPECT_EQ(dirty.skipped_obstacle, 2);
  EXPECT_EQ(dirty.n, 1);
  EXPECT_EQ(dirty.m, 1);
  EXPECT_TRUE(dirty.v_c2.allFinite());
  EXPECT_TRUE(dirty.v_c2.isApprox(clean.v_c2, 1e-15));
}

// One OOI point and one obstacle in closed loop under v_c2 alone: r̂ grows
// monotonically toward the edge of the influence zone, and the pivot stays
// where it is in the camera frame. Near r̂ = d_0 the push vanishes like
// (d_0 − r̂)³, so r̂ reaches d_0 only asymptotically: the loop runs until
// r̂ ≥ 0.95·d_0. The step is chosen so the ray point moves ≤ 0.2 mm a step.
TEST(OcclusionField, ClosedLoopOnePointOneObstacle) {
  OcclusionFieldParams p = Params();
  p.k = 1.0;
  const Eigen::Vector3d p_i0(0.1, 0.2, 2.5);
  Eigen::Vector3d p_i = p_i0;
  Eigen::Vector3d p_o = 0.5 * p_i + 0.12 * Eigen::Vector3d(0, 1, 0).cross(p_i).normalized();
  double r_hat = ComputeRayObstaclePair(p, p_i, p_o).r_hat;
  ASSERT_GT(r_hat, 0.0);
  ASSERT_LT(r_hat, 0.05);
  int steps = 0;
  for (; steps < 100000 && r_hat < 0.95 * p.d_0; ++steps) {
    const auto pair = ComputeRayObstaclePair(p, p_i, p_o);
    const auto field = ComputeOcclusionField(p, Cols({p_i}), Cols({p_o}));
    ASSERT_EQ(field.active_pairs, 1);
    const double dt = std::min(0.01, 2e-4 / (p.k * pair.u.norm()));
    p_i = AfterMotion(field.v_c2, dt, p_i);
    p_o = AfterMotion(field.v_c2, dt, p_o);
    const double next = ComputeRayObstaclePair(p, p_i, p_o).r_hat;
    ASSERT_GT(next, r_hat) << "r_hat decreased at step " << steps;
    r_hat = next;
  }
  EXPECT_GE(r_hat, 0.95 * p.d_0) << "still in the zone after " << steps << " steps";
  EXPECT_LT((p_i - p_i0).norm(), 1e-9);
  // Past the zone nothing moves: the ray at r̂ ≥ d_0 gets no push.
  const Eigen::Vector3d p_o_out = 0.5 * p_i + 0.45 * Eigen::Vector3d(0, 1, 0).cross(p_i).normalized();
  EXPECT_TRUE(ComputeOcclusionField(p, Cols({p_i}), Cols({p_o_out})).v_c2.isZero(0.0));
}

}  // namespace
}  // namespace unveil
