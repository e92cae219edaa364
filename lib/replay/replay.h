#pragma once
/// @file
/// Offline replay: recorded frames (PCD clouds or RGB-D frames) through the
/// perception stage and the servo task, one CSV row per frame, so that the
/// controller can be tuned without a robot. It is the servo loop
/// (lib/loop/servo_loop.h) with the recorded frames as its sensor
/// (RecordedFrames) and a camera that does not move (StaticCamera): the ROI
/// centre is fixed in the camera frame.
///
/// Per frame: the cloud (segmented first when the frame is RGB-D) is given
/// to the task (setPoints: v_c2 is computed and held), then the loop runs
/// for one frame period, round(1 / (frame_rate · control_period)) control
/// cycles (v_c1 every cycle), as on the robot with clouds at frame_rate; the
/// row holds the record of the period's last cycle: the commanded twist at
/// its end and its v_c1 and v_c2 parts.

#include <functional>
#include <iosfwd>
#include <string>

#include <Eigen/Core>

#include "lib/controller/unveil_task.h"
#include "lib/loop/step_record.h"
#include "lib/perception/segmentation.h"
#include "lib/loop/control_step.h"
#include "lib/perception/rgbd_to_cloud.h"

namespace unveil {

struct ReplayConfig {
  std::string input;                 ///< a .pcd, or a folder of .pcd or RGB-D frames
  Eigen::Vector3d roi_center_C{0.0, 0.0, 0.5};  ///< p_r, camera frame (m)
  UnveilTaskParams task{UnveilTaskParams::PaperExperiment()};
  SegmentationParams segmentation;
  CloudOptions cloud = [] {  ///< for RGB-D frames; the paper's stride
    CloudOptions c;
    c.stride = kPaperStride;
    return c;
  }();
  double frame_rate{kCameraRate};    ///< Hz: clouds per second of control loop
  std::string write_clouds_dir;      ///< when set: the labelled cloud of each frame, as PCD
  bool skip_bad{false};              ///< go on past a bad frame (counted), else stop
  std::string csv_name{"the CSV"};   ///< the output's name, for its error messages
  void Validate() const;
};

struct ReplaySummary {
  int frames{0};   ///< rows written
  int skipped{0};  ///< bad frames skipped (--skip-bad)
  std::string first_error;  ///< the first bad frame's error line, if any
};

/// Runs the replay, writing the header and one row per good frame to `csv`
/// (ReplayCsvColumns(), each row whole, flushed). A bad frame throws
/// InputError (its one-line message names the file) unless config.skip_bad,
/// in which case it is reported through `on_error` and counted. `on_row`
/// sees each row's record.
ReplaySummary RunReplay(const ReplayConfig& config, std::ostream* csv,
                        const std::function<void(const std::string&)>& on_error = {},
                        const std::function<void(const StepRecord&)>& on_row = {});

}  // namespace unveil
