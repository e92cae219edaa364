#include "lib/replay/replay.h"

#include <cmath>
#include <filesystem>
#include <ostream>

#include "lib/common/check.h"
#include "lib/common/ticks.h"
#include "lib/loop/servo_loop.h"
#include "lib/perception/replay_inputs.h"
#include "lib/replay/recorded_frames.h"

namespace unveil {

void ReplayConfig::Validate() const {
  UNVEIL_THROW_UNLESS(roi_center_C.allFinite(),
                      "--roi must be finite, got " << roi_center_C.transpose());
  UNVEIL_THROW_UNLESS(std::isfinite(frame_rate) && frame_rate >= 0.1 && frame_rate <= 1000.0,
                      "--frame-rate must be in [0.1, 1000] Hz, got " << frame_rate);
  if (!write_clouds_dir.empty()) {
    UNVEIL_THROW_UNLESS(!std::filesystem::exists(write_clouds_dir) ||
                            std::filesystem::is_directory(write_clouds_dir),
                        "--write-clouds: '" << write_clouds_dir << "' exists and is not a folder");
  }
  task.Validate();
  segmentation.Validate();
  cloud.Validate();
}

ReplaySummary RunReplay(const ReplayConfig& config, std::ostream* csv,
                        const std::function<void(const std::string&)>& on_error,
                        const std::function<void(const StepRecord&)>& on_row) {
  config.Validate();
  RecordedFramesOptions options;
  options.segmentation = config.segmentation;
  options.cloud = config.cloud;
  options.write_clouds_dir = config.write_clouds_dir;
  options.skip_bad = config.skip_bad;
  options.on_error = on_error;
  RecordedFrames frames(ListReplayInputs(config.input), options);
  StaticCamera camera;  // at the world origin: the ROI's world and camera coordinates agree
  UnveilTask task(config.task);

  const int cycles_per_frame =
      static_cast<int>(std::max(1LL, NearestPeriods(1.0 / config.frame_rate, config.task.control_period)));
  ServoLoopConfig loop;
  loop.control_period = config.task.control_period;
  loop.camera_rate = 1.0 / (cycles_per_frame * config.task.control_period);  // a frame every cycles_per_frame
  loop.t_max = std::numeric_limits<double>::infinity();  // until the last frame's period ends
  loop.stop_when_settled = false;
  loop.roi_center_W = config.roi_center_C;

  CsvTableWriter<StepRecord> writer(csv, StepFieldsWithOwn(ReplayCsvColumns(), config.task.controller), config.csv_name);
  ReplaySummary summary;
  RunServoLoop(loop, &camera, &frames, &task, [&](const StepRecord& step) {
    // The last cycle of a frame's period: its row, written before the next
    // frame is read (so that a bad next frame leaves this row complete).
    if (!step.frame_period_ends) return;
    writer.Write(step);
    ++summary.frames;
    if (on_row) on_row(step);
  });
  summary.skipped = frames.skipped();
  summary.first_error = frames.first_error();
  UNVEIL_THROW_UNLESS(summary.frames > 0, config.input << ": no frame could be replayed ("
                                                       << summary.skipped << " skipped)");
  return summary;
}

}  // namespace unveil
