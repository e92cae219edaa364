#pragma once
/// @file
/// unveil-sim's process: the simulated UR5e and camera (SimNode) on an LCM
/// bus, paced in real time (or --speed times it), until t_max, a stop
/// request, or, when asked, the servo's status saying "settled"; with an
/// output folder, the run's record (run.csv, run.json with the parameters
/// the servo published, the images) through the one writer.
///
/// When the machine makes it more than a period late, the schedule slips
/// (simulated time lags the wall clock; late_steps counts it) rather than
/// catching up with a burst of states, which no real robot sends and which
/// overflows the subscribers' 30-message queues.

#include <functional>
#include <optional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "lib/loop/run_metrics.h"
#include "sim/lcm/sim_node.h"

namespace unveil {

struct SimProcessOptions {
  double t_max{30.0};  ///< s of simulated time; +inf: until a stop is requested
  double speed{1.0};   ///< simulated seconds per wall-clock second
  std::optional<std::string> out;  ///< run.csv, run.json, initial.png, final.png there
  bool stop_when_settled{false};
  /// Throws InputError naming the first invalid flag.
  void Validate() const;
};

struct SimProcessResult {
  double time{0.0};         ///< s simulated
  double wall_time_s{0.0};
  long long late_steps{0};  ///< steps that started over a period behind the wall clock
  double max_lag_s{0.0};    ///< the most a step started behind its schedule (s)
  double settled_at{-1.0};  ///< when the servo first said "settled" (s), < 0: never
  double quiet_since{-1.0}; ///< ... and since when its twist was quiet, by its settle detector (s)
  bool have_servo_params{false};
  FinalPose final_pose;
  /// What the arm touched, step by step (SimNodeConfig::account_collisions),
  /// and the steps it held a joint at a limit.
  std::optional<CollisionSummary> collisions;
  std::optional<long long> joint_limit_steps;
};

/// Runs `sim` on `bus` until t_max, `stop_requested()` or settled; calls
/// `each_second` once per simulated second. Throws InputError for an output
/// that cannot be written.
SimProcessResult RunSimProcess(lcm::LCM* bus, SimNode* sim, const SimNodeConfig& config,
                               const SimProcessOptions& options, const std::function<bool()>& stop_requested,
                               const std::function<void()>& each_second = {});

}  // namespace unveil
