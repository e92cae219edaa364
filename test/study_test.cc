#include "sim/study/paper_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "lib/common/check.h"

#include "test/sphere_test_scenes.h"

namespace unveil {
namespace {

// Without obstacles the OOI is all visible, the controller centres the ROI
// (θ → 0) and the motion settles; the camera stays inside the ROI.
TEST(Study, UnoccludedSceneSettlesCentred) {
  StudyConfig config = StudyConfig::ForProtocol("paper");
  config.t_max = 10;
  const SceneResult r = RunScene(config, SceneWithoutObstacles(50));
  EXPECT_EQ(r.initial_visible, 1.0);
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.settled);
  EXPECT_GT(r.duration, 0.0);
  EXPECT_LT(r.duration, config.t_max);
  EXPECT_LT(r.final_theta, 1e-3);
  EXPECT_NEAR(r.final_distance_roi, std::sqrt(10.0), 1e-9);  // pure rotation: no v_c2, f < 0
  EXPECT_TRUE(std::isinf(r.min_r_hat));
}

// A scene cut short by t_max is reported unsettled with duration t_max.
TEST(Study, UnsettledSceneIsReportedAtTMax) {
  StudyConfig config = StudyConfig::ForProtocol("paper");
  config.t_max = 0.1;
  const SceneResult r = RunScene(config, GenerateSphereScene(3, 20));
  EXPECT_FALSE(r.settled);
  EXPECT_DOUBLE_EQ(r.duration, 0.1);
  EXPECT_EQ(r.steps, 50);
  // A t_max that is not a whole number of steps never runs past it.
  config.dt = 0.003;
  config.t_max = 0.005;
  EXPECT_EQ(RunScene(config, GenerateSphereScene(3, 20)).steps, 1);
}

// The commanded twist never exceeds the limits over whole runs, with the
// surface points' barrier spikes (the calibrated protocol).
TEST(Study, RespectsVelocityLimits) {
  StudyConfig config = StudyConfig::ForProtocol("calibrated");
  ASSERT_EQ(config.obstacle_model, ObstacleModel::kSurface);
  config.t_max = 2;
  config.task.max_linear_speed = 0.2;
  config.task.max_angular_speed = 0.7;
  int saturated = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SceneResult r = RunScene(config, GenerateSphereScene(seed, 30));
    EXPECT_LE(r.max_linear_speed, 0.2 + 1e-12);
    EXPECT_LE(r.max_angular_speed, 0.7 + 1e-12);
    saturated += r.saturated_steps;
  }
  EXPECT_GT(saturated, 0);  // the limits were exercised
}

// v_c2 does the unveiling: over occluded scenes of the calibrated protocol
// the final visibility is higher than with v_c2 switched off (k = 1e-12),
// where only v_c1's centring acts.
TEST(Study, UnveilingIncreasesVisibility) {
  StudyConfig config = StudyConfig::ForProtocol("calibrated");
  config.scenes = 8;
  config.points = 40;
  config.t_max = 4;
  auto mean_final = [](const std::vector<SceneResult>& results) {
    double sum = 0.0;
    for (const auto& r : results) sum += r.final_visible;
    return sum / results.size();
  };
  const double with_v_c2 = mean_final(RunStudy(config));
  config.task.occlusion.k = 1e-12;
  const double without = mean_final(RunStudy(config));
  std::printf("mean final visible: %.3f with v_c2, %.3f without\n", with_v_c2, without);
  EXPECT_GT(with_v_c2, without + 0.1);
}

// Results do not depend on the number of threads, and follow scene order.
TEST(Study, ThreadCountDoesNotChangeResults) {
  StudyConfig config = StudyConfig::ForProtocol("calibrated");
  config.scenes = 6;
  config.points = 20;
  config.t_max = 1;
  config.threads = 1;
  const auto one = RunStudy(config);
  config.threads = 2;
  const auto two = RunStudy(config);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].seed, config.seed + i);
    EXPECT_EQ(two[i].seed, one[i].seed);
    EXPECT_EQ(two[i].final_visible, one[i].final_visible);
    EXPECT_EQ(two[i].duration, one[i].duration);
    EXPECT_EQ(two[i].final_distance_roi, one[i].final_distance_roi);
  }
}

TEST(Study, SummaryStatistics) {
  std::vector<SceneResult> results(4);
  const double durations[] = {1.0, 4.0, 2.0, 10.0};
  for (int i = 0; i < 4; ++i) {
    results[i].initial_visible = 0.25 * i;
    results[i].final_visible = i < 3 ? 1.0 : 0.5;
    results[i].success = i < 3;
    results[i].duration = durations[i];
    results[i].settled = i < 3;
    results[i].min_r_hat = 0.1 * i - 0.05;
  }
  const StudySummary s = Summarize(results, 12.5);
  EXPECT_EQ(s.scenes, 4);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.75);
  EXPECT_DOUBLE_EQ(s.initial_visible_mean, 0.375);
  EXPECT_DOUBLE_EQ(s.final_visible_mean, 0.875);
  EXPECT_DOUBLE_EQ(s.duration_mean_s, 17.0 / 4);
  EXPECT_DOUBLE_EQ(s.duration_median_s, 3.0);
  EXPECT_DOUBLE_EQ(s.duration_max_s, 10.0);
  EXPECT_DOUBLE_EQ(s.duration_mean_settled_s, 7.0 / 3);
  EXPECT_EQ(s.unsettled, 1);
  EXPECT_DOUBLE_EQ(s.min_r_hat, -0.05);
  EXPECT_EQ(s.scenes_r_hat_nonpositive, 1);
}

TEST(Study, ConfigValidation) {
  EXPECT_THROW(StudyConfig::ForProtocol("literal"), InputError);
  StudyConfig config = StudyConfig::ForProtocol("paper");
  config.obstacle_radius = -1;
  try {
    config.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "--obstacle-radius must be > 0, got -1");
  }
  config = StudyConfig::ForProtocol("paper");
  config.dt = 0;
  EXPECT_THROW(config.Validate(), InputError);
}

}  // namespace
}  // namespace unveil
