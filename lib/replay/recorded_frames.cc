#include "lib/replay/recorded_frames.h"

#include <filesystem>

#include "lib/common/check.h"
#include "lib/loop/step_record.h"
#include "lib/perception/pcd_file.h"
#include "lib/perception/rgbd_frame_file.h"

namespace unveil {
namespace {

// The labelled cloud of one input: read, or segmented and converted.
LabelledCloudPtr MakeCloud(const ReplayInput& input, const RecordedFramesOptions& options) {
  if (input.is_pcd) return LoadLabelledPcd(input.pcd);
  const RgbdFrame frame = LoadRgbdFrame(input.rgbd);
  const cv::Mat mask = Segment(frame.bgr, options.segmentation);
  return RgbdToCloud(frame.bgr, frame.depth, mask, frame.intrinsics, options.cloud);
}

}  // namespace

RecordedFrames::RecordedFrames(std::vector<ReplayInput> inputs, RecordedFramesOptions options)
    : inputs_(std::move(inputs)), options_(std::move(options)) {
  if (!options_.write_clouds_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(options_.write_clouds_dir, error);
    UNVEIL_THROW_UNLESS(!error, "--write-clouds: cannot create '" << options_.write_clouds_dir
                                                                   << "': " << error.message());
  }
}

std::optional<ClassifiedCloud> RecordedFrames::Observe(const Eigen::Isometry3d& X_WC, double t) {
  for (; next_ < inputs_.size(); ++next_) {
    const ReplayInput& input = inputs_[next_];
    LabelledCloudPtr cloud;
    try {
      cloud = MakeCloud(input, options_);
    } catch (const InputError& e) {
      if (!options_.skip_bad) throw;
      ++skipped_;
      if (first_error_.empty()) first_error_ = e.what();
      if (options_.on_error) options_.on_error(e.what());
      continue;
    }
    // An output that cannot be written is not a bad frame: it always stops.
    if (!options_.write_clouds_dir.empty()) {
      SaveLabelledPcd(options_.write_clouds_dir + "/" + input.name + ".pcd", *cloud, PcdFormat::kBinary);
    }
    ClassifiedPoints points = SplitByLabel(*cloud);
    current_ = static_cast<int>(next_++);
    return ClassifiedCloud(t, X_WC, std::move(points.ooi_C), std::move(points.obstacle_C));
  }
  return std::nullopt;
}

void RecordedFrames::Record(StepRecord* record) const {
  if (current_ < 0) return;
  record->frame = current_;
  record->file = inputs_[static_cast<std::size_t>(current_)].name;
}

}  // namespace unveil
