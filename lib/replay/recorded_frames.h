#pragma once
/// @file
/// Recorded frames behind the sensor interface of the servo loop: PCD clouds
/// or RGB-D frames (segmented, then converted), one per camera frame, in
/// name order; the end of the recording ends the run. The camera pose a
/// frame is asked for is ignored: a recording is what it is.

#include <functional>
#include <string>
#include <vector>

#include "lib/loop/sensor.h"
#include "lib/perception/labelled_cloud.h"
#include "lib/perception/segmentation.h"
#include "lib/perception/replay_inputs.h"
#include "lib/perception/rgbd_to_cloud.h"

namespace unveil {

struct RecordedFramesOptions {
  SegmentationParams segmentation;  ///< for RGB-D frames
  CloudOptions cloud;                  ///< for RGB-D frames
  std::string write_clouds_dir;        ///< when set: each frame's labelled cloud, as PCD
  bool skip_bad{false};                ///< go on past a bad frame (counted), else throw
  /// Sees the one-line error of each bad frame skipped.
  std::function<void(const std::string&)> on_error;
};

class RecordedFrames final : public Sensor {
 public:
  RecordedFrames(std::vector<ReplayInput> inputs, RecordedFramesOptions options);
  /// The next good input's cloud, or nullopt after the last one. A bad frame
  /// throws InputError (its one line names the file) unless skip_bad; an
  /// output that cannot be written always throws.
  std::optional<ClassifiedCloud> Observe(const Eigen::Isometry3d& X_WC, double t) override;
  /// frame (the input's position, skipped inputs counted) and file (its name).
  void Record(StepRecord* record) const override;
  int skipped() const { return skipped_; }
  const std::string& first_error() const { return first_error_; }

 private:
  std::vector<ReplayInput> inputs_;
  RecordedFramesOptions options_;
  std::size_t next_{0};
  int current_{-1};
  int skipped_{0};
  std::string first_error_;
};

}  // namespace unveil
