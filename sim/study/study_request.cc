#include "sim/study/study_request.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "lib/common/check.h"
#include "lib/common/field_table.h"
#include "lib/controller/registry.h"
#include "lib/controller/task_params_file.h"
#include "sim/scene_file.h"
#include "sim/study/paper_study.h"
#include "sim/study/run_files.h"
#include "sim/study/study_files.h"
#include "sim/study/vine_study.h"

namespace unveil {

namespace {

// The protocols, their defaults read from their own config structs.
std::vector<StudyProtocol> MakeProtocols() {
  std::vector<StudyProtocol> protocols;
  auto paper = [&](const std::string& name, const std::string& help) {
    const StudyConfig c = StudyConfig::ForProtocol(name);
    protocols.push_back({name, help, false, c.scenes, c.t_max, c.settle_threshold, c.settle_hold});
  };
  auto vine = [&](const std::string& name, const std::string& help) {
    const VineStudyConfig c;
    protocols.push_back({name, help, true, c.scenes, c.loop.t_max, c.loop.settle_threshold, c.loop.settle_hold});
  };
  paper("paper", "the literal protocol (occluders of radius d_c, no FOV)");
  paper("calibrated", "occluders and FOV giving the paper's ~48 % initial visibility, the controller seeing their "
                      "surfaces");
  vine("vine", "the closed loop (camera, segmentation, UR5e) on the vine scene with jittered leaves");
  vine("vine-dense", "the same with its leaves 1.3x larger and three more across the view of the stalk");
  vine("vine-noisy", "the vine seen as by a real RGB-D camera (depth noise, flying pixels, segmentation errors, "
                     "clouds 30-70 ms late)");
  vine("plant-capsicum", "a procedural capsicum plant per scene (alpha-cut leaves, a ripe red fruit the OOI), the "
                         "start drawn with the fruit partly or wholly hidden");
  vine("plant-vine", "a procedural vine cane per scene (palmate leaves, grape clusters, one red-tubed stalk the OOI), "
                     "the start drawn with the stalk partly or wholly hidden");
  vine("scene", "your own scene (--scene FILE, primitives and meshes, its OOI by label), the start drawn around its "
                "ROI per scene (--start-distance, --start-angle, --start-direction)");
  return protocols;
}

bool IsVineProtocol(const std::string& protocol) {
  const StudyProtocol* p = FindStudyProtocol(protocol);
  return p != nullptr && p->renders_scene;
}

FieldOfView ParseFov(const std::string& text) {
  FieldOfView fov;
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

StudyConfig MakeConfig(const StudyRequest& flags) {
  // StudyRequest that set the task's fields are checked here, to name the flag.
  RequirePositive("--max-linear-speed", flags.max_linear_speed);
  RequirePositive("--max-angular-speed", flags.max_angular_speed);
  UNVEIL_THROW_UNLESS(!flags.filter_pole || *flags.filter_pole < 0.0,
                      "--filter-pole must be < 0 (or -inf for no filter), got " << *flags.filter_pole);
  UNVEIL_THROW_UNLESS(!flags.seed || *flags.seed >= 0, "--seed must be >= 0, got " << *flags.seed);

  StudyConfig config = StudyConfig::ForProtocol(flags.protocol);
  if (flags.params) {
    config.task = LoadTaskParams(*flags.params, config.task);
    config.params_file = *flags.params;
    config.dt = config.task.control_period;
    // Read literally, the occluders are the controller's own d_c spheres.
    if (flags.protocol == "paper") config.obstacle_radius = config.task.occlusion.d_c;
  }
  if (flags.controller) ApplyControllerSpec(*flags.controller, &config.task.controller, &config.task.own);
  UNVEIL_THROW_UNLESS(!FindController(config.task.controller)->NeedsScene(config.task.own.at(config.task.controller)),
                      "--controller " << ControllerSpecOf(config.task.controller, config.task.own.at(config.task.controller)) << " renders its views from a simulated scene: not in "
                                      << "--protocol paper or calibrated (use unveil-experiment or unveil-study --protocol vine)");
  if (flags.scenes) config.scenes = *flags.scenes;
  if (flags.seed) config.seed = static_cast<std::uint64_t>(*flags.seed);
  if (flags.points) config.points = *flags.points;
  if (flags.threads) config.threads = *flags.threads;
  if (flags.obstacle_radius) config.obstacle_radius = *flags.obstacle_radius;
  if (flags.fov) config.fov = ParseFov(*flags.fov);
  if (flags.obstacle_points) config.obstacle_model = ParseObstacleModel(*flags.obstacle_points);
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

void PrintSummary(const StudySummary& s, double t_max, const std::string& controller,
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

// --shard K/N: the study's parameters stay the whole study's (its first
// seed), marked with the shard; the run takes the shard's scenes.
template <typename Seed>
void TakeShard(const StudyRequest& flags, Seed* seed, int* scenes, nlohmann::ordered_json* params) {
  if (!flags.shard) return;
  const StudyShard shard = ParseShard(*flags.shard);
  const auto [first, count] = ShardScenes(*scenes, shard);
  UNVEIL_THROW_UNLESS(count > 0, "--shard " << *flags.shard << " holds no scene of " << *scenes
                                            << " (use fewer shards than scenes)");
  MarkShard(shard, *scenes, params);
  *seed += static_cast<Seed>(first);
  *scenes = count;
}

// "A,B,...": `count` finite numbers, or InputError naming the flag.
std::vector<double> Numbers(const std::string& flag, const std::string& text, std::size_t count) {
  std::vector<double> values;
  for (const std::string& cell : SplitAtCommas(text)) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(cell, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    UNVEIL_THROW_UNLESS(used == cell.size() && !cell.empty() && std::isfinite(v),
                        flag << " must be " << count << " numbers separated by commas, got '" << text << "'");
    values.push_back(v);
  }
  UNVEIL_THROW_UNLESS(values.size() == count,
                      flag << " must be " << count << " numbers separated by commas, got '" << text << "'");
  return values;
}

// The --start-* flags are for the protocols that draw their starts: refused
// for `protocol` unless it does.
void RefuseStartFlagsUnless(bool draws_start, const StudyRequest& flags, const std::string& protocol) {
  const bool given = flags.start_distance || flags.start_direction || flags.start_angle || flags.start_visible_max;
  UNVEIL_THROW_UNLESS(!given || draws_start,
                      "--start-distance, --start-angle, --start-direction and --start-visible-max are for the "
                      "protocols that draw their starts (plant-capsicum, plant-vine, scene), not "
                          << protocol);
}

// The start's range from its flags (the families that draw their starts).
void ApplyStartFlags(const StudyRequest& flags, VineStudyConfig* config) {
  RefuseStartFlagsUnless(config->draws_start(), flags, flags.protocol);
  StartPoseRange& start = config->start;
  if (flags.start_distance) {
    const auto d = Numbers("--start-distance", *flags.start_distance, 2);
    start.distance_min = d[0];
    start.distance_max = d[1];
  }
  if (flags.start_direction) {
    const auto d = Numbers("--start-direction", *flags.start_direction, 3);
    start.direction = Eigen::Vector3d(d[0], d[1], d[2]);
  }
  if (flags.start_angle) start.angle_max_deg = *flags.start_angle;
  if (flags.start_visible_max) start.visible_max = *flags.start_visible_max;
  try {
    start.Validate();
  } catch (const InputError& e) {
    RethrowWithContext(e, "--start-*: ");
  }
}

// With --trajectories: OUT/trajectories, made; otherwise "" (none written).
std::string TrajectoryDir(const StudyRequest& flags) {
  if (!flags.trajectories) return "";
  const std::string dir = flags.out + "/trajectories";
  std::filesystem::create_directories(dir);
  return dir;
}

// The vine protocol: the closed loop through the camera, on jittered leaves.
StudySummary RunVine(const StudyRequest& flags) {
  UNVEIL_THROW_UNLESS(!flags.perception || *flags.perception == "camera",
                      "--perception must be 'camera' for --protocol vine, got '" << *flags.perception << "'");
  // The paper protocols' flags mean nothing here: refuse them rather than ignore them.
  const std::pair<const char*, bool> paper_only[] = {
      {"--points", flags.points.has_value()},           {"--threads", flags.threads.has_value()},
      {"--obstacle-radius", flags.obstacle_radius.has_value()}, {"--fov", flags.fov.has_value()},
      {"--obstacle-points", flags.obstacle_points.has_value()},
      {"--surface-spacing", flags.surface_spacing.has_value()}, {"--dt", flags.dt.has_value()},
      {"--filter-pole", flags.filter_pole.has_value()}};
  for (const auto& [flag, given] : paper_only) {
    UNVEIL_THROW_UNLESS(!given, flag << " is not used by --protocol " << flags.protocol
                                      << " (the scene file and the task's parameters set the closed loop)");
  }
  VineStudyConfig config;
  config.scene_path = flags.scene;
  config.protocol = flags.protocol;
  ApplyStartFlags(flags, &config);
  if (flags.scenes) config.scenes = *flags.scenes;
  UNVEIL_THROW_UNLESS(!flags.seed || *flags.seed >= 0, "--seed must be >= 0, got " << *flags.seed);
  if (flags.seed) config.seed = static_cast<std::uint64_t>(*flags.seed);
  if (flags.params) config.loop.task = LoadTaskParams(*flags.params, config.loop.task);
  if (flags.controller) ApplyControllerSpec(*flags.controller, &config.loop.task.controller, &config.loop.task.own);
  if (flags.t_max) config.loop.t_max = *flags.t_max;
  if (flags.settle_threshold) config.loop.settle_threshold = *flags.settle_threshold;
  if (flags.settle_hold) config.loop.settle_hold = *flags.settle_hold;
  RequirePositive("--max-linear-speed", flags.max_linear_speed);
  RequirePositive("--max-angular-speed", flags.max_angular_speed);
  if (flags.max_linear_speed) config.loop.task.max_linear_speed = *flags.max_linear_speed;
  if (flags.max_angular_speed) config.loop.task.max_angular_speed = *flags.max_angular_speed;
  config.loop.safety = SafetyFromFlags(flags.safety, kSimulationSafetyByDefault);
  // The base scene (each run jitters its leaves; the task's ROI radius is its).
  config.loop.scene = LoadSceneFile(config.scene_path, flags.quiet ? LoadProgress() : StderrProgress("unveil-study"));
  config.Validate();
  nlohmann::ordered_json params = VineStudyParametersJson(config);
  TakeShard(flags, &config.seed, &config.scenes, &params);
  std::filesystem::create_directories(flags.out);
  config.trajectory_dir = TrajectoryDir(flags);
  const auto start = std::chrono::steady_clock::now();
  const auto results = RunVineStudy(config, config.loop.scene, [&](int done, int total) {
    if (!flags.quiet) ShowProgress(done, total, start);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const StudySummary s = Summarize(results, wall);
  const std::string dir = flags.out + "/";
  WriteScenesCsv(dir + "scenes.csv", results);
  WriteBodyClearanceCsv(dir + "body_clearance.csv", results);
  WriteSummaryJson(dir + "summary.json", s, params);
  std::printf("unveil-study: protocol %s (camera perception), %d scenes (seeds %llu..%llu), %s\n",
              flags.protocol.c_str(), s.scenes,
              static_cast<unsigned long long>(config.seed),
              static_cast<unsigned long long>(config.seed + config.scenes - 1), config.scene_path.c_str());
  PrintSummary(s, config.loop.t_max, config.loop.task.controller, dir);
  return s;
}

// The parts of a study made with --shard, put back together: the same
// scenes.csv and summary.json as one run (but the wall time, their sum).
StudySummary RunMerge(const StudyRequest& flags) {
  UNVEIL_THROW_UNLESS(!flags.shard, "--shard and --merge do not go together");
  const MergedStudy merged = MergeStudyParts(flags.merge);
  const StudySummary s = Summarize(merged.results, merged.timing);
  std::filesystem::create_directories(flags.out);
  const std::string dir = flags.out + "/";
  WriteScenesCsv(dir + "scenes.csv", merged.results);
  WriteBodyClearanceCsv(dir + "body_clearance.csv", merged.results);
  WriteSummaryJson(dir + "summary.json", s, merged.parameters);
  std::printf("unveil-study: merged %zu parts of protocol %s, %d scenes\n", flags.merge.size(),
              merged.parameters.value("protocol", std::string("?")).c_str(), s.scenes);
  PrintSummary(s, merged.parameters.value("t_max", 0.0), merged.parameters.value("controller", std::string("?")),
               dir);
  return s;
}

StudySummary RunProtocol(const StudyRequest& flags) {
  if (IsVineProtocol(flags.protocol)) return RunVine(flags);
  UNVEIL_THROW_UNLESS(!flags.safety.any(),
                      "--safety is for the closed-loop protocols (vine, plant, scene): --protocol "
                          << flags.protocol << " has a free camera and no arm");
  RefuseStartFlagsUnless(false, flags, flags.protocol);
  UNVEIL_THROW_UNLESS(!flags.perception || *flags.perception == "direct",
                      "--perception camera is for --protocol vine; the paper's protocols take 'direct', got '"
                          << *flags.perception << "'");
  StudyConfig config = MakeConfig(flags);
  nlohmann::ordered_json params = StudyParametersJson(config);
  TakeShard(flags, &config.seed, &config.scenes, &params);
  std::filesystem::create_directories(flags.out);
  config.trajectory_dir = TrajectoryDir(flags);

  const auto start = std::chrono::steady_clock::now();
  const auto results = RunStudy(config, [&](int done, int total) {
    if (!flags.quiet) ShowProgress(done, total, start);
  });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const StudySummary s = Summarize(results, wall);
  const std::string dir = flags.out + "/";
  WriteScenesCsv(dir + "scenes.csv", results);
  WriteSummaryJson(dir + "summary.json", s, params);

  std::printf("unveil-study: protocol %s, %d scenes (seeds %llu..%llu), obstacle radius %g m, "
              "fov %s, obstacle points %s\n",
              config.protocol.c_str(), s.scenes, static_cast<unsigned long long>(config.seed),
              static_cast<unsigned long long>(config.seed + config.scenes - 1),
              config.obstacle_radius, config.fov.ToString().c_str(),
              ToString(config.obstacle_model).c_str());
  PrintSummary(s, config.t_max, config.task.controller, dir);
  return s;
}

// Every controller of --controllers on every protocol of --protocols, with
// the same scenes and seeds: each study in OUT/PROTOCOL_CONTROLLER, and the
// table of their summaries in OUT/comparison.csv, comparison.md and .png.
void RunCompare(const StudyRequest& flags) {
  UNVEIL_THROW_UNLESS(!flags.controller && !flags.shard && flags.merge.empty() && !flags.perception,
                      "--compare runs every controller of --controllers on every protocol of --protocols: "
                      "no --controller, --perception, --shard or --merge with it");
  const std::vector<std::string> controllers = SplitAtCommas(flags.controllers),
                                 protocols = SplitAtCommas(flags.protocols);
  for (const std::string& c : controllers) {
    UnveilTaskParams check;
    ApplyControllerSpec(c, &check.controller, &check.own, "--controllers");  // a bad name or part is refused before any study runs
  }
  for (const std::string& p : protocols) {
    UNVEIL_THROW_UNLESS(FindStudyProtocol(p) != nullptr,
                        "--protocols: no protocol '" << p << "' (" << StudyProtocolNames() << ")");
    VineStudyConfig family;
    family.protocol = p;
    RefuseStartFlagsUnless(family.draws_start(), flags, p);  // (before any study runs)
  }
  std::vector<ComparisonRow> rows;
  for (const std::string& protocol : protocols) {
    for (const std::string& controller : controllers) {
      UnveilTaskParams check;
      ApplyControllerSpec(controller, &check.controller, &check.own);
      if (FindController(check.controller)->NeedsScene(check.own.at(check.controller)) && !IsVineProtocol(protocol)) {
        std::fprintf(stderr, "unveil-study: --compare: %s on %s skipped (it renders its views from a simulated "
                             "scene; the paper's protocols have none)\n", controller.c_str(), protocol.c_str());
        continue;
      }
      StudyRequest cell = flags;
      cell.compare = false;
      cell.protocol = protocol;
      cell.controller = controller;
      cell.perception = IsVineProtocol(protocol) ? "camera" : "direct";
      if (!IsVineProtocol(protocol)) {  // a free camera, no arm: no filter
        cell.safety = {};
      }
      cell.out = flags.out + "/" + protocol + "_" + controller;
      cell.quiet = true;
      cell.scenes = flags.scenes.value_or(kComparisonScenes);  // the same in every cell (the protocols' defaults differ)
      ComparisonRow row{protocol, controller, {}};
      row.summary = RunProtocol(cell);
      rows.push_back(row);
    }
  }
  WriteComparison(flags.out, rows);
  std::printf("unveil-study: compared %zu controllers on %zu protocols: wrote %s/comparison.csv, comparison.md\n",
              controllers.size(), protocols.size(), flags.out.c_str());
  std::fflush(stdout);
}


}  // namespace

const std::vector<StudyProtocol>& StudyProtocols() {
  static const std::vector<StudyProtocol> protocols = MakeProtocols();
  return protocols;
}

const StudyProtocol* FindStudyProtocol(const std::string& name) {
  for (const StudyProtocol& p : StudyProtocols()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::string StudyProtocolNames() {
  std::vector<std::string> names;
  for (const StudyProtocol& p : StudyProtocols()) names.push_back(p.name);
  return ListOfChoices(names, "'");
}

std::string PerProtocol(const std::function<double(const StudyProtocol&)>& value) {
  std::string text;
  for (const StudyProtocol& p : StudyProtocols()) {
    text += (text.empty() ? "" : ", ") + p.name + " " + FormatNumber(value(p), 0);
  }
  return text;
}

std::string EveryController() {
  std::string names;
  for (const ControllerEntry& e : Controllers()) {
    names += (names.empty() ? "" : ",") + e.name;
    for (const ControllerEntry::Variant& v : e.variants) names += "," + e.name + "-" + v.name;
  }
  return names;
}

StudySummary RunStudyRequest(const StudyRequest& request) {
  UNVEIL_THROW_UNLESS(FindStudyProtocol(request.protocol) != nullptr,
                      "--protocol must be " << StudyProtocolNames() << ", got '" << request.protocol << "'");
  return RunProtocol(request);
}

StudySummary MergeStudyRequest(const StudyRequest& request) { return RunMerge(request); }

void RunComparisonRequest(const StudyRequest& request) { RunCompare(request); }

}  // namespace unveil
