#pragma once
/// @file
/// What unveil's UR5e driver (unveil-ur) decides each control period, with
/// no transport inside: from the arm's state, as UR's RTDE interface reports
/// it, and the servo's latest twist, the joint speeds to send with speedJ, or
/// a stop (speedStop). Twists become joint speeds by the code that moves the
/// simulated arm (ComputeJointVelocity: damped least squares, the joint
/// position limits, the joint speed limit), under the simulator's rule for
/// stale and invalid twists (CommandWatchdog).
///
/// The arm halts for good (until the driver is restarted) at the first state
/// that is not running in a normal or reduced safety mode: a protective,
/// safeguard or emergency stop, a fault, the arm powered down. The operator
/// clears the cause on the pendant and restarts the driver; nothing resumes
/// by itself. A state that cannot be a measurement (a value not finite, its
/// time not after the last one's) stops the arm for that period.

#include <cstdint>
#include <string>

#include "lib/robot/command_watchdog.h"
#include "lib/robot/ur5e.h"

namespace unveil {

/// UR's RTDE safety_mode values the driver names (UR's RTDE guide).
enum UrSafetyMode : int {
  kUrSafetyNormal = 1,
  kUrSafetyReduced = 2,
  kUrSafetyProtectiveStop = 3,
  kUrSafetyRecovery = 4,
  kUrSafetySafeguardStop = 5,
  kUrSafetySystemEmergencyStop = 6,
  kUrSafetyRobotEmergencyStop = 7,
  kUrSafetyViolation = 8,
  kUrSafetyFault = 9,
};
/// UR's RTDE robot_mode while a program runs the arm.
inline constexpr int kUrRobotModeRunning = 7;

/// "protective stop", "robot emergency stop", ... ("safety mode 42" for another value).
std::string UrSafetyModeName(int safety_mode);

struct UrDriverConfig {
  double command_timeout{0.1};  ///< s without an accepted twist: stop (the simulator's)
  /// rad/s, every joint: ComputeJointVelocity scales q̇ as a whole to it
  /// (the UR5e's own limit is π; a first run on a real arm wants less).
  double max_joint_speed{1.0};
  /// Throws InputError naming the first invalid field.
  void Validate() const;
};

/// One RTDE receive sample.
struct UrState {
  std::int64_t utime{0};  ///< when it was received (µs, the host's clock: the cameras' too)
  Joints q{Joints::Zero()};
  Joints qdot{Joints::Zero()};
  int safety_mode{kUrSafetyNormal};
  int robot_mode{kUrRobotModeRunning};
};

enum class UrDriverMode { kMoving, kStopped, kHalted };

/// What to send for one state.
struct UrCommand {
  std::int64_t state_utime{0};  ///< the state it answers
  bool speed{false};            ///< true: speedJ(qdot); false: speedStop
  Joints qdot{Joints::Zero()};
  UrDriverMode mode{UrDriverMode::kStopped};
  JointCommand joints;          ///< what ComputeJointVelocity made of the twist (speed only)
};

struct UrDriverCounters {
  long long states{0}, bad_states{0}, twists{0}, bad_twists{0}, stale_twists{0}, stopped_steps{0};
};

class UrDriver {
 public:
  /// `model`: the cell's arm (its base, the camera's mount); its joint speed
  /// limit lowered to config.max_joint_speed.
  UrDriver(const Ur5eModel& model, const UrDriverConfig& config);

  /// A twist message's verdict (ReceiveTwist(), or Offer() of the watchdog)
  /// counted; the clock is the last state's.
  CommandWatchdog* watchdog() { return &watchdog_; }
  void Count(TwistVerdict verdict);
  /// The robot's clock: the last state's utime (0 before the first).
  std::int64_t now_us() const { return now_us_; }

  /// The command for `state`, which becomes the robot's clock.
  UrCommand Step(const UrState& state);

  UrDriverMode mode() const { return mode_; }
  /// Why the arm is halted or stopped ("" while it moves).
  const std::string& reason() const { return reason_; }
  const UrDriverCounters& counters() const { return counters_; }
  const Ur5eModel& model() const { return model_; }

 private:
  Ur5eModel model_;
  CommandWatchdog watchdog_;
  std::int64_t now_us_{0};
  bool have_state_{false};
  UrDriverMode mode_{UrDriverMode::kStopped};
  std::string reason_{"no twist yet"};
  UrDriverCounters counters_;
};

}  // namespace unveil
