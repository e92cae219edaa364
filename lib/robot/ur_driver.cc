#include "lib/robot/ur_driver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lib/common/check.h"

namespace unveil {

std::string UrSafetyModeName(int safety_mode) {
  switch (safety_mode) {
    case kUrSafetyNormal: return "normal";
    case kUrSafetyReduced: return "reduced";
    case kUrSafetyProtectiveStop: return "protective stop";
    case kUrSafetyRecovery: return "recovery";
    case kUrSafetySafeguardStop: return "safeguard stop";
    case kUrSafetySystemEmergencyStop: return "system emergency stop";
    case kUrSafetyRobotEmergencyStop: return "robot emergency stop";
    case kUrSafetyViolation: return "safety violation";
    case kUrSafetyFault: return "safety fault";
    default: return "safety mode " + std::to_string(safety_mode);
  }
}

void UrDriverConfig::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(command_timeout) && command_timeout >= 0.0 && command_timeout <= 1.0,
                      "--command-timeout must be in [0, 1] s, got " << command_timeout);
  UNVEIL_THROW_UNLESS(std::isfinite(max_joint_speed) && max_joint_speed > 0.0 && max_joint_speed <= M_PI,
                      "--max-joint-speed must be in (0, pi] rad/s (the UR5e's limit is pi), got " << max_joint_speed);
}

namespace {

// The model with the driver's speed limit, once the settings are checked.
Ur5eModel WithSpeedLimit(Ur5eModel model, const UrDriverConfig& config) {
  config.Validate();
  model.max_joint_speed = std::min(model.max_joint_speed, config.max_joint_speed);
  return model;
}

}  // namespace

UrDriver::UrDriver(const Ur5eModel& model, const UrDriverConfig& config)
    : model_(WithSpeedLimit(model, config)), watchdog_(std::llround(config.command_timeout * 1e6)) {}

void UrDriver::Count(TwistVerdict verdict) {
  switch (verdict) {
    case TwistVerdict::kAccepted: ++counters_.twists; break;
    case TwistVerdict::kInvalid: ++counters_.bad_twists; break;
    case TwistVerdict::kStale: ++counters_.stale_twists; break;
  }
}

UrCommand UrDriver::Step(const UrState& state) {
  ++counters_.states;
  UrCommand command;
  command.state_utime = state.utime;
  const auto stop = [&](UrDriverMode mode, std::string reason) {
    mode_ = mode;
    if (!reason.empty()) reason_ = std::move(reason);
    command.mode = mode;
    ++counters_.stopped_steps;
    return command;
  };
  if (!state.q.allFinite() || !state.qdot.allFinite() || (have_state_ && state.utime <= now_us_)) {
    ++counters_.bad_states;
    if (mode_ == UrDriverMode::kHalted) return stop(UrDriverMode::kHalted, "");
    char why[160];
    std::snprintf(why, sizeof(why), "a state that cannot be a measurement (utime %lld after %lld, %s)",
                  static_cast<long long>(state.utime), static_cast<long long>(now_us_),
                  state.q.allFinite() && state.qdot.allFinite() ? "finite" : "a value not finite");
    return stop(UrDriverMode::kStopped, why);
  }
  // The robot's clock, which twists are judged by, runs on while halted.
  now_us_ = state.utime;
  have_state_ = true;
  if (mode_ == UrDriverMode::kHalted) return stop(UrDriverMode::kHalted, "");
  if (state.safety_mode != kUrSafetyNormal && state.safety_mode != kUrSafetyReduced) {
    return stop(UrDriverMode::kHalted, "halted by the arm's " + UrSafetyModeName(state.safety_mode) + " (safety mode " +
                                           std::to_string(state.safety_mode) +
                                           "): clear it on the pendant, then restart unveil-ur");
  }
  if (state.robot_mode != kUrRobotModeRunning) {
    return stop(UrDriverMode::kHalted, "halted: the arm is not running (robot mode " +
                                           std::to_string(state.robot_mode) + ", running is " +
                                           std::to_string(kUrRobotModeRunning) + "): restart unveil-ur");
  }
  if (watchdog_.Stopped(now_us_)) {
    return stop(UrDriverMode::kStopped, watchdog_.accepted_us() ? "no valid twist within the command timeout"
                                                                : "no twist yet");
  }
  command.joints = ComputeJointVelocity(model_, state.q, watchdog_.Command(now_us_));
  if (!command.joints.qdot.allFinite()) return stop(UrDriverMode::kStopped, "joint speeds not finite");
  command.speed = true;
  command.qdot = command.joints.qdot;
  command.mode = mode_ = UrDriverMode::kMoving;
  reason_.clear();
  return command;
}

}  // namespace unveil
