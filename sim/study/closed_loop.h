#pragma once
/// @file
/// The paper's experiment in simulation, in one process, through the real
/// pipeline: the servo loop (lib/loop/servo_loop.h) with the simulated UR5e
/// (sim/ur5e_robot), the ray-cast camera and red segmentation
/// (sim/camera_sensor) and the servo task: frames at 15 Hz (v_c2 held
/// between them), the arm at 500 Hz (v_c1 every cycle), until the motion
/// settles or a time limit.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/controller/unveil_task.h"
#include "lib/loop/servo_loop.h"
#include "lib/perception/segmentation.h"
#include "lib/safety/safety_filter.h"
#include "lib/safety/safety_flags.h"
#include "sim/camera_sensor.h"
#include "sim/perception_faults.h"
#include "sim/scene_file.h"

namespace unveil {

struct ClosedLoopConfig {
  SceneDescription scene;
  UnveilTaskParams task{UnveilTaskParams::PaperExperiment()};  ///< roi_radius from the scene
  SegmentationParams segmentation{SimulatedCameraSegmentation()};
  double camera_rate{kCameraRate};          ///< Hz
  double control_rate{1.0 / kControlPeriod};  ///< Hz (robot, v_c1)
  double t_max{30.0};         ///< s
  double settle_threshold{kSettleThreshold};  ///< ‖V_C‖ below this (m/s and rad/s) ...
  double settle_hold{kSettleHold};            ///< ... for this long (s): settled
  /// A real camera's and segmentation's faults (vine-noisy), and the
  /// clouds' latency (ServoLoopConfig::latency_min, latency_max; the seed is
  /// faults.seed).
  PerceptionFaults faults;
  double latency_min{0.0}, latency_max{0.0};  ///< s
  /// The cloud's depth cleaning (lib/perception/depth_cleaning.h; off by default).
  DepthCleaning depth_cleaning;
  /// When set, the camera judges each frame unveiled (CameraSensor::
  /// JudgeUnveiling) at this ratio: the run's time to unveil, and the
  /// first and last frames' unoccluded_ooi_px.
  std::optional<double> unveiled_ratio;
  /// The collision accounting (StepRecord::contact, RunMetrics::collisions):
  /// the arm's bodies (the scene's tool) against the scene, every step.
  bool account_collisions{true};
  /// The safety filter between the controller and the arm
  /// (lib/safety/safety_filter.h: its map from the camera's clouds, its
  /// bodies the scene's); none: off. Its speed limits are the task's, its
  /// blind zone the camera's (minimum depth, field of view).
  std::optional<SafetyParams> safety;
  void Validate() const;
  /// The task's parameters as run: the scene's ROI radius, the control period.
  UnveilTaskParams TaskParams() const;
  /// The servo loop's configuration.
  ServoLoopConfig LoopConfig() const;
};

struct ClosedLoopResult {
  ObservedFrame first, last;  ///< the first and the last camera frame of the run
  ServoLoopResult loop;       ///< what the loop reports: duration, settled, final pose, metrics
  /// The arm's moving bodies, in the order of the collision accounting
  /// (empty without it).
  std::vector<std::string> body_names;
};

ClosedLoopResult RunClosedLoop(const ClosedLoopConfig& config,
                               const std::function<void(const StepRecord&)>& on_step = {});

}  // namespace unveil
