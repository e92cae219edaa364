/// unveil-study: the paper's 100-scene simulation study.
///
///   unveil-study --protocol paper --scenes 100 --seed 1 --out DIR
///
/// Writes DIR/summary.json, DIR/scenes.csv and the histograms DIR/*.png (by
/// plot_study.py, next to this executable).

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <regex>
#include <string>

#include <CLI/CLI.hpp>

#include "app/cli.h"
#include "lib/common/check.h"
#include "lib/controller/registry.h"
#include "lib/controller/task_params_file.h"
#include "sim/study/paper_study.h"
#include "sim/study/study_files.h"
#include "sim/study/run_files.h"
#include "sim/study/vine_study.h"

namespace {

using unveil::StudyConfig;

// Every registered controller, in registry order, comma-separated.
std::string EveryController() {
  std::string names;
  for (const unveil::ControllerEntry& e : unveil::Controllers()) names += (names.empty() ? "" : ",") + e.name;
  return names;
}

struct Flags {
  std::string protocol{"paper"};
  std::string out;
  std::optional<int> scenes, points, threads;
  std::optional<long long> seed;
  std::optional<double> obstacle_radius, dt, t_max, settle_threshold, settle_hold;
  std::optional<double> max_linear_speed, max_angular_speed, filter_pole;
  std::optional<std::string> fov, obstacle_points, params, perception, controller;
  std::string scene{UNVEIL_DEFAULT_SCENE};
  std::optional<double> surface_spacing;
  bool trajectories{false};
  bool no_plots{false};
  bool quiet{false};
  std::optional<std::string> shard;
  std::vector<std::string> merge;
  bool compare{false};
  bool list_protocols{false};
  std::string controllers{EveryController()};
  std::string protocols{"calibrated,vine,vine-dense,vine-noisy"};
};

// Every protocol --protocol takes, in the order --list-protocols prints them.
const char* const kProtocols[] = {"paper", "calibrated", "vine", "vine-dense", "vine-noisy"};

bool IsVineProtocol(const std::string& protocol) {
  return protocol == "vine" || protocol == "vine-dense" || protocol == "vine-noisy";
}

unveil::FieldOfView ParseFov(const std::string& text) {
  unveil::FieldOfView fov;
  if (text == "none") return fov;
  static const std::regex kPattern(R"(^\s*([0-9]*\.?[0-9]+)\s*[xX]\s*([0-9]*\.?[0-9]+)\s*$)");
  std::smatch match;
  UNVEIL_THROW_UNLESS(std::regex_match(text, match, kPattern),
                      "--fov must be HxV in degrees (e.g. 70x43) or 'none', got '" << text << "'");
  fov.limited = true;
  fov.horizontal_deg = std::stod(match[1]);
  fov.vertical_deg = std::stod(match[2]);
  return fov;
}

// A flag's value must be a finite number > 0 (or, with allow_zero, >= 0).
void RequirePositive(const char* flag, const std::optional<double>& value, bool allow_zero = false) {
  if (!value) return;
  UNVEIL_THROW_UNLESS(std::isfinite(*value) && (*value > 0.0 || (allow_zero && *value == 0.0)),
                      flag << " must be " << (allow_zero ? ">= 0" : "> 0") << ", got " << *value);
}

StudyConfig MakeConfig(const Flags& flags) {
  // Flags that set the task's fields are checked here, to name the flag.
  RequirePositive("--max-linear-speed", flags.max_linear_speed);
  RequirePositive("--max-angular-speed", flags.max_angular_speed);
  UNVEIL_THROW_UNLESS(!flags.filter_pole || *flags.filter_pole < 0.0,
                      "--filter-pole must be < 0 (or -inf for no filter), got " << *flags.filter_pole);
  UNVEIL_THROW_UNLESS(!flags.seed || *flags.seed >= 0, "--seed must be >= 0, got " << *flags.seed);

  StudyConfig config = StudyConfig::ForProtocol(flags.protocol);
  if (flags.params) {
    config.task = unveil::LoadTaskParams(*flags.params, config.task);
    config.params_file = *flags.params;
    config.dt = config.task.control_period;
    // Read literally, the occluders are the controller's own d_c spheres.
    if (flags.protocol == "paper") config.obstacle_radius = config.task.occlusion.d_c;
  }
  unveil::ApplyControllerFlag(flags.controller, &config.task);
  unveil::RequireScoredViews(config.task, "--protocol paper or calibrated");
  if (flags.scenes) config.scenes = *flags.scenes;
  if (flags.seed) config.seed = static_cast<std::uint64_t>(*flags.seed);
  if (flags.points) config.points = *flags.points;
  if (flags.threads) config.threads = *flags.threads;
  if (flags.obstacle_radius) config.obstacle_radius = *flags.obstacle_radius;
  if (flags.fov) config.fov = ParseFov(*flags.fov);
  if (flags.obstacle_points) config.obstacle_model = unveil::ParseObstacleModel(*flags.obstacle_points);
  if (flags.surface_spacing) config.surface_spacing = *flags.surface_spacing;
  if (flags.dt) config.dt = *flags.dt;
  if (flags.t_max) config.t_max = *flags.t_max;
  if (flags.settle_threshold) config.settle_threshold = *flags.settle_threshold;
  if (flags.settle_hold) config.settle_hold = *flags.settle_hold;
  if (flags.max_linear_speed) config.task.max_linear_speed = *flags.max_linear_speed;
  if (flags.max_angular_speed) config.task.max_angular_speed = *flags.max_angular_speed;
  if (flags.filter_pole) config.task.filter_pole = *flags.filter_pole;
  config.Validate();
  config.task.control_period = config.dt;
  return config;
}

void ShowProgress(int done, int total, std::chrono::steady_clock::time_point start) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (isatty(STDERR_FILENO)) {
    const int width = 30;
    const int filled = width * done / total;
    std::fprintf(stderr, "\r[%s%s] %d/%d scenes, %.1f s", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, total, elapsed);
    if (done == total) std::fprintf(stderr, "\n");
  } else if (done == total || (done * 10 / total) != ((done - 1) * 10 / total)) {
    std::fprintf(stderr, "%d/%d scenes, %.1f s\n", done, total, elapsed);
  }
}

