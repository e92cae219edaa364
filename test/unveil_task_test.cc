#include "lib/controller/unveil_task.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "lib/common/check.h"
#include "test/task_test_util.h"

namespace unveil {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Without filter and saturation the output is v_c1 + v_c2, and both parts
// equal the free functions evaluated on the same input.
TEST(UnveilTask, OutputIsSumOfBothSignals) {
  const UnveilTaskParams params = Unfiltered();
  UnveilTask task(params);
  const Eigen::Vector3d p_r(0.4, -0.2, 3.0);
  const Points3 ooi = Cols({{0, 0, 2}, {0.1, 0.05, 2.2}});
  const Points3 obstacles = Cols({{0.15, 0, 1}, {0.2, 0.1, 1.3}});
  task.setRoiCenter(p_r);
  task.setPoints(ooi, obstacles);
  const vpColVector V = task.computeControlLaw();
  ASSERT_EQ(V.size(), 6u);
  const Twist v_c1 = ComputeRegionReaching(params.reaching, p_r).v_c1;
  const Twist v_c2 = ComputeOcclusionField(params.occlusion, ooi, obstacles).v_c2;
  EXPECT_TRUE(task.v_c1().isApprox(v_c1));
  EXPECT_TRUE(task.v_c2().isApprox(v_c2));
  EXPECT_TRUE(ToTwist(V).isApprox(v_c1 + v_c2, 1e-12));
  EXPECT_EQ(task.status(), TaskStatus::kOk);
  EXPECT_EQ(task.diagnostics().n, 2);
  EXPECT_EQ(task.diagnostics().m, 2);
  EXPECT_GT(task.diagnostics().active_pairs, 0);
  EXPECT_EQ(task.diagnostics().omega_norm.size(), 2u);
  EXPECT_NEAR(task.diagnostics().theta, std::atan2(std::hypot(0.4, 0.2), 3.0), 1e-15);
}

// The filter is ẏ = a(y − u): a held step input gives y(t) = 1 − e^{a t}.
TEST(UnveilTask, LowPassFilterStepResponse) {
  UnveilTaskParams params = Unfiltered();
  params.filter_pole = -10.0;
  params.control_period = 0.002;
  UnveilTask task(params);
  const Eigen::Vector3d p_r(0.3, 0.0, 1.0);
  task.setPoints(Points3(3, 0), Points3(3, 0));
  const Twist step = ComputeRegionReaching(params.reaching, p_r).v_c1;
  for (int i = 1; i <= 100; ++i) {
    task.setRoiCenter(p_r);
    if (i % 10 == 0) task.setPoints(Points3(3, 0), Points3(3, 0));
    const Twist y = ToTwist(task.computeControlLaw());
    EXPECT_TRUE(y.isApprox((1.0 - std::exp(-10.0 * 0.002 * i)) * step, 1e-12)) << i;
  }
}

// v_c2 is held between clouds while v_c1 follows p_r every cycle.
TEST(UnveilTask, SampleAndHoldOfVc2) {
  UnveilTask task(Unfiltered());
  task.setPoints(Cols({{0, 0, 2}}), Cols({{0.15, 0, 1}}));
  const Twist held = task.v_c2();
  ASSERT_FALSE(held.isZero());
  Twist last_v_c1 = Twist::Zero();
  for (int i = 0; i < 33; ++i) {  // 500 Hz control, one cloud in 33 cycles (15 Hz)
    task.setRoiCenter(Eigen::Vector3d(0.01 * i, 0.0, 3.0));
    const Twist V = ToTwist(task.computeControlLaw());
    EXPECT_EQ(task.v_c2(), held);
    EXPECT_TRUE(V.isApprox(task.v_c1() + held, 1e-12));
    if (i > 0) {
      EXPECT_NE(task.v_c1(), last_v_c1);
    }
    last_v_c1 = task.v_c1();
  }
  task.setPoints(Cols({{0, 0, 2}}), Cols({{0.2, 0, 1}}));
  EXPECT_NE(task.v_c2(), held);
}

// Stale or missing input commands exactly zero, and says why.
TEST(UnveilTask, StaleOrMissingInputCommandsZero) {
  UnveilTaskParams params = Unfiltered();
  params.control_period = 0.002;
  params.input_timeout = 0.1;
  UnveilTask task(params);
  EXPECT_TRUE(ToTwist(task.computeControlLaw()).isZero(0.0));
  EXPECT_EQ(task.status(), TaskStatus::kNoRoi);

  task.setRoiCenter(Eigen::Vector3d(0.5, 0, 2));
  EXPECT_TRUE(ToTwist(task.computeControlLaw()).isZero(0.0));
  EXPECT_EQ(task.status(), TaskStatus::kNoCloud);

  task.setPoints(Points3(3, 0), Points3(3, 0));
  int cycles_ok = 0;
  for (int i = 0; i < 100; ++i) {
    task.setRoiCenter(Eigen::Vector3d(0.5, 0, 2));
    const Twist V = ToTwist(task.computeControlLaw());
    if (task.status() == TaskStatus::kOk) {
      ++cycles_ok;
      EXPECT_FALSE(V.isZero());
    } else {
      EXPECT_EQ(task.status(), TaskStatus::kNoCloud);
      EXPECT_TRUE(V.isZero(0.0));
    }
  }
  EXPECT_EQ(cycles_ok, 51);  // ages 0, 2, ..., 100 ms are fresh; 102 ms is stale

  // A fresh cloud but a ROI centre that is no longer fed.
  task.setPoints(Points3(3, 0), Points3(3, 0));
  for (int i = 0; i < 60; ++i) task.computeControlLaw();
  EXPECT_EQ(task.status(), TaskStatus::kNoRoi);
  EXPECT_TRUE(task.twist().isZero(0.0));
}

// A non-finite ROI centre is invalid input: zero, status, and the filter
// restarts from zero afterwards.
TEST(UnveilTask, InvalidRoiCommandsZeroAndResetsFilter) {
  UnveilTaskParams params = Unfiltered();
  params.filter_pole = -10.0;
  UnveilTask task(params);
  task.setPoints(Points3(3, 0), Points3(3, 0));
  for (int i = 0; i < 50; ++i) {
    task.setRoiCenter(Eigen::Vector3d(0.5, 0, 2));
    task.computeControlLaw();
  }
  ASSERT_FALSE(task.twist().isZero());
  task.setRoiCenter(Eigen::Vector3d(kNaN, 0, 2));
  EXPECT_TRUE(ToTwist(task.computeControlLaw()).isZero(0.0));
  EXPECT_EQ(task.status(), TaskStatus::kInvalidRoi);
  task.setRoiCenter(Eigen::Vector3d(0.5, 0, 2));
  const Twist first = ToTwist(task.computeControlLaw());
  const double alpha = 1.0 - std::exp(-10.0 * params.control_period);
  EXPECT_TRUE(first.isApprox(alpha * task.u_c(), 1e-12));
}

// Saturation scales the whole twist, keeping its direction.
TEST(UnveilTask, SaturationKeepsDirection) {
  Twist t;
  t << 3, 0, 4, 0, 0, 10;  // ‖v‖ = 5, ‖ω‖ = 10
  double scale = 0;
  const Twist s = SaturateTwist(t, 1.0, 4.0, &scale);
  EXPECT_NEAR(scale, 0.2, 1e-15);  // the linear limit binds: 1/5 < 4/10
  EXPECT_TRUE(s.isApprox(0.2 * t));
  const Twist w = SaturateTwist(t, 10.0, 4.0, &scale);
  EXPECT_NEAR(scale, 0.4, 1e-15);
  EXPECT_NEAR(w.tail<3>().norm(), 4.0, 1e-12);
  EXPECT_EQ(SaturateTwist(t, 10.0, 20.0), t);
}

// Random, hostile input (huge barrier pushes, NaN, inf, points at the camera
// centre, ROI behind the camera or at it): the output is always finite and
// within the limits, and points are skipped and counted.
TEST(UnveilTask, NeverEmitsNaNOrExceedsLimits) {
  UnveilTaskParams params = UnveilTaskParams::PaperSimulation();
  params.max_linear_speed = 0.25;
  params.max_angular_speed = 0.5;
  UnveilTask task(params);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  std::uniform_int_distribution<int> pick(0, 9);
  auto hostile = [&]() -> Eigen::Vector3d {
    switch (pick(rng)) {
      case 0: return {kNaN, 0, 1};
      case 1: return {0, kInf, 1};
      case 2: return Eigen::Vector3d::Zero();
      case 3: return {0, 0, uni(rng)};  // on the optical axis
      default: return {uni(rng), uni(rng), uni(rng)};
    }
  };
  for (int cycle = 0; cycle < 3000; ++cycle) {
    task.setRoiCenter(hostile());
    if (cycle % 3 == 0) {
      Points3 ooi(3, 20), obstacles(3, 40);
      for (int i = 0; i < 20; ++i) ooi.col(i) = hostile();
      for (int j = 0; j < 40; ++j) {
        // Many obstacles hugging the rays: r̂ near or below 0.
        // and some a hair outside the d_c sphere (r̂ ≈ 1e-17, where an
        // unguarded barrier gives inf).
        const Eigen::Vector3d foot = 0.6 * ooi.col(j / 2);
        const Eigen::Vector3d side = foot.cross(Eigen::Vector3d(0.3, 1, 0.2)).normalized();
        obstacles.col(j) = (j % 4 == 0)   ? Eigen::Vector3d(foot + Eigen::Vector3d(0.1, 0, 0))
                           : (j % 4 == 2) ? Eigen::Vector3d(foot + std::nextafter(0.1, 1.0) * side)
                                          : hostile();
      }
      task.setPoints(ooi, obstacles);
    }
    const Twist V = ToTwist(task.computeControlLaw());
    ASSERT_TRUE(V.allFinite()) << "cycle " << cycle;
    ASSERT_TRUE(task.v_c1().allFinite() && task.v_c2().allFinite() && task.u_c().allFinite());
    for (const double w : task.diagnostics().omega_norm) ASSERT_TRUE(std::isfinite(w));
    ASSERT_FALSE(std::isnan(task.diagnostics().min_r_hat));
    ASSERT_LE(V.head<3>().norm(), params.max_linear_speed * (1 + 1e-12)) << cycle;
    ASSERT_LE(V.tail<3>().norm(), params.max_angular_speed * (1 + 1e-12)) << cycle;
  }
}

// Each part is limited on its own before the sum: a barrier spike in v_c2
// cannot scale v_c1's centring away (with one saturation of the sum it would
// shrink v_c1 by the spike's factor, here ~1e-3).
TEST(UnveilTask, ASpikeInOnePartDoesNotEraseTheOther) {
  UnveilTaskParams params = Unfiltered();
  params.max_linear_speed = 1.0;
  params.max_angular_speed = 1.0;
  UnveilTask task(params);
  // A ray grazing an obstacle near the pivot: a huge v_c2.
  task.setPoints(Cols({{0, 0, 2}}), Cols({{std::nextafter(0.1, 1.0), 0, 1.999}}));
  ASSERT_GT(task.v_c2().tail<3>().norm(), 1e3);
  // The ROI centre off to the side: v_c1 rotates about −x.
  task.setRoiCenter(Eigen::Vector3d(0, 0.3, 1.0));
  const Twist V = ToTwist(task.computeControlLaw());
  ASSERT_GT(task.v_c1().tail<3>().norm(), 1.0);
  const Eigen::Vector3d w_1 = task.v_c1().tail<3>().normalized();
  const Eigen::Vector3d w_2 = task.v_c2().tail<3>().normalized();
  ASSERT_LT(std::abs(w_1.dot(w_2)), 0.5);  // the two rotations differ
  // Both directions are present in about equal measure in the command.
  const Eigen::Vector3d w = V.tail<3>();
  EXPECT_GT(w.dot(w_1), 0.3);
  EXPECT_GT(w.dot(w_2), 0.3);
  EXPECT_LE(w.norm(), 1.0 + 1e-12);
  EXPECT_LT(task.diagnostics().saturation_scale, 1e-2);
}

// Bad parameters are refused with the field's name and value.
TEST(UnveilTask, ValidateNamesTheField) {
  UnveilTaskParams p = UnveilTaskParams::PaperSimulation();
  p.occlusion.d_0 = -0.3;
  try {
    UnveilTask task(p);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "d_0 must be a finite number > 0, got -0.3");
  }
  p = UnveilTaskParams::PaperSimulation();
  p.filter_pole = 2.5;
  EXPECT_THROW(UnveilTask{p}, InputError);
  p = UnveilTaskParams::PaperSimulation();
  p.max_angular_speed = kNaN;
  EXPECT_THROW(UnveilTask{p}, InputError);
}

