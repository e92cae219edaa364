/// unveil-replay: recorded frames through perception and the servo task.
///
///   unveil-replay --input PATH --roi X,Y,Z --roi-radius R --out twists.csv
///
/// PATH: a .pcd file, or a folder of .pcd files or of RGB-D frames
/// (NAME_color.png, NAME_depth.png, NAME_intrinsics.yaml), in name order;
/// or an LCM log of a run (.lcm, with --scene for the ROI; the safety filter
/// too, on by default as in unveil-servo, its arm the --scene file's, placed
/// at each robot state's joints).
/// As fast as possible, or with --realtime at the pace of the recording (an
/// LCM log's timestamps; files: --frame-rate).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "app/cli.h"
#include "app/perception_flags.h"
#include "app/safety_cli.h"
#include "lib/common/check.h"
#include "lib/common/field_table.h"
#include "lib/controller/task_params_file.h"
#include "lib/replay/lcm_log_replay.h"
#include "lib/replay/replay.h"
#include "lib/loop/roi_file.h"

namespace {

struct Flags {
  std::string input, out;
  std::optional<std::string> roi, scene;
  std::optional<double> roi_radius, frame_rate;
  unveil::PerceptionFlags perception;
  std::optional<std::string> params, write_clouds, controller;
  unveil::SafetyFlags safety;
  bool skip_bad{false};
  bool quiet{false};
  bool realtime{false};
};

Eigen::Vector3d ParseVector(const std::string& flag, const std::string& text) {
  static const std::regex kNumber(R"(\s*([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)\s*)");
  Eigen::Vector3d v;
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = i < 2 ? text.find(',', start) : text.size();
    const std::string part =
        comma == std::string::npos ? std::string() : text.substr(start, comma - start);
    std::smatch match;
    UNVEIL_THROW_UNLESS(comma != std::string::npos && std::regex_match(part, match, kNumber),
                        flag << " must be X,Y,Z in metres, got '" << text << "'");
    v[i] = std::strtod(match[1].str().c_str(), nullptr);
    UNVEIL_THROW_UNLESS(std::isfinite(v[i]), flag << " must be X,Y,Z in metres, got '" << text << "'");
    start = comma + 1;
  }
  return v;
}

unveil::ReplayConfig MakeConfig(const Flags& flags) {
  // The filter places the arm at each robot state's joints: only a log has them.
  UNVEIL_THROW_UNLESS(!unveil::SafetyFromFlags(flags.safety, false),
                      "--safety on needs an LCM log (.lcm): the filter places the arm at its robot states' joints");
  unveil::ReplayConfig config;
  config.input = flags.input;
  UNVEIL_THROW_UNLESS(flags.roi.has_value(), "--roi is required for PCD files and RGB-D frames");
  config.roi_center_C = ParseVector("--roi", *flags.roi);
  if (flags.params) config.task = unveil::LoadTaskParams(*flags.params, config.task);
  unveil::ApplyControllerFlag(flags.controller, &config.task);
  unveil::RequireScoredViews(config.task, "unveil-replay");
  if (flags.roi_radius) config.task.reaching.roi_radius = *flags.roi_radius;
  unveil::ApplyPerceptionFlags(flags.perception, &config.segmentation, &config.cloud);
  if (flags.frame_rate) config.frame_rate = *flags.frame_rate;
  if (flags.write_clouds) config.write_clouds_dir = *flags.write_clouds;
  config.skip_bad = flags.skip_bad;
  config.csv_name = flags.out;
  // Name the flag rather than the field where they differ.
  UNVEIL_THROW_UNLESS(std::isfinite(config.task.reaching.roi_radius) &&
                          config.task.reaching.roi_radius > 0.0,
                      "--roi-radius must be > 0, got " << config.task.reaching.roi_radius);
  config.Validate();
  return config;
}

// An LCM log of a run: its clouds and robot states through the servo node,
// its twists compared with the ones replayed.
int RunLog(const Flags& flags) {
  UNVEIL_THROW_UNLESS(flags.scene.has_value(), "--scene is required with an LCM log (the ROI is in the world)");
  unveil::RoiDescription roi = unveil::LoadRoiFile(*flags.scene);
  unveil::ServoNodeConfig config;
  if (flags.params) config.task = unveil::LoadTaskParams(*flags.params, config.task);
  unveil::ApplyControllerFlag(flags.controller, &config.task);
  unveil::RequireScoredViews(config.task, "unveil-replay");
  roi.radius = flags.roi_radius.value_or(roi.radius);
  config.SetRoi(roi);
  config.safety = unveil::SafetyFromFlags(flags.safety, unveil::kServoSafetyByDefault);
  if (config.safety) config.cell = unveil::LoadSafetyCell(*flags.scene);
  std::ofstream csv(flags.out);
  UNVEIL_THROW_UNLESS(csv.good(), flags.out << ": cannot open for writing");
  unveil::LogReplayOptions options;
  options.realtime = flags.realtime;
  const unveil::LogReplaySummary s = unveil::ReplayLcmLog(flags.input, config, &csv, options);
  std::printf("unveil-replay: %s: %lld clouds, %lld robot states -> %s\n", flags.input.c_str(), s.clouds, s.states,
              flags.out.c_str());
  std::printf("  twists: %lld replayed, %lld compared with the run's, %lld differing (max difference %.3g), "
              "%lld events refused\n",
              s.twists_replayed, s.twists_compared, s.twists_differing, s.max_difference, s.bad_events);
  return 0;
}

