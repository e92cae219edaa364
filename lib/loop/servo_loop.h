#pragma once
/// @file
/// The one servo loop: every closed-loop run of unveil (the paper's study,
/// the vine experiment, the replay of recorded frames) is this function with
/// one robot, one sensor and one controller (lib/loop/robot.h, sensor.h,
/// lib/controller/servo_controller.h).
///
/// Each control step k (t = k · control_period, counted in whole steps so
/// that nothing drifts):
///   1. X_WC from the robot;
///   2. at a frame step (IsFrameStep: frames at camera_rate on average), the
///      sensor's cloud from X_WC goes to the controller (setPoints: v_c2 is
///      computed and held until the next frame), at once or after its
///      latency; no cloud = the end of a recording: the run stops before
///      this step;
///   3. the ROI centre in the camera frame, p_r = X_CW p_r,W, and
///      computeControlLaw(); the twist is commanded to the robot;
///   4. the step's record (StepRecord) to the metrics and to on_step;
///   5. stop at t_max or once settled (the twist's norm below
///      settle_threshold for settle_hold, a step that commands zero for a
///      reason never quiet: the servo node's detector too), the last command
///      not executed; otherwise the robot moves for one control period.
/// The run's duration is when the final quiet stretch began (when it did
/// not settle: t_max, or the time run when the input ended first).

#include <cstdint>
#include <functional>
#include <limits>

#include <Eigen/Geometry>

#include "lib/common/ticks.h"
#include "lib/controller/servo_controller.h"
#include "lib/loop/control_step.h"
#include "lib/loop/robot.h"
#include "lib/loop/run_metrics.h"
#include "lib/loop/safety.h"
#include "lib/loop/sensor.h"
#include "lib/loop/step_record.h"

namespace unveil {

struct ServoLoopConfig {
  double control_period{kControlPeriod};  ///< s: robot and v_c1 (500 Hz)
  /// Hz: clouds; at or above the control rate (+inf), one every step.
  double camera_rate{kCameraRate};
  double t_max{30.0};          ///< s; +inf: until the sensor's recording ends
  double settle_threshold{kSettleThreshold};  ///< ‖V_C‖ below this (m/s and rad/s in one 6-vector) ...
  double settle_hold{kSettleHold};            ///< ... for this long (s): settled
  bool stop_when_settled{true};   ///< false: run to t_max or the end of the input
  /// At t_max: true, the step is run as every other (its command computed
  /// and recorded, not executed: the experiment); false, the loop only
  /// observes at t_max and stops (the paper study's protocol: the final
  /// view is seen, nothing more is commanded, the step is not recorded).
  bool command_at_t_max{true};
  Eigen::Vector3d roi_center_W{Eigen::Vector3d::Zero()};
  /// Cloud latency, as over LCM: frame k, captured at its step from that
  /// step's pose, reaches the controller at the first step at or after its
  /// capture time + L_k, L_k uniform in [latency_min, latency_max] (drawn
  /// from latency_seed and k), and never before the frame ahead of it. 0
  /// (the default): at its own step.
  double latency_min{0.0};  ///< s
  double latency_max{0.0};  ///< s
  std::uint64_t latency_seed{1};
  /// Throws InputError naming the first invalid field.
  void Validate() const;
};

struct ServoLoopResult {
  /// The step the loop stopped at: its record was the last one, except when
  /// the input ended (no cloud for it) or at t_max without command_at_t_max.
  long long steps{0};
  long long frames{0};  ///< clouds given to the controller
  /// Time spent in the controller (wall clock, s): in setPointsAt() (the
  /// per-cloud decision, e.g. v_c2, or mts's and nbv's views) and in all;
  /// and the longest single setPointsAt().
  double frame_time_s{0.0};
  double controller_time_s{0.0};
  double frame_time_max_s{0.0};
  /// Time in the safety filter (wall clock, s): its map updates, and its
  /// per-step filtering.
  double safety_map_time_s{0.0};
  double safety_filter_time_s{0.0};
  bool settled{false};
  bool input_ended{false};  ///< the sensor's recording ended
  double duration{0.0};     ///< s: when the final quiet stretch began; else t_max, or the time run when the input ended
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};  ///< the final camera pose
  FinalPose final_pose;
  RunMetrics metrics;
  double wall_time_s{0.0};
};

/// With `safety`, each cloud the controller takes goes to it too, and the
/// robot gets its twist for the controller's (lib/loop/safety.h).
ServoLoopResult RunServoLoop(const ServoLoopConfig& config, Robot* robot, Sensor* sensor,
                             ServoController* controller,
                             const std::function<void(const StepRecord&)>& on_step = {},
                             SafetyFilter* safety = nullptr);

}  // namespace unveil
