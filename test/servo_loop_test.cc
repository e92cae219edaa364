#include "lib/loop/servo_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "lib/common/check.h"
#include "lib/loop/run_metrics.h"
#include "lib/loop/safety.h"
#include "lib/loop/step_record.h"

namespace unveil {
namespace {

// A robot that moves its camera along x by the commanded v_x, and counts.
class LineRobot final : public Robot {
 public:
  Eigen::Isometry3d X_WC() const override { return X_WC_; }
  void SetVelocity(const Twist& V_C) override {
    V_C_ = V_C;
    commanded.push_back(V_C);
  }
  void Advance(double dt) override {
    X_WC_.translation().x() += V_C_[0] * dt;
    ++advances;
  }
  int advances{0};
  std::vector<Twist> commanded;  // each step's

 private:
  Eigen::Isometry3d X_WC_{Eigen::Isometry3d::Identity()};
  Twist V_C_{Twist::Zero()};
};

// A sensor that records when it was asked; `frames` clouds, then the end.
class CountingSensor final : public Sensor {
 public:
  explicit CountingSensor(int frames) : frames_(frames) {}
  std::optional<ClassifiedCloud> Observe(const Eigen::Isometry3d& X_WC, double t) override {
    if (static_cast<int>(times.size()) == frames_) return std::nullopt;
    times.push_back(t);
    ClassifiedCloud cloud;
    cloud.t = t;
    cloud.X_WC = X_WC;
    return cloud;
  }
  std::vector<double> times;

 private:
  int frames_;
};

// A controller that commands v_x = gain · (x of the ROI centre in the camera
// frame): the camera converges on the ROI exponentially.
class ProportionalController final : public ServoController {
 public:
  void setRoiCenter(const Eigen::Vector3d& p_r_C) override { p_r_C_ = p_r_C; }
  void setPoints(const Points3&, const Points3&) override {
    ++clouds;
    cloud_cycles.push_back(cycles);  // the step it arrived at
  }
  vpColVector computeControlLaw() override {
    twist_.setZero();
    twist_[0] = 2.0 * p_r_C_.x();
    const bool stopped = cycles >= stopped_from && cycles < stopped_to;
    diagnostics_.status = stopped ? TaskStatus::kNoCloud : TaskStatus::kOk;
    if (diagnostics_.status != TaskStatus::kOk) twist_.setZero();
    ++cycles;
    vpColVector V(6);
    for (int i = 0; i < 6; ++i) V[i] = twist_[i];
    return V;
  }
  const Twist& twist() const override { return twist_; }
  const Twist& v_c1() const override { return twist_; }
  const Twist& v_c2() const override { return zero_; }
  const UnveilDiagnostics& diagnostics() const override { return diagnostics_; }
  int clouds{0}, cycles{0};
  int stopped_from{0}, stopped_to{0};  // these cycles stop for a reason (kNoCloud), commanding zero
  std::vector<int> cloud_cycles;

