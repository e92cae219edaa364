#pragma once
/// @file
/// The paper's experiment in simulation, in one process, through the real
/// pipeline: the ray-cast camera renders the scene at 15 Hz, the red
/// segmentation classifies the image, the labelled cloud feeds the servo
/// task (v_c2 held between frames), and the UR5e follows the task's twist at
/// 500 Hz (v_c1 every cycle), until the motion settles or a time limit.

#include <functional>
#include <string>

#include <opencv2/core/mat.hpp>

#include "lib/controller/unveil_task.h"
#include "lib/perception/red_segmenter.h"
#include "sim/raycast_camera.h"
#include "sim/scene_file.h"
#include "sim/ur5e.h"

namespace unveil {

struct ClosedLoopConfig {
  SceneDescription scene;
  UnveilTaskParams task{UnveilTaskParams::PaperExperiment()};  ///< roi_radius from the scene
  /// The thresholds of data/params/red_segmentation_sim.yaml: the camera
  /// renders every stride-th pixel, where the 8 mm stalk is ~2 pixels wide,
  /// so no opening (it would erase it) and blobs of 2 pixels are kept.
  RedSegmentationParams segmentation{8, 172, 120, 50, 1, 3, 2};
  double camera_rate{15.0};   ///< Hz
  double control_rate{500.0}; ///< Hz (robot, v_c1)
  double t_max{30.0};         ///< s
  double settle_threshold{2e-3};  ///< ‖V_C‖ below this (m/s and rad/s) ...
  double settle_hold{1.0};        ///< ... for this long (s): settled
  void Validate() const;
};

/// One control step, for the time series.
struct ClosedLoopStep {
  double t;
  const Joints& q;
  const JointCommand& joints;  ///< what the arm does with the twist this step
  const Eigen::Isometry3d& X_WC;
  const UnveilTask& task;
  double dist_roi;      ///< ‖p_r‖ (m)
  bool new_frame;       ///< a camera frame arrived at this step
  int visible_ooi_px;   ///< ground truth: OOI pixels in the last frame
  int segmented_ooi_px; ///< OOI pixels the segmentation found in the last frame
};

/// A camera frame with what the perception made of it.
struct ObservedFrame {
  double t{0.0};
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};  ///< where it was taken
  RenderedFrame frame;
  cv::Mat segmentation;  ///< CV_8UC1 mask
  int n_ooi{0}, n_obstacle{0};
};

/// True when control step `step` takes a camera frame: frame k is taken at the
/// first step at or after k / camera_rate, so frames come at the camera rate
/// on average (15 Hz at 500 Hz: every 33 or 34 steps).
bool IsFrameStep(long long step, double camera_rate, double control_rate);

/// Renders the view from X_WC, segments it and converts it to the two point
/// sets (camera frame) of the servo task.
ObservedFrame ObserveScene(RaycastCamera* camera, const Eigen::Isometry3d& X_WC,
                           const RedSegmentationParams& segmentation, double t, Points3* ooi,
                           Points3* obstacles);

struct ClosedLoopResult {
  ObservedFrame first, last;  ///< the first and the last camera frame of the run
  double duration{0.0};   ///< s; t_max when unsettled
  bool settled{false};
  double final_dist_roi{0.0}, final_theta{0.0};
  int frames{0}, steps{0};
  double wall_time_s{0.0};
};

ClosedLoopResult RunClosedLoop(const ClosedLoopConfig& config,
                               const std::function<void(const ClosedLoopStep&)>& on_step = {});

/// One row of run.csv, from whichever loop ran (in-process or over LCM).
struct RunRow {
  double t{0.0};
  Joints q{Joints::Zero()};
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};
  int n_ooi{0}, n_obstacle{0}, active_pairs{0};
  double dist_roi{0.0}, theta{0.0};
  double min_r_hat{0.0};  ///< +∞: no ray near an obstacle
  Twist twist{Twist::Zero()};
  int visible_ooi_px{0}, segmented_ooi_px{0};
  bool new_frame{false};
  std::string status{"ok"};
  JointCommand joints;
};
RunRow RowOf(const ClosedLoopStep& step);

/// The run's outputs in `dir`: run.csv (one row per control step), run.json
/// (parameters, scene, mount, summary), initial.png and final.png (the camera
/// images with the segmented OOI drawn over them).
class RunWriter {
 public:
  explicit RunWriter(const std::string& dir);
  ~RunWriter();
  void Row(const ClosedLoopStep& step) { Row(RowOf(step)); }
  void Row(const RunRow& row);
  void Finish(const ClosedLoopConfig& config, const ClosedLoopResult& result);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace unveil