void PrintSummary(const unveil::StudySummary& s, double t_max, const std::string& controller,
                  const std::string& dir) {
  std::printf("  controller            %s\n", controller.c_str());
  std::printf("  success rate          %6.1f %%\n", 100.0 * s.success_rate);
  std::printf("  initial visible mean  %6.1f %%\n", 100.0 * s.initial_visible_mean);
  std::printf("  final visible mean    %6.1f %%\n", 100.0 * s.final_visible_mean);
  std::printf("  duration mean/median/max  %.2f / %.2f / %.2f s (unsettled: %d of %d, counted at t_max = %g s)\n",
              s.duration_mean_s, s.duration_median_s, s.duration_max_s, s.unsettled, s.scenes,
              t_max);
  std::printf("  smallest r_hat        %s m (%d scenes with r_hat <= 0)\n",
              std::isfinite(s.min_r_hat) ? std::to_string(s.min_r_hat).c_str() : "none",
              s.scenes_r_hat_nonpositive);
  std::printf("  camera path mean      %.3f m; largest roll change %.1f deg; nearest obstacle point seen %s m\n",
              s.path_length_mean, s.max_roll_change * 180.0 / M_PI,
              std::isfinite(s.nearest_obstacle) ? std::to_string(s.nearest_obstacle).c_str() : "none");
  std::printf("  wall time             %.1f s\n", s.wall_time_s);
  std::printf("  wrote %ssummary.json, %sscenes.csv\n", dir.c_str(), dir.c_str());
}

