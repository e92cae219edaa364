// The servo task under adversarial clouds: for every
// controller, each hostile cloud and ROI centre gives a finite twist within
// the velocity limits, and the diagnostics say what happened.
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lib/controller/unveil_task.h"
#include "test/task_test_util.h"

namespace unveil {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// mts's and nbv's views: a score that depends on the pose, and is finite.
class PoseScorer final : public ViewScorer {
 public:
  double Score(const Eigen::Isometry3d& X_WC) const override {
    const Eigen::Vector3d p = X_WC.translation();
    return p.allFinite() ? std::floor(100.0 * std::abs(std::sin(10.0 * p.x()) + std::cos(7.0 * p.y()))) : 0.0;
  }
};

struct Case {
  std::string name;
  Points3 ooi, obstacles;
  Eigen::Vector3d roi{0.0, 0.0, 0.5};
};

Points3 Repeat(const Eigen::Vector3d& p, int n) {
  Points3 m(3, n);
  for (int i = 0; i < n; ++i) m.col(i) = p;
  return m;
}

std::vector<Case> Cases() {
  std::vector<Case> cases;
  const Points3 none(3, 0);
  cases.push_back({"empty", none, none});
  cases.push_back({"all at the camera centre", Repeat(Eigen::Vector3d::Zero(), 10), Repeat(Eigen::Vector3d::Zero(), 10)});
  cases.push_back({"behind the camera", Cols({{0.0, 0.0, -0.5}, {0.1, 0.0, -1.0}}), Cols({{0.0, 0.01, -0.3}})});
  cases.push_back({"duplicates", Repeat(Eigen::Vector3d(0.0, 0.0, 0.5), 500), Repeat(Eigen::Vector3d(0.002, 0.0, 0.3), 500)});
  {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Points3 many(3, 1000000);
    for (Eigen::Index j = 0; j < many.cols(); ++j) many.col(j) = Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng));
    cases.push_back({"a million obstacle points", Cols({{0.0, 0.0, 0.5}, {0.01, 0.02, 0.6}}), many});
  }
  cases.push_back({"1e30", Cols({{1e30, 1e30, 1e30}}), Cols({{-1e30, 1e30, 1e30}, {1e30, 0.0, 1e30}})});
  cases.push_back({"1e-30", Cols({{1e-30, 1e-30, 1e-30}}), Cols({{1e-30, 0.0, 2e-30}})});
  cases.push_back({"NaN and inf mixed in", Cols({{kNan, 0.0, 0.5}, {0.0, 0.0, 0.5}, {kInf, 1.0, 1.0}}),
                   Cols({{0.0, kNan, 0.3}, {0.001, 0.0, 0.3}, {-kInf, kInf, kNan}})});
  cases.push_back({"an obstacle point on a ray", Cols({{0.0, 0.0, 0.5}}), Cols({{0.0, 0.0, 0.25}})});
  cases.push_back({"an OOI point inside an obstacle sphere", Cols({{0.0, 0.0, 0.5}}), Cols({{0.0002, 0.0, 0.5}})});
  cases.push_back({"OOI and obstacle identical", Cols({{0.05, -0.02, 0.4}}), Cols({{0.05, -0.02, 0.4}})});
  for (const auto& [name, roi] : std::vector<std::pair<std::string, Eigen::Vector3d>>{
           {"the ROI centre on the optical axis", {0.0, 0.0, 2.0}},
           {"the ROI centre at the camera centre", {0.0, 0.0, 0.0}},
           {"the ROI centre behind the camera", {0.0, 0.0, -1.0}},
           {"the ROI centre at 1e30", {1e30, 0.0, 1e30}}}) {
    Case c{name, Cols({{0.0, 0.0, 0.5}}), Cols({{0.002, 0.0, 0.3}})};
    c.roi = roi;
    cases.push_back(c);
  }
  return cases;
}

