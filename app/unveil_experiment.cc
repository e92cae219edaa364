/// unveil-experiment: the paper's UR5e experiment in simulation, one process.
///
///   unveil-experiment --scene data/scenes/vine.yaml --out out/vine
///
/// Writes run.csv, run.json, initial.png, final.png, and the figures of
/// plot_run.py (next to this executable).

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "app/camera_flags.h"
#include "app/cli.h"
#include "app/safety_cli.h"
#include "lib/common/check.h"
#include "lib/controller/task_params_file.h"
#include "sim/study/closed_loop.h"
#include "sim/study/run_files.h"

namespace {

struct Flags {
  std::string scene, out;
  std::optional<std::string> params, controller;
  std::optional<double> t_max, camera_rate, settle_threshold;
  std::optional<int> camera_stride;
  std::optional<std::string> camera_engine;
  unveil::SafetyFlags safety;
  unveil::CameraFlags camera;
  bool no_plots{false};
};

int Run(const Flags& flags, const std::string& exe_dir) {
  unveil::ClosedLoopConfig config;
  config.scene = unveil::LoadSceneFile(flags.scene, unveil::StderrProgress("unveil-experiment"));
  if (flags.params) config.task = unveil::LoadTaskParams(*flags.params, config.task);
  unveil::ApplyControllerFlag(flags.controller, &config.task);
  unveil::ApplyCameraFlags(flags.camera, &config.scene, &config.segmentation, &config.depth_cleaning, &config.faults);
  if (flags.t_max) config.t_max = *flags.t_max;
  if (flags.camera_rate) config.camera_rate = *flags.camera_rate;
  if (flags.settle_threshold) config.settle_threshold = *flags.settle_threshold;
  if (flags.camera_stride) {
    UNVEIL_THROW_UNLESS(*flags.camera_stride >= 1 && *flags.camera_stride <= 64,
                        "--camera-stride must be in [1, 64], got " << *flags.camera_stride);
    config.scene.camera.stride = *flags.camera_stride;
  }
  if (flags.camera_engine) {
    const auto engine = unveil::ParseRayEngine(*flags.camera_engine);
    UNVEIL_THROW_UNLESS(engine, "--camera-engine must be " << unveil::RayEngineChoices() << ", got '" << *flags.camera_engine << "'");
    config.scene.camera.engine = *engine;
  }
  config.safety = unveil::SafetyFromFlags(flags.safety, unveil::kSimulationSafetyByDefault);
  config.scene.camera.Validate();
  config.Validate();

  unveil::RunRecordWriter writer(flags.out, config.task.controller);
  int last_second = -1;
  const unveil::ClosedLoopResult r = unveil::RunClosedLoop(config, [&](const unveil::StepRecord& s) {
    writer.Row(s);
    if (static_cast<int>(s.t) != last_second) {
      last_second = static_cast<int>(s.t);
      std::fprintf(stderr, "  t %5.1f s  OOI points %4d  distance to ROI %.3f m  theta %.3f rad  |v| %.4f m/s\n",
                   s.t, s.diagnostics.n, s.dist_roi, s.diagnostics.theta, s.twist.head<3>().norm());
    }
  });
  writer.Finish(config, r);
  std::printf("unveil-experiment: %s\n", flags.scene.c_str());
  std::printf("  visible stalk points   %d at start, %d at the end (OOI pixels %d -> %d)\n", r.first.n_ooi,
              r.last.n_ooi, r.first.visible_ooi_px, r.last.visible_ooi_px);
  std::printf("  distance to ROI centre %.3f m (ROI radius %.3f m)\n", r.loop.final_pose.dist_roi,
              config.scene.roi_radius);
  std::printf("  final theta            %.4f rad\n", r.loop.final_pose.theta);
  std::printf("  duration               %.2f s (%s)\n", r.loop.duration,
              r.loop.settled ? "settled" : "not settled by --t-max");
  std::printf("  wall time              %.1f s for %.1f s simulated\n", r.loop.wall_time_s,
              r.loop.steps / config.control_rate);
  std::printf("  wrote %s/run.csv, run.json, initial.png, final.png\n", flags.out.c_str());
  std::fflush(stdout);
  if (flags.no_plots) return 0;
  return unveil::RunPlotScript("unveil-experiment", exe_dir, "plot_run.py", flags.out);
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  CLI::App app{"unveil-experiment: the paper's UR5e experiment in simulation"};
  app.add_option("--scene", flags.scene, "scene file (data/scenes/vine.yaml)")->required();
  app.add_option("--out", flags.out, "output folder")->required();
  app.add_option("--params", flags.params, "servo task parameters (YAML; default the paper's experiment)");
  unveil::AddControllerFlag(app, &flags.controller);
  unveil::AddCameraFlags(app, &flags.camera);
  const unveil::ClosedLoopConfig defaults;
  app.add_option("--t-max", flags.t_max, "time limit (s, default " + unveil::FormatNumber(defaults.t_max, 0) + ")");
  app.add_option("--camera-rate", flags.camera_rate,
                 "camera frames per second (default " + unveil::FormatNumber(defaults.camera_rate, 0) + ")");
  app.add_option("--camera-stride", flags.camera_stride,
                 "render every N-th pixel (overrides the scene's stride; 1 = full resolution)");
  app.add_option("--camera-engine", flags.camera_engine,
                 "ray casts: " + unveil::RayEngineChoices() +
                     " (sim/raycast_camera.h); overrides the scene's");
  app.add_option("--settle-threshold", flags.settle_threshold,
                 "settled when |twist| stays below (default " + unveil::FormatNumber(defaults.settle_threshold, 0) + ")");
  unveil::AddSafetyFlags(app, &flags.safety, unveil::SafetyFlagHelp(unveil::kSimulationSafetyByDefault));
  app.add_flag("--no-plots", flags.no_plots, "do not write the PNG figures");
  return unveil::RunCli("unveil-experiment", app, argc, argv, [&flags]() {
    return Run(flags, unveil::ExecutableDir());
  });
}
