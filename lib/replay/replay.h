#pragma once
/// @file
/// Offline replay: recorded frames (PCD clouds or RGB-D frames) through the
/// perception stage and the servo task, one CSV row per frame, so that the
/// controller can be tuned without a robot. The camera does not move in a
/// replay: the ROI centre is fixed in the camera frame.
///
/// Per frame: the cloud (segmented first when the frame is RGB-D) is given
/// to the task (setPoints: v_c2 is computed and held), then the control loop
/// runs for one frame period (control cycles of control_period, v_c1 every
/// cycle), as on the robot with clouds at frame_rate; the row holds the
/// commanded twist at the end of that period and the v_c1 and v_c2 parts.

#include <functional>
#include <iosfwd>
#include <string>

#include <Eigen/Core>

#include "lib/controller/unveil_task.h"
#include "lib/perception/red_segmenter.h"
#include "lib/perception/rgbd_to_cloud.h"

namespace unveil {

struct ReplayConfig {
  std::string input;                 ///< a .pcd, or a folder of .pcd or RGB-D frames
  Eigen::Vector3d roi_center_C{0.0, 0.0, 0.5};  ///< p_r, camera frame (m)
  UnveilTaskParams task{UnveilTaskParams::PaperExperiment()};
  RedSegmentationParams segmentation;
  CloudOptions cloud{0.1, 3.0, 5, 0.0};  ///< for RGB-D frames; stride 5 as the paper
  double frame_rate{15.0};           ///< Hz: clouds per second of control loop
  std::string write_clouds_dir;      ///< when set: the labelled cloud of each frame, as PCD
  bool skip_bad{false};              ///< go on past a bad frame (counted), else stop
  std::string csv_name{"the CSV"};   ///< the output's name, for its error messages
  void Validate() const;
};

/// One frame's outcome, as written to the CSV.
struct ReplayRow {
  int frame{0};  ///< position of the input in name order (skipped inputs count)
  std::string file;
  int n_ooi{0}, n_obstacle{0}, active_pairs{0};
  double min_r_hat{0.0}, theta{0.0};
  Twist twist{Twist::Zero()}, v_c1{Twist::Zero()}, v_c2{Twist::Zero()};
  TaskStatus status{TaskStatus::kOk};
};

struct ReplaySummary {
  int frames{0};   ///< rows written
  int skipped{0};  ///< bad frames skipped (--skip-bad)
  std::string first_error;  ///< the first bad frame's error line, if any
};

/// The CSV header line (no newline).
std::string ReplayCsvHeader();
/// One complete CSV row (no newline).
std::string FormatReplayRow(const ReplayRow& row);

/// Runs the replay, writing the header and one row per good frame to `csv`
/// (each row whole, flushed). A bad frame throws InputError (its one-line
/// message names the file) unless config.skip_bad, in which case it is
/// reported through `on_error` and counted. `on_row` sees each row.
ReplaySummary RunReplay(const ReplayConfig& config, std::ostream* csv,
                        const std::function<void(const std::string&)>& on_error = {},
                        const std::function<void(const ReplayRow&)>& on_row = {});

}  // namespace unveil