 private:
  Eigen::Vector3d p_r_C_{Eigen::Vector3d::Zero()};
  Twist twist_{Twist::Zero()}, zero_{Twist::Zero()};
  UnveilDiagnostics diagnostics_;
};

ServoLoopConfig Config() {
  ServoLoopConfig config;
  config.control_period = 0.01;
  config.camera_rate = 15.0;
  config.t_max = 10.0;
  config.settle_threshold = 1e-3;
  config.settle_hold = 0.1;
  config.roi_center_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  return config;
}

// Frames come at the camera rate from the step at or after k / rate; the
// controller gets each; the run stops once settled (10 quiet steps), the
// last command not executed; the duration is where the quiet stretch began.
TEST(ServoLoop, FramesAtTheirRateAndSettling) {
  LineRobot robot;
  CountingSensor sensor(1000);
  ProportionalController controller;
  std::vector<StepRecord> steps;
  const ServoLoopResult r =
      RunServoLoop(Config(), &robot, &sensor, &controller, [&](const StepRecord& s) { steps.push_back(s); });
  ASSERT_TRUE(r.settled);
  EXPECT_FALSE(r.input_ended);
  EXPECT_EQ(static_cast<long long>(steps.size()), r.steps + 1);
  EXPECT_EQ(robot.advances, r.steps);  // the last step's command is not executed
  EXPECT_EQ(controller.clouds, r.frames);
  EXPECT_EQ(static_cast<long long>(sensor.times.size()), r.frames);
  // Each step says whether it is the last on its cloud: the next one takes a frame.
  for (std::size_t k = 0; k + 1 < steps.size(); ++k) {
    EXPECT_EQ(steps[k].frame_period_ends, steps[k + 1].new_frame) << k;
  }
  for (std::size_t k = 0; k < sensor.times.size(); ++k) {
    // frame k at the first step at or after k / 15 s
    EXPECT_NEAR(sensor.times[k], std::ceil(k / 15.0 / 0.01 - 1e-9) * 0.01, 1e-12) << k;
  }
  // |v| = 2 (1 − x) = 2 · 0.98^k: quiet (< 1e-3) from step 377 on; settled 10 quiet steps later.
  EXPECT_EQ(r.steps, 386);
  long long first_quiet = -1;
  for (const StepRecord& s : steps) {
    if (s.twist.norm() < 1e-3 && first_quiet < 0) first_quiet = s.step;
    if (s.twist.norm() >= 1e-3) first_quiet = -1;
  }
  EXPECT_EQ(r.steps - first_quiet + 1, 10);
  EXPECT_DOUBLE_EQ(r.duration, first_quiet * 0.01);
  EXPECT_NEAR(r.final_pose.dist_roi, std::abs(1.0 - robot.X_WC().translation().x()), 1e-15);
  EXPECT_EQ(r.metrics.steps, r.steps + 1);
}

// Without settling the run ends at t_max (a record at t = t_max, not moved);
// a recording's end stops it before the step that finds no cloud.
TEST(ServoLoop, TimeLimitAndEndOfInput) {
  ServoLoopConfig config = Config();
  config.settle_threshold = 1e-300;
  config.t_max = 0.5;
  LineRobot robot;
  CountingSensor many(1000);
  ProportionalController controller;
  std::vector<double> times;
  ServoLoopResult r = RunServoLoop(config, &robot, &many, &controller, [&](const StepRecord& s) { times.push_back(s.t); });
  EXPECT_FALSE(r.settled);
  EXPECT_EQ(r.steps, 50);
  EXPECT_DOUBLE_EQ(times.back(), 0.5);
  EXPECT_DOUBLE_EQ(r.duration, 0.5);
  EXPECT_EQ(robot.advances, 50);

  config.t_max = std::numeric_limits<double>::infinity();
  config.stop_when_settled = false;
  LineRobot robot2;
  CountingSensor three(3);
  ProportionalController controller2;
  r = RunServoLoop(config, &robot2, &three, &controller2);
  EXPECT_TRUE(r.input_ended);
  EXPECT_EQ(r.frames, 3);
  // The 4th frame would be due at step ceil(3 / 15 / 0.01) = 20: steps 0..19 ran.
  EXPECT_EQ(controller2.cycles, 20);
  EXPECT_EQ(r.steps, 20);
}

// Cloud latency: each cloud reaches the controller between ceil(min / dt)
// and ceil(max / dt) steps after its capture, in capture order, the draw
// repeatable from the seed and another for another seed; no latency: at
// its own step.
TEST(ServoLoop, LatencyDelaysEachCloud) {
  auto arrivals = [](double latency_min, double latency_max, std::uint64_t seed, std::vector<double>* captured) {
    ServoLoopConfig config = Config();
    config.stop_when_settled = false;
    config.t_max = 3.0;
    config.latency_min = latency_min;
    config.latency_max = latency_max;
    config.latency_seed = seed;
    LineRobot robot;
    CountingSensor sensor(1000);
    ProportionalController controller;
    const ServoLoopResult r = RunServoLoop(config, &robot, &sensor, &controller);
    EXPECT_EQ(r.frames, static_cast<long long>(controller.cloud_cycles.size()));
    *captured = sensor.times;
    return controller.cloud_cycles;
  };
  std::vector<double> captured;
  const std::vector<int> at_once = arrivals(0.0, 0.0, 1, &captured);
  ASSERT_EQ(at_once.size(), captured.size());
  for (std::size_t k = 0; k < at_once.size(); ++k) EXPECT_EQ(at_once[k], std::lround(captured[k] / 0.01)) << k;

  const std::vector<int> late = arrivals(0.03, 0.07, 1, &captured);
  ASSERT_GT(late.size(), 40u);
  std::vector<int> delays;
  for (std::size_t k = 0; k < late.size(); ++k) {
    const int delay = late[k] - static_cast<int>(std::lround(captured[k] / 0.01));
    EXPECT_GE(delay, 3) << k;
    EXPECT_LE(delay, 7) << k;
    if (k > 0) {
      EXPECT_GE(late[k], late[k - 1]) << k;
    }
    delays.push_back(delay);
  }
  EXPECT_GT(*std::max_element(delays.begin(), delays.end()), *std::min_element(delays.begin(), delays.end()));
  EXPECT_EQ(arrivals(0.03, 0.07, 1, &captured), late);
  EXPECT_NE(arrivals(0.03, 0.07, 2, &captured), late);
}

// A filter that always backs the camera away along -x, as from an obstacle
// inside its margin.
class BackingAwayFilter final : public SafetyFilter {
 public:
  void AddCloud(const ClassifiedCloud&) override {}
  void Record(StepRecord* record) const override { record->safety = SafetyStep{Away()}; }
  Twist Filter(const Twist&, const Robot&) override {
    ++calls;
    return Away();
  }
  static Twist Away() { return (Twist() << -0.05, 0, 0, 0, 0, 0).finished(); }
  int calls{0};
};

// The safety seam: each step's twist is the filter's, except where the
// controller stops for a reason (its input stale or invalid), which stays
// zero and is not filtered (as unveil-servo does: test/servo_safety_test.cc).
TEST(ServoLoop, TheFilterGuardsEveryStepButAStopForAReason) {
  ServoLoopConfig config = Config();
  config.stop_when_settled = false;
  config.t_max = 0.5;
  LineRobot robot;
  CountingSensor sensor(1000);
  ProportionalController controller;
  controller.stopped_from = 20;  // after 20 filtered steps, 10 stopped ones, then filtered again
  controller.stopped_to = 30;
  BackingAwayFilter filter;
  std::vector<bool> filtered;  // each step's record carries the filter's figures
  RunServoLoop(config, &robot, &sensor, &controller, [&](const StepRecord& s) { filtered.push_back(s.safety.has_value()); },
               &filter);
  ASSERT_EQ(robot.commanded.size(), 51u);
  ASSERT_EQ(filtered.size(), 51u);
  for (std::size_t k = 0; k < robot.commanded.size(); ++k) {
    const bool stopped = k >= 20 && k < 30;
    EXPECT_EQ(robot.commanded[k], stopped ? Twist::Zero() : BackingAwayFilter::Away()) << k;
    EXPECT_EQ(filtered[k], !stopped) << k;  // a stopped step has no filter figures, not the last step's
  }
  EXPECT_EQ(filter.calls, 41);
}

TEST(ServoLoop, ConfigValidation) {
  ServoLoopConfig config = Config();
  config.control_period = 0.0;
  EXPECT_THROW(config.Validate(), InputError);
  config = Config();
  config.latency_min = 0.05;
  config.latency_max = 0.03;
  EXPECT_THROW(config.Validate(), InputError);
  config = Config();
  config.roi_center_W.x() = std::nan("");
  EXPECT_THROW(config.Validate(), InputError);
}

// The run's path, roll and nearest obstacle: the camera moves 3 cm and turns
// 0.1 rad about its optical axis each step, then turns back; the clouds
// showed an obstacle point 0.3 m, then 0.2 m away.
TEST(RunMetrics, PathRollAndNearestObstacle) {
  RunMetrics metrics;
  StepRecord record;
  const Eigen::Isometry3d X_0 = Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX());
  for (int k = 0; k < 10; ++k) {
    const int turn = k < 6 ? k : 10 - k;  // 0..5 then back to 4
    record.X_WC = X_0 * Eigen::Translation3d(0.03 * k, 0, 0) * Eigen::AngleAxisd(0.1 * turn, Eigen::Vector3d::UnitZ());
    record.diagnostics.nearest_obstacle = k < 5 ? 0.3 : 0.2;
    metrics.Add(record);
  }
  EXPECT_NEAR(metrics.path_length, 9 * 0.03, 1e-12);
  EXPECT_NEAR(metrics.max_roll_change, 0.5, 1e-12);
  EXPECT_EQ(metrics.nearest_obstacle, 0.2);
  EXPECT_EQ(RunMetrics().nearest_obstacle, std::numeric_limits<double>::infinity());
}

// Time to unveil: the first step whose record says unveiled; none when no
// step did (or the sensor does not know).
TEST(RunMetrics, TimeToUnveil) {
  RunMetrics metrics;
  StepRecord record;
  for (int k = 0; k < 10; ++k) {
    record.t = 0.1 * k;
    record.unveiled = k == 4 || k == 7;
    if (k == 2) record.unveiled.reset();
    metrics.Add(record);
  }
  ASSERT_TRUE(metrics.time_to_unveil.has_value());
  EXPECT_DOUBLE_EQ(*metrics.time_to_unveil, 0.4);
  EXPECT_FALSE(RunMetrics().time_to_unveil.has_value());
}

}  // namespace
}  // namespace unveil