// Proposition 1 in closed loop: u_c = v_c1 alone (no OOI points, so v_c2 =
// 0), no filter, from random starts outside the ROI. The Lyapunov-like W of
// the appendix, W = ¼ max(0, f)² + ½ θ², decreases at every step, and the
// camera ends inside the ROI (f ≤ 0) with θ → 0.
TEST(UnveilTask, PropositionOneClosedLoop) {
  UnveilTaskParams params = Unfiltered();
  params.reaching.k_p = 1.0;
  params.reaching.k_o = 2.0;
  params.reaching.roi_radius = 1.0;
  params.control_period = 1e-3;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    UnveilTask task(params);
    // World: ROI centre at the origin; camera at a random point 1.5..3 m away,
    // random orientation with the ROI centre somewhere in front of it.
    const Eigen::Vector3d p_r_W = Eigen::Vector3d::Zero();
    vpColVector random_twist(6);
    for (int i = 0; i < 6; ++i) random_twist[i] = uni(rng);
    vpHomogeneousMatrix wMc = vpExponentialMap::direct(random_twist, 1.0);
    const Eigen::Vector3d dir = Eigen::Vector3d(uni(rng), uni(rng), uni(rng)).normalized();
    wMc[0][3] = dir.x() * (1.5 + 0.75 * (1 + uni(rng)));
    wMc[1][3] = dir.y() * (1.5 + 0.75 * (1 + uni(rng)));
    wMc[2][3] = dir.z() * (1.5 + 0.75 * (1 + uni(rng)));
    auto p_r_C = [&]() {
      const vpHomogeneousMatrix cMw = wMc.inverse();
      vpColVector p(4);
      p[0] = p_r_W.x(); p[1] = p_r_W.y(); p[2] = p_r_W.z(); p[3] = 1;
      const vpColVector q = cMw * p;
      return Eigen::Vector3d(q[0], q[1], q[2]);
    };
    auto W = [&](const Eigen::Vector3d& p) {
      const auto r = ComputeRegionReaching(params.reaching, p);
      return 0.25 * std::pow(std::max(0.0, r.f), 2) + 0.5 * r.theta * r.theta;
    };
    double w_prev = W(p_r_C());
    task.setPoints(Points3(3, 0), Points3(3, 0));
    for (int step = 0; step < 20000; ++step) {
      task.setRoiCenter(p_r_C());
      if (step % 50 == 0) task.setPoints(Points3(3, 0), Points3(3, 0));
      const vpColVector V = task.computeControlLaw();
      ASSERT_TRUE(task.v_c2().isZero(0.0));
      wMc = wMc * vpExponentialMap::direct(V, params.control_period);
      const double w = W(p_r_C());
      ASSERT_LE(w, w_prev + 1e-12) << "trial " << trial << " step " << step;
      w_prev = w;
    }
    const auto end = ComputeRegionReaching(params.reaching, p_r_C());
    EXPECT_LE(end.f, 1e-6) << "trial " << trial;
    EXPECT_LT(end.theta, 1e-6) << "trial " << trial;
  }
}

}  // namespace
}  // namespace unveil