int Plot(const Flags& flags, const std::string& exe_dir) {
  std::fflush(stdout);
  if (flags.no_plots) return 0;
  return unveil::RunPlotScript("unveil-study", exe_dir, "plot_study.py", flags.out);
}

// --shard K/N: the study's parameters stay the whole study's (its first
// seed), marked with the shard; the run takes the shard's scenes.
template <typename Seed>
void TakeShard(const Flags& flags, Seed* seed, int* scenes, nlohmann::ordered_json* params) {
  if (!flags.shard) return;
  const unveil::StudyShard shard = unveil::ParseShard(*flags.shard);
  const auto [first, count] = unveil::ShardScenes(*scenes, shard);
  UNVEIL_THROW_UNLESS(count > 0, "--shard " << *flags.shard << " holds no scene of " << *scenes
                                            << " (use fewer shards than scenes)");
  unveil::MarkShard(shard, *scenes, params);
  *seed += static_cast<Seed>(first);
  *scenes = count;
}

// The vine protocol: the closed loop through the camera, on jittered leaves.
int RunVine(const Flags& flags, const std::string& exe_dir, unveil::StudySummary* summary_out = nullptr) {
  UNVEIL_THROW_UNLESS(!flags.perception || *flags.perception == "camera",
                      "--perception must be 'camera' for --protocol vine, got '" << *flags.perception << "'");
  // The paper protocols' flags mean nothing here: refuse them rather than ignore them.
  const std::pair<const char*, bool> paper_only[] = {
      {"--points", flags.points.has_value()},           {"--threads", flags.threads.has_value()},
      {"--obstacle-radius", flags.obstacle_radius.has_value()}, {"--fov", flags.fov.has_value()},
      {"--obstacle-points", flags.obstacle_points.has_value()},
      {"--surface-spacing", flags.surface_spacing.has_value()}, {"--dt", flags.dt.has_value()},
      {"--filter-pole", flags.filter_pole.has_value()}, {"--trajectories", flags.trajectories}};
  for (const auto& [flag, given] : paper_only) {
    UNVEIL_THROW_UNLESS(!given, flag << " is not used by --protocol vine (the scene file and the task's "
                                        "parameters set the closed loop)");
  }
  unveil::VineStudyConfig config;
  config.scene_path = flags.scene;
  config.dense = flags.protocol == "vine-dense";
  config.noisy = flags.protocol == "vine-noisy";
  config.scenes = flags.scenes.value_or(10);
  UNVEIL_THROW_UNLESS(!flags.seed || *flags.seed >= 0, "--seed must be >= 0, got " << *flags.seed);
  config.seed = static_cast<std::uint64_t>(flags.seed.value_or(1));
  if (flags.params) config.loop.task = unveil::LoadTaskParams(*flags.params, config.loop.task);
  unveil::ApplyControllerFlag(flags.controller, &config.loop.task);
  if (flags.t_max) config.loop.t_max = *flags.t_max;
  if (flags.settle_threshold) config.loop.settle_threshold = *flags.settle_threshold;
  if (flags.settle_hold) config.loop.settle_hold = *flags.settle_hold;
  RequirePositive("--max-linear-speed", flags.max_linear_speed);
  RequirePositive("--max-angular-speed", flags.max_angular_speed);
  if (flags.max_linear_speed) config.loop.task.max_linear_speed = *flags.max_linear_speed;
  if (flags.max_angular_speed) config.loop.task.max_angular_speed = *flags.max_angular_speed;
  // The base scene (each run jitters its leaves): its ROI radius is the task's, in summary.json too.
  config.loop.scene = unveil::LoadSceneFile(config.scene_path);
  config.loop.task.reaching.roi_radius = config.loop.scene.roi_radius;
  config.Validate();
  nlohmann::ordered_json params = {{"protocol", flags.protocol},
                                    {"perception", "camera"},
                                    {"scene", config.scene_path},
                                    {"seed", config.seed},
                                    {"leaf_jitter", unveil::JsonNumber(config.leaf_jitter)},
                                    {"leaf_yaw_jitter_deg", unveil::JsonNumber(config.leaf_yaw_jitter)},
                                    {"success_ratio", unveil::JsonNumber(config.success_ratio)}};
  params.update(unveil::ClosedLoopParametersJson(config.loop));
  TakeShard(flags, &config.seed, &config.scenes, &params);
  std::filesystem::create_directories(flags.out);
  const auto start = std::chrono::steady_clock::now();
  const auto results = unveil::RunVineStudy(config, [&](int done, int total) {
    if (!flags.quiet) ShowProgress(done, total, start);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const unveil::StudySummary s = unveil::Summarize(results, wall);
  const std::string dir = flags.out + "/";
  unveil::WriteScenesCsv(dir + "scenes.csv", results);
  unveil::WriteSummaryJson(dir + "summary.json", s, params);
  std::printf("unveil-study: protocol %s (camera perception), %d scenes (seeds %llu..%llu), %s\n",
              flags.protocol.c_str(), s.scenes,
              static_cast<unsigned long long>(config.seed),
              static_cast<unsigned long long>(config.seed + config.scenes - 1), config.scene_path.c_str());
  PrintSummary(s, config.loop.t_max, config.loop.task.controller, dir);
  if (summary_out) *summary_out = s;
  return Plot(flags, exe_dir);
}

// The parts of a study made with --shard, put back together: the same
// scenes.csv and summary.json as one run (but the wall time, their sum).
int RunMerge(const Flags& flags, const std::string& exe_dir) {
  UNVEIL_THROW_UNLESS(!flags.shard, "--shard and --merge do not go together");
  const unveil::MergedStudy merged = unveil::MergeStudyParts(flags.merge);
  const unveil::StudySummary s = unveil::Summarize(merged.results, merged.timing);
  std::filesystem::create_directories(flags.out);
  const std::string dir = flags.out + "/";
  unveil::WriteScenesCsv(dir + "scenes.csv", merged.results);
  unveil::WriteSummaryJson(dir + "summary.json", s, merged.parameters);
  std::printf("unveil-study: merged %zu parts of protocol %s, %d scenes\n", flags.merge.size(),
              merged.parameters.value("protocol", std::string("?")).c_str(), s.scenes);
  PrintSummary(s, merged.parameters.value("t_max", 0.0), merged.parameters.value("controller", std::string("?")),
               dir);
  return Plot(flags, exe_dir);
}

int RunProtocol(const Flags& flags, const std::string& exe_dir, unveil::StudySummary* summary_out = nullptr) {
  if (IsVineProtocol(flags.protocol)) return RunVine(flags, exe_dir, summary_out);
  UNVEIL_THROW_UNLESS(!flags.perception || *flags.perception == "direct",
                      "--perception camera is for --protocol vine; the paper's protocols take 'direct', got '"
                          << *flags.perception << "'");
  StudyConfig config = MakeConfig(flags);
  nlohmann::ordered_json params = unveil::StudyParametersJson(config);
  TakeShard(flags, &config.seed, &config.scenes, &params);
  std::filesystem::create_directories(flags.out);
  if (flags.trajectories) {
    config.trajectory_dir = flags.out + "/trajectories";
    std::filesystem::create_directories(config.trajectory_dir);
  }

  const auto start = std::chrono::steady_clock::now();
  const auto results = unveil::RunStudy(config, [&](int done, int total) {
    if (!flags.quiet) ShowProgress(done, total, start);
  });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const unveil::StudySummary s = unveil::Summarize(results, wall);
  const std::string dir = flags.out + "/";
  unveil::WriteScenesCsv(dir + "scenes.csv", results);
  unveil::WriteSummaryJson(dir + "summary.json", s, params);

  std::printf("unveil-study: protocol %s, %d scenes (seeds %llu..%llu), obstacle radius %g m, "
              "fov %s, obstacle points %s\n",
              config.protocol.c_str(), s.scenes, static_cast<unsigned long long>(config.seed),
              static_cast<unsigned long long>(config.seed + config.scenes - 1),
              config.obstacle_radius, config.fov.ToString().c_str(),
              unveil::ToString(config.obstacle_model).c_str());
  PrintSummary(s, config.t_max, config.task.controller, dir);
  if (summary_out) *summary_out = s;
  return Plot(flags, exe_dir);
}

// Every controller of --controllers on every protocol of --protocols, with
// the same scenes and seeds: each study in OUT/PROTOCOL_CONTROLLER, and the
// table of their summaries in OUT/comparison.csv, comparison.md and .png.
int RunCompare(const Flags& flags, const std::string& exe_dir) {
  UNVEIL_THROW_UNLESS(!flags.controller && !flags.shard && flags.merge.empty() && !flags.perception,
                      "--compare runs every controller of --controllers on every protocol of --protocols: "
                      "no --controller, --perception, --shard or --merge with it");
  const std::vector<std::string> controllers = unveil::SplitAtCommas(flags.controllers),
                                 protocols = unveil::SplitAtCommas(flags.protocols);
  for (const std::string& c : controllers) {
    unveil::UnveilTaskParams check;
    unveil::ApplyControllerFlag(c, &check, "--controllers");  // a bad name or part is refused before any study runs
  }
  for (const std::string& p : protocols) {
    UNVEIL_THROW_UNLESS(p == "paper" || p == "calibrated" || IsVineProtocol(p),
                        "--protocols: no protocol '" << p << "' (paper, calibrated, vine, vine-dense, vine-noisy)");
  }
  std::vector<unveil::ComparisonRow> rows;
  for (const std::string& protocol : protocols) {
    for (const std::string& controller : controllers) {
      unveil::UnveilTaskParams check;
      unveil::ApplyControllerFlag(controller, &check);
      if (unveil::FindController(check.controller)->NeedsScene() && !IsVineProtocol(protocol)) {
        std::fprintf(stderr, "unveil-study: --compare: %s on %s skipped (it renders its views from a simulated "
                             "scene; the paper's protocols have none)\n", controller.c_str(), protocol.c_str());
        continue;
      }
      Flags cell = flags;
      cell.compare = false;
      cell.protocol = protocol;
      cell.controller = controller;
      cell.perception = IsVineProtocol(protocol) ? "camera" : "direct";
      cell.out = flags.out + "/" + protocol + "_" + controller;
      cell.no_plots = true;
      cell.quiet = true;
      cell.scenes = flags.scenes.value_or(100);  // the same in every cell (the protocols' defaults differ)
      unveil::ComparisonRow row{protocol, controller, {}};
      const int status = RunProtocol(cell, exe_dir, &row.summary);
      if (status != 0) return status;
      rows.push_back(row);
    }
  }
  unveil::WriteComparison(flags.out, rows);
  std::printf("unveil-study: compared %zu controllers on %zu protocols: wrote %s/comparison.csv, comparison.md\n",
              controllers.size(), protocols.size(), flags.out.c_str());
  std::fflush(stdout);
  if (flags.no_plots) return 0;
  return unveil::RunPlotScript("unveil-study", exe_dir, "plot_comparison.py", flags.out);
}

int Run(const Flags& flags, const std::string& exe_dir) {
  if (flags.list_protocols) {
    for (const char* p : kProtocols) std::printf("%s\n", p);
    return 0;
  }
  if (flags.compare) return RunCompare(flags, exe_dir);
  if (!flags.merge.empty()) return RunMerge(flags, exe_dir);
  return RunProtocol(flags, exe_dir);
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  CLI::App app{"unveil-study: the paper's simulation study of the unveiling controller"};
  app.add_option("--protocol", flags.protocol,
                 "vine: the closed loop (camera, segmentation, UR5e) on the vine scene with "
                 "jittered leaves; vine-dense: the same with its leaves 1.3x larger and three more "
                 "across the view of the stalk; vine-noisy: the vine seen as by a real RGB-D camera (depth noise, "
                 "flying pixels, segmentation errors, clouds 30-70 ms late); paper: the literal protocol (occluders of radius d_c, no FOV); "
                 "calibrated: occluders and FOV giving the paper's ~48 % initial visibility, "
                 "the controller seeing their surfaces");
  auto* out = app.add_option("--out", flags.out, "output folder");
  app.add_flag("--list-protocols", flags.list_protocols, "print the protocols, one per line, and exit")
      ->excludes(out);
  app.add_option("--perception", flags.perception,
                 "direct (the simulator hands the classified points: paper, calibrated) or camera "
                 "(rendered images through the segmentation: vine)");
  app.add_option("--scene", flags.scene, "scene file of the vine protocol (default data/scenes/vine.yaml)");
  unveil::AddControllerFlag(app, &flags.controller);
  app.add_option("--params", flags.params,
                 "servo task parameters (YAML, e.g. data/params/paper_simulation.yaml); "
                 "flags below override it");
  app.add_option("--scenes", flags.scenes, "number of scenes (default 100)");
  app.add_option("--seed", flags.seed, "seed of the first scene; scene i uses seed + i (default 1)");
  app.add_option("--points", flags.points, "OOI samples N (default 100)");
  app.add_option("--obstacle-radius", flags.obstacle_radius, "radius of the occluding spheres (m)");
  app.add_option("--fov", flags.fov, "field of view HxV in degrees, or none");
  app.add_option("--obstacle-points", flags.obstacle_points,
                 "what the controller sees of the occluders: centers (the paper) or surface "
                 "(points on their visible surfaces, as a depth camera)");
  app.add_option("--surface-spacing", flags.surface_spacing,
                 "spacing of the surface points (m, default 0.1)");
  app.add_option("--dt", flags.dt, "control and integration period (s, default 0.002)");
  app.add_option("--t-max", flags.t_max, "time limit per scene (s, default 10)");
  app.add_option("--settle-threshold", flags.settle_threshold,
                 "settled when the twist norm stays below this (default 1e-2)");
  app.add_option("--settle-hold", flags.settle_hold, "... for this long (s, default 0.5)");
  app.add_option("--max-linear-speed", flags.max_linear_speed, "twist limit (m/s)");
  app.add_option("--max-angular-speed", flags.max_angular_speed, "twist limit (rad/s)");
  app.add_option("--filter-pole", flags.filter_pole, "low-pass pole (1/s, < 0)");
  app.add_option("--threads", flags.threads, "worker threads (default: one per core)");
  app.add_flag("--trajectories", flags.trajectories,
               "also write each scene's time series to DIR/trajectories/scene_<seed>.csv");
  app.add_flag("--no-plots", flags.no_plots, "do not write the PNG histograms");
  app.add_flag("--quiet", flags.quiet, "no progress display");
  app.add_option("--shard", flags.shard,
                 "K/N: run only the K-th of N slices of the scenes (K from 1), for --merge to combine");
  app.add_flag("--compare", flags.compare,
               "run every controller of --controllers on every protocol of --protocols (the same --scenes, "
               "default 100, and seeds) "
               "and write OUT/comparison.csv, comparison.md and comparison.png");
  app.add_option("--controllers", flags.controllers,
                 "with --compare (default " + EveryController() + "; a controller that scores views of a "
                 "scene is skipped on the paper's protocols, which have none to render)");
  app.add_option("--protocols", flags.protocols, "with --compare (default calibrated,vine,vine-dense,vine-noisy)");
  app.add_option("--merge", flags.merge,
                 "DIR...: combine the --shard parts in these folders into --out, as one run of the study");
  return unveil::RunCli("unveil-study", app, argc, argv, [&flags]() {
    UNVEIL_THROW_UNLESS(flags.list_protocols || !flags.out.empty(), "--out is required");
    return Run(flags, unveil::ExecutableDir());
  });
}
