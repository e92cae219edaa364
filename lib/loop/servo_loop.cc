#include "lib/loop/servo_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>

#include "lib/common/check.h"
#include "lib/loop/control_step.h"

namespace unveil {

void ServoLoopConfig::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(control_period) && control_period > 0.0 && control_period <= 0.1,
                      "the control period must be in (0, 0.1] s, got " << control_period);
  UNVEIL_THROW_UNLESS(camera_rate > 0.0, "--camera-rate must be > 0, got " << camera_rate);
  UNVEIL_THROW_UNLESS(t_max >= control_period && (std::isinf(t_max) || t_max <= 3600.0),
                      "--t-max must be in [" << control_period << ", 3600] s (a control period at least), got "
                                             << t_max);
  UNVEIL_THROW_UNLESS(std::isfinite(settle_threshold) && settle_threshold > 0.0,
                      "--settle-threshold must be > 0, got " << settle_threshold);
  UNVEIL_THROW_UNLESS(std::isfinite(settle_hold) && settle_hold >= 0.0,
                      "--settle-hold must be >= 0 s, got " << settle_hold);
  UNVEIL_THROW_UNLESS(roi_center_W.allFinite(), "the ROI centre must be finite, got " << roi_center_W.transpose());
  UNVEIL_THROW_UNLESS(std::isfinite(latency_min) && std::isfinite(latency_max) && latency_min >= 0.0 &&
                          latency_max >= latency_min && latency_max <= 10.0,
                      "the cloud latency must be 0 <= min <= max <= 10 s, got [" << latency_min << ", "
                                                                               << latency_max << "]");
}

namespace {

// A uniform number in [0, 1) from (seed, k): splitmix64's finaliser.
double Uniform01(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + k + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace

ServoLoopResult RunServoLoop(const ServoLoopConfig& config, Robot* robot, Sensor* sensor,
                             ServoController* controller,
                             const std::function<void(const StepRecord&)>& on_step, SafetyFilter* safety) {
  config.Validate();
  const auto wall_start = std::chrono::steady_clock::now();
  const double dt = config.control_period;
  const double control_rate = 1.0 / dt;
  const long long max_steps = std::isinf(config.t_max)
                                  ? std::numeric_limits<long long>::max()
                                  : WholePeriods(config.t_max, dt);
  ControlStep control(config.roi_center_W, config.settle_threshold, config.settle_hold, dt);

  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  ServoLoopResult result;
  StepRecord record;
  const bool delayed = config.latency_max > 0.0;
  std::deque<std::pair<long long, ClassifiedCloud>> in_flight;  // (step it arrives at, cloud)
  long long captured = 0;
  long long step = 0;
  for (;; ++step) {
    record.step = step;
    record.t = step * dt;
    record.X_WC = robot->X_WC();
    record.new_frame = false;
    record.frame_period_ends = IsFrameStep(step + 1, config.camera_rate, control_rate);
    if (IsFrameStep(step, config.camera_rate, control_rate)) {
      std::optional<ClassifiedCloud> cloud = sensor->Observe(record.X_WC, record.t);
      if (!cloud) {
        result.input_ended = true;
        break;
      }
      long long arrival = step;
      if (delayed) {
        const double latency = config.latency_min + (config.latency_max - config.latency_min) *
                                                        Uniform01(config.latency_seed, static_cast<std::uint64_t>(captured));
        arrival = step + PeriodsToCover(latency, dt);
        if (!in_flight.empty()) arrival = std::max(arrival, in_flight.back().first);
      }
      ++captured;
      in_flight.emplace_back(arrival, std::move(*cloud));
    }
    while (!in_flight.empty() && in_flight.front().first <= step) {
      const auto start = Clock::now();
      ControlStep::TakeCloud(in_flight.front().second, controller);
      const double took = seconds_since(start);
      if (safety) {
        const auto map_start = Clock::now();
        safety->AddCloud(in_flight.front().second);
        result.safety_map_time_s += seconds_since(map_start);
      }
      result.frame_time_s += took;
      result.controller_time_s += took;
      result.frame_time_max_s = std::max(result.frame_time_max_s, took);
      record.new_frame = true;
      ++result.frames;
      in_flight.pop_front();
    }
    if (step == max_steps && !config.command_at_t_max) break;
    const auto start = Clock::now();
    // The last step (t_max) and a run that does not stop when settled are
    // not judged: such a run has not settled.
    const bool judged = config.stop_when_settled && step != max_steps;
    const bool settled = control.Command(step, record.X_WC, controller, &record, judged);
    result.controller_time_s += seconds_since(start);
    // A stop for a reason (the controller's input stale or invalid) stays
    // zero, as in unveil-servo: the filter does not move the arm on a map
    // as old as a cloud the controller no longer trusts.
    if (safety && controller->diagnostics().status == TaskStatus::kOk) {
      const auto filter_start = Clock::now();
      const Twist safe = safety->Filter(controller->twist(), *robot);
      result.safety_filter_time_s += seconds_since(filter_start);
      robot->SetVelocity(safe);
      safety->Record(&record);
    } else {
      robot->SetVelocity(controller->twist());
      record.safety.reset();  // not filtered: the step has no filter figures (not the last step's)
    }
    robot->Record(&record);
    sensor->Record(&record);
    result.metrics.Add(record);
    if (on_step) on_step(record);
    if (step == max_steps || (judged && settled)) break;
    robot->Advance(dt);
  }
  result.steps = step;
  result.settled = control.settle().settled();
  result.duration = result.settled ? control.settle().quiet_since() * dt
                                   : (result.input_ended || std::isinf(config.t_max) ? step * dt : config.t_max);
  result.X_WC = robot->X_WC();
  result.final_pose = ComputeFinalPose(result.X_WC, config.roi_center_W);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace unveil
