#include "lib/replay/replay.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "lib/common/check.h"
#include "lib/perception/cloud_io.h"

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

std::string ReplayCsvHeader() {
  return "frame,file,n_ooi,n_obstacle,active_pairs,min_r_hat,theta,vx,vy,vz,wx,wy,wz,"
         "v_c1_vx,v_c1_vy,v_c1_vz,v_c1_wx,v_c1_wy,v_c1_wz,"
         "v_c2_vx,v_c2_vy,v_c2_vz,v_c2_wx,v_c2_wy,v_c2_wz,status";
}

std::string FormatReplayRow(const ReplayRow& row) {
  std::ostringstream out;
  out << std::setprecision(17);
  std::string file = row.file;  // quoted when it holds a comma or a quote
  if (file.find_first_of(",\"\n\r") != std::string::npos) {
    std::string quoted = "\"";
    for (char c : file) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    file = quoted + "\"";
  }
  out << row.frame << ',' << file << ',' << row.n_ooi << ',' << row.n_obstacle << ','
      << row.active_pairs << ',';
  if (std::isfinite(row.min_r_hat)) {
    out << row.min_r_hat;
  } else {
    out << "inf";
  }
  out << ',' << row.theta;
  for (const Twist* t : {&row.twist, &row.v_c1, &row.v_c2}) {
    for (int i = 0; i < 6; ++i) out << ',' << (*t)[i];
  }
  out << ',' << ToString(row.status);
  return out.str();
}

namespace {

// The labelled cloud of one input: read, or segmented and converted.
LabelledCloudPtr MakeCloud(const ReplayInput& input, const ReplayConfig& config) {
  if (input.is_pcd) return LoadLabelledPcd(input.pcd);
  const RgbdFrame frame = LoadRgbdFrame(input.rgbd);
  const cv::Mat mask = SegmentRed(frame.bgr, config.segmentation);
  return RgbdToCloud(frame.bgr, frame.depth, mask, frame.intrinsics, config.cloud);
}

}  // namespace

ReplaySummary RunReplay(const ReplayConfig& config, std::ostream* csv,
                        const std::function<void(const std::string&)>& on_error,
                        const std::function<void(const ReplayRow&)>& on_row) {
  config.Validate();
  const std::vector<ReplayInput> inputs = ListReplayInputs(config.input);
  if (!config.write_clouds_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(config.write_clouds_dir, error);
    UNVEIL_THROW_UNLESS(!error, "--write-clouds: cannot create '" << config.write_clouds_dir
                                                                   << "': " << error.message());
  }
  UnveilTask task(config.task);
  const int cycles_per_frame = std::max(
      1, static_cast<int>(std::lround(1.0 / (config.frame_rate * config.task.control_period))));

  ReplaySummary summary;
  *csv << ReplayCsvHeader() << '\n' << std::flush;
  for (std::size_t index = 0; index < inputs.size(); ++index) {
    const ReplayInput& input = inputs[index];
    LabelledCloudPtr cloud;
    try {
      cloud = MakeCloud(input, config);
    } catch (const InputError& e) {
      if (!config.skip_bad) throw;
      ++summary.skipped;
      if (summary.first_error.empty()) summary.first_error = e.what();
      if (on_error) on_error(e.what());
      continue;
    }
    // An output that cannot be written is not a bad frame: it always stops.
    if (!config.write_clouds_dir.empty()) {
      SaveLabelledPcd(config.write_clouds_dir + "/" + input.name + ".pcd", *cloud, PcdFormat::kBinary);
    }
    const ClassifiedPoints points = SplitByLabel(*cloud);
    task.setPoints(points.ooi_C, points.obstacle_C);
    for (int c = 0; c < cycles_per_frame; ++c) {
      task.setRoiCenter(config.roi_center_C);
      task.computeControlLaw();
    }
    const UnveilDiagnostics& d = task.diagnostics();
    ReplayRow row;
    row.frame = static_cast<int>(index);  // the input's position, skipped ones included
    row.file = input.name;
    row.n_ooi = d.n;
    row.n_obstacle = d.m;
    row.active_pairs = d.active_pairs;
    row.min_r_hat = d.min_r_hat;
    row.theta = d.theta;
    row.twist = task.twist();
    row.v_c1 = task.v_c1();
    row.v_c2 = task.v_c2();
    row.status = task.status();
    *csv << FormatReplayRow(row) << '\n' << std::flush;
    UNVEIL_THROW_UNLESS(csv->good(), config.csv_name << ": writing the CSV failed (disk full?)");
    ++summary.frames;
    if (on_row) on_row(row);
  }
  UNVEIL_THROW_UNLESS(summary.frames > 0, config.input << ": no frame could be replayed ("
                                                       << summary.skipped << " skipped)");
  return summary;
}

}  // namespace unveil