int Run(const Flags& flags) {
  if (std::filesystem::path(flags.input).extension() == ".lcm") return RunLog(flags);
  const unveil::ReplayConfig config = MakeConfig(flags);
  std::ofstream csv(flags.out);
  UNVEIL_THROW_UNLESS(csv.good(), flags.out << ": cannot open for writing");
  auto on_error = [](const std::string& message) {
    std::fprintf(stderr, "unveil-replay: skipped: %s\n", message.c_str());
  };
  const auto start = std::chrono::steady_clock::now();
  auto on_row = [&](const unveil::StepRecord& row) {
    const unveil::UnveilDiagnostics& d = row.diagnostics;
    const int frame = row.frame.value_or(0);
    if (!flags.quiet) {
      std::printf("  %4d %-24s n_ooi %6d  n_obstacle %7d  active %7d  |v| %.3g m/s  |w| %.3g rad/s  %s\n", frame,
                  row.file.value_or("").c_str(), d.n, d.m, d.active_pairs, row.twist.head<3>().norm(),
                  row.twist.tail<3>().norm(), unveil::ToString(d.status).c_str());
    }
    if (flags.realtime) {  // input k is handed over at k / frame_rate (skipped ones keep their slot)
      std::this_thread::sleep_until(start + std::chrono::duration<double>((frame + 1) / config.frame_rate));
    }
  };
  const unveil::ReplaySummary summary = unveil::RunReplay(config, &csv, on_error, on_row);
  std::printf("unveil-replay: %d frames replayed, %d skipped -> %s\n", summary.frames,
              summary.skipped, flags.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  const unveil::ReplayConfig d;  // the defaults, for the help
  auto number = [](double value) { return unveil::FormatNumber(value, 0); };
  CLI::App app{"unveil-replay: recorded frames through perception and the servo task"};
  app.add_option("--input", flags.input, "a .pcd file, or a folder of .pcd files or RGB-D frames")
      ->required();
  app.add_option("--roi", flags.roi, "ROI centre X,Y,Z in the camera frame (m); for PCD and RGB-D input");
  app.add_option("--scene", flags.scene, "scene (or experiment) file giving the ROI in the world (its roi: map); for an LCM log (.lcm)");
  app.add_option("--out", flags.out, "the CSV to write, one row per frame")->required();
  app.add_option("--roi-radius", flags.roi_radius, "ROI radius r (m; default the params' " + number(d.task.reaching.roi_radius) + ")");
  unveil::AddControllerFlag(app, &flags.controller);
  app.add_option("--params", flags.params,
                 "servo task parameters (YAML; default the paper's experiment, "
                 "data/params/paper_experiment.yaml)");
  unveil::AddPerceptionFlags(app, &flags.perception, d.cloud, ", as the paper");
  app.add_option("--frame-rate", flags.frame_rate, "clouds per second of control loop (Hz, " + number(d.frame_rate) + ")");
  app.add_option("--write-clouds", flags.write_clouds,
                 "write each frame's labelled cloud to DIR/NAME.pcd (pcl_viewer opens them)");
  unveil::AddSafetyFlags(app, &flags.safety,
                         unveil::SafetyFlagHelp(unveil::kServoSafetyByDefault,
                                                " for an LCM log, as unveil-servo's; off for files, which hold no joints") +
                             "; its map from the log's clouds, the arm (--scene's robot and camera maps) at its robot "
                             "states' joints");
  app.add_flag("--skip-bad", flags.skip_bad, "skip bad frames (counted) instead of stopping");
  app.add_flag("--realtime", flags.realtime,
               "at the pace of the recording: an LCM log's timestamps, files at --frame-rate "
               "(default: as fast as possible)");
  app.add_flag("--quiet", flags.quiet, "no per-frame lines");
  return unveil::RunCli("unveil-replay", app, argc, argv, [&flags]() { return Run(flags); });
}
