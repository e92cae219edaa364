#include "lib/controller/region_reaching.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace unveil {
namespace {

RegionReachingParams Params() {
  RegionReachingParams p;
  p.k_p = 2.0;
  p.k_o = 3.0;
  p.roi_radius = 1.0;
  return p;
}

// Outside the ROI, off axis: worked by hand.
// p_r = (0, 3, 4): ‖p_r‖ = 5, f = 25 − 1 = 24, v = 2·24·p_r = (0, 144, 192);
// θ = acos(4/5); z × p_r = (−3, 0, 0) → k = (−1, 0, 0); ω = 3·θ·k.
TEST(RegionReaching, HandComputedOutsideRoi) {
  const auto r = ComputeRegionReaching(Params(), Eigen::Vector3d(0, 3, 4));
  EXPECT_DOUBLE_EQ(r.f, 24.0);
  EXPECT_NEAR(r.theta, std::acos(0.8), 1e-15);
  EXPECT_TRUE(r.axis.isApprox(Eigen::Vector3d(-1, 0, 0)));
  Twist expected;
  expected << 0, 144, 192, -3 * std::acos(0.8), 0, 0;
  EXPECT_TRUE(r.v_c1.isApprox(expected, 1e-14)) << r.v_c1.transpose();
}

// Inside the ROI the translation is zero, the rotation is not.
TEST(RegionReaching, InsideRoiOnlyRotates) {
  const auto r = ComputeRegionReaching(Params(), Eigen::Vector3d(0.3, 0.0, 0.4));
  EXPECT_DOUBLE_EQ(r.f, 0.25 - 1.0);
  EXPECT_TRUE(r.v_c1.head<3>().isZero(0.0));
  // z × (0.3, 0, 0.4) = (0, 0.3, 0): rotate about +y, which turns z toward +x.
  EXPECT_TRUE(r.axis.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(r.v_c1[4], 3.0 * std::atan2(0.3, 0.4), 1e-15);
}

// The rotation turns the optical axis toward p_r: after a small rotation
// δR = exp(ω dt), the angle between z and p_r seen from the new frame shrinks
// (a wrong sign or a wrong frame would grow it).
TEST(RegionReaching, RotationReducesTheta) {
  for (const Eigen::Vector3d& p_r : {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(-2, 0.5, 1),
                                    Eigen::Vector3d(0.1, -3, 0.2), Eigen::Vector3d(1, 1, -2)}) {
    const auto r = ComputeRegionReaching(Params(), p_r);
    const double dt = 1e-3;
    const Eigen::Vector3d w = r.v_c1.tail<3>() * dt;
    const Eigen::Matrix3d R_old_new = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    const Eigen::Vector3d p_r_new = R_old_new.transpose() * p_r;  // fixed point, new frame
    const auto r_new = ComputeRegionReaching(Params(), p_r_new);
    EXPECT_LT(r_new.theta, r.theta) << p_r.transpose();
    // and by the predicted amount, dθ/dt = −k_o θ.
    EXPECT_NEAR((r_new.theta - r.theta) / dt, -3.0 * r.theta, 0.01 * 3.0 * r.theta);
  }
}

// The translation moves the camera toward p_r: p_r seen from the camera
// changes by −v dt, so ‖p_r‖ decreases.
TEST(RegionReaching, TranslationReducesDistance) {
  const Eigen::Vector3d p_r(0.5, -1.0, 2.0);
  const auto r = ComputeRegionReaching(Params(), p_r);
  const Eigen::Vector3d p_r_new = p_r - r.v_c1.head<3>() * 1e-4;
  EXPECT_LT(p_r_new.norm(), p_r.norm());
}

// v_c1 = 0 iff f ≤ 0 and θ = 0.
TEST(RegionReaching, ZeroIffInsideAndCentred) {
  EXPECT_TRUE(ComputeRegionReaching(Params(), Eigen::Vector3d(0, 0, 0.5)).v_c1.isZero(0.0));
  EXPECT_TRUE(ComputeRegionReaching(Params(), Eigen::Vector3d(0, 0, 1.0)).v_c1.isZero(0.0));  // f = 0
  EXPECT_FALSE(ComputeRegionReaching(Params(), Eigen::Vector3d(0, 0, 1.5)).v_c1.isZero(0.0));  // f > 0
  EXPECT_FALSE(ComputeRegionReaching(Params(), Eigen::Vector3d(0, 1e-3, 0.5)).v_c1.isZero(0.0));  // θ > 0
}

// Degenerate: p_r on the optical axis behind the camera (θ = π) picks +x,
// p_r at the camera centre gives zero; nothing is NaN.
TEST(RegionReaching, DegenerateAxisRules) {
  const auto behind = ComputeRegionReaching(Params(), Eigen::Vector3d(0, 0, -0.5));
  EXPECT_DOUBLE_EQ(behind.theta, M_PI);
  EXPECT_TRUE(behind.axis.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(behind.v_c1.allFinite());
  const auto centre = ComputeRegionReaching(Params(), Eigen::Vector3d::Zero());
  EXPECT_TRUE(centre.v_c1.isZero(0.0));
  EXPECT_EQ(centre.theta, 0.0);
  // θ k is continuous across the +z axis: a tiny offset gives a tiny ω.
  const auto near_axis = ComputeRegionReaching(Params(), Eigen::Vector3d(1e-14, 0, 1));
  EXPECT_TRUE(near_axis.v_c1.allFinite());
  EXPECT_LT(near_axis.v_c1.tail<3>().norm(), 1e-12);
}

}  // namespace
}  // namespace unveil