// Each controller on each case, 60 cycles with a cloud every 20, from a pose
// that changes: every output finite, within the limits, and the status ok
// (every input here is given and fresh; the ROI centre is finite).
TEST(AdversarialClouds, EveryControllerStaysFiniteAndWithinItsLimits) {
  const PoseScorer scorer;
  for (const ControllerEntry& entry : Controllers()) {
    const std::string& kind = entry.name;
    for (const Case& c : Cases()) {
      UnveilTaskParams params = UnveilTaskParams::PaperExperiment();
      params.controller = kind;
      UnveilTask task(params);
      task.setViewScorer(&scorer);
      Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
      for (int cycle = 0; cycle < 60; ++cycle) {
        X_WC.translation() += Eigen::Vector3d(0.001, 0.0, 0.0);
        task.setCameraPose(X_WC);
        task.setRoiCenter(c.roi);
        if (cycle % 20 == 0) task.setPointsAt(X_WC, c.ooi, c.obstacles);
        const Twist V = ToTwist(task.computeControlLaw());
        const std::string where = kind + ", " + c.name + ", cycle " + std::to_string(cycle);
        ASSERT_TRUE(V.allFinite()) << where << ": " << V.transpose();
        ASSERT_EQ(V, task.twist()) << where;
        ASSERT_LE(V.head<3>().norm(), params.max_linear_speed * (1.0 + 1e-12)) << where;
        ASSERT_LE(V.tail<3>().norm(), params.max_angular_speed * (1.0 + 1e-12)) << where;
        ASSERT_EQ(task.status(), TaskStatus::kOk) << where << ": " << ToString(task.status());
        const UnveilDiagnostics& d = task.diagnostics();
        ASSERT_TRUE(std::isfinite(d.theta) && std::isfinite(d.f)) << where;
        ASSERT_GE(d.saturation_scale, 0.0) << where;
        ASSERT_LE(d.saturation_scale, 1.0) << where;
        ASSERT_EQ(d.n + d.skipped_ooi, static_cast<int>(c.ooi.cols())) << where;
        ASSERT_EQ(d.m + d.skipped_obstacle, static_cast<int>(c.obstacles.cols())) << where;
      }
    }
  }
}

// The points that cannot be used are counted as skipped: the non-finite
// ones, and (of the OOI) those without a ray (at the camera centre).
TEST(AdversarialClouds, UnusablePointsAreCountedAsSkipped) {
  for (const std::string kind : {"paper", "unveil+"}) {
    UnveilTaskParams params = UnveilTaskParams::PaperExperiment();
    params.controller = kind;
    UnveilTask task(params);
    task.setCameraPose(Eigen::Isometry3d::Identity());
    task.setPointsAt(Eigen::Isometry3d::Identity(), Cols({{kNan, 0.0, 0.5}, {0.0, 0.0, 0.5}, {0.0, 0.0, 0.0}}),
                     Cols({{0.0, kInf, 0.3}, {0.001, 0.0, 0.3}}));
    EXPECT_EQ(task.diagnostics().n, 1) << kind;
    EXPECT_EQ(task.diagnostics().skipped_ooi, 2) << kind;
    EXPECT_EQ(task.diagnostics().m, 1) << kind;
    EXPECT_EQ(task.diagnostics().skipped_obstacle, 1) << kind;
  }
}

// A non-finite ROI centre: zero, and the status says why, for every controller.
TEST(AdversarialClouds, ANonFiniteRoiCommandsZero) {
  const PoseScorer scorer;
  for (const ControllerEntry& entry : Controllers()) {
    const std::string& kind = entry.name;
    UnveilTaskParams params = UnveilTaskParams::PaperExperiment();
    params.controller = kind;
    UnveilTask task(params);
    task.setViewScorer(&scorer);
    task.setCameraPose(Eigen::Isometry3d::Identity());
    task.setRoiCenter(Eigen::Vector3d(0.0, 0.0, 0.5));
    task.setPointsAt(Eigen::Isometry3d::Identity(), Cols({{0.0, 0.0, 0.5}}), Cols({{0.002, 0.0, 0.3}}));
    task.computeControlLaw();
    task.setRoiCenter(Eigen::Vector3d(kNan, 0.0, 0.5));
    EXPECT_EQ(ToTwist(task.computeControlLaw()), Twist::Zero()) << kind;
    EXPECT_EQ(task.status(), TaskStatus::kInvalidRoi) << kind;
  }
}

}  // namespace
}  // namespace unveil
