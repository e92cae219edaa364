/// unveil-study: the paper's simulation study, the vine families and the
/// comparison of controllers (sim/study/study_request.h).
///
///   unveil-study --protocol paper --scenes 100 --seed 1 --out DIR
///
/// Writes DIR/summary.json, DIR/scenes.csv and the histograms DIR/*.png (by
/// plot_study.py, next to this executable); --compare writes the comparison
/// (plot_comparison.py).

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "app/cli.h"
#include "app/safety_cli.h"
#include "lib/common/check.h"
#include "sim/study/study_config.h"
#include "sim/study/closed_loop.h"
#include "sim/study/start_pose.h"
#include "sim/study/study_request.h"

namespace {

using P = unveil::StudyProtocol;
using unveil::PerProtocol;

struct Options {
  bool no_plots{false};
  bool list_protocols{false};
};

std::string ProtocolHelp() {
  std::string help;
  for (const P& p : unveil::StudyProtocols()) help += (help.empty() ? "" : "; ") + p.name + ": " + p.help;
  return help + " (default paper)";
}

int Run(const unveil::StudyRequest& flags, const Options& options) {
  if (options.list_protocols) {
    for (const P& p : unveil::StudyProtocols()) std::printf("%s\n", p.name.c_str());
    return 0;
  }
  UNVEIL_THROW_UNLESS(!flags.out.empty(), "--out is required");
  const char* script = "plot_study.py";
  if (flags.compare) {
    unveil::RunComparisonRequest(flags);
    script = "plot_comparison.py";
  } else if (!flags.merge.empty()) {
    unveil::MergeStudyRequest(flags);
  } else {
    unveil::RunStudyRequest(flags);
  }
  std::fflush(stdout);
  return options.no_plots ? 0 : unveil::RunPlotScript("unveil-study", unveil::ExecutableDir(), script, flags.out);
}

}  // namespace

int main(int argc, char** argv) {
  unveil::StudyRequest flags;
  flags.scene = UNVEIL_DEFAULT_SCENE;
  Options options;
  CLI::App app{"unveil-study: the paper's simulation study of the unveiling controller"};
  app.add_option("--protocol", flags.protocol, ProtocolHelp());
  auto* out = app.add_option("--out", flags.out, "output folder");
  app.add_flag("--list-protocols", options.list_protocols, "print the protocols, one per line, and exit")
      ->excludes(out);
  app.add_option("--perception", flags.perception,
                 "direct (the simulator hands the classified points: paper, calibrated) or camera "
                 "(rendered images through the segmentation: vine)");
  app.add_option("--scene", flags.scene,
                 "scene file of the vine families; the plant families take its robot, camera and ROI radius; "
                 "--protocol scene runs it as it is (default data/scenes/vine.yaml)");
  const unveil::StartPoseRange start;
  using unveil::FormatNumber;
  app.add_option("--start-distance", flags.start_distance,
                 "MIN,MAX: the start camera's distance to the ROI centre (m; plant families and scene; default " +
                     FormatNumber(start.distance_min, 0) + "," + FormatNumber(start.distance_max, 0) + ")");
  app.add_option("--start-angle", flags.start_angle,
                 "the start's direction within this angle of --start-direction (deg; default " +
                     FormatNumber(start.angle_max_deg, 0) + ")");
  app.add_option("--start-direction", flags.start_direction,
                 "X,Y,Z: from the ROI centre toward the start camera, world frame (default: toward the scene's "
                 "own start camera)");
  app.add_option("--start-visible-max", flags.start_visible_max,
                 "a start shows at most this fraction of the OOI's unoccluded pixels (default " +
                     FormatNumber(start.visible_max, 0) + ")");
  unveil::AddControllerFlag(app, &flags.controller);
  app.add_option("--params", flags.params,
                 "servo task parameters (YAML, e.g. data/params/paper_simulation.yaml); "
                 "flags below override it");
  app.add_option("--scenes", flags.scenes, "number of scenes (default " + PerProtocol(&P::scenes) + ")");
  const unveil::StudyConfig paper = unveil::StudyConfig::ForProtocol("paper");  // the paper protocols' defaults
  app.add_option("--seed", flags.seed, "seed of the first scene; scene i uses seed + i (default " +
                                           std::to_string(unveil::kFirstSceneSeed) + ")");
  app.add_option("--points", flags.points, "OOI samples N (default " + std::to_string(paper.points) + ")");
  app.add_option("--obstacle-radius", flags.obstacle_radius, "radius of the occluding spheres (m)");
  app.add_option("--fov", flags.fov, "field of view HxV in degrees, or none");
  app.add_option("--obstacle-points", flags.obstacle_points,
                 "what the controller sees of the occluders: centers (the paper) or surface "
                 "(points on their visible surfaces, as a depth camera)");
  unveil::AddSafetyFlags(app, &flags.safety,
                         unveil::SafetyFlagHelp(unveil::kSimulationSafetyByDefault) + "; closed-loop protocols");
  app.add_option("--surface-spacing", flags.surface_spacing,
                 "spacing of the surface points (m, default " + FormatNumber(paper.surface_spacing, 0) + ")");
  app.add_option("--dt", flags.dt, "control and integration period (s, default " + FormatNumber(paper.dt, 0) + ")");
  app.add_option("--t-max", flags.t_max, "time limit per scene (s; default " + PerProtocol(&P::t_max) + ")");
  app.add_option("--settle-threshold", flags.settle_threshold,
                 "settled when the twist norm stays below this (default " + PerProtocol(&P::settle_threshold) + ")");
  app.add_option("--settle-hold", flags.settle_hold, "... for this long (s; default " + PerProtocol(&P::settle_hold) + ")");
  app.add_option("--max-linear-speed", flags.max_linear_speed, "twist limit (m/s)");
  app.add_option("--max-angular-speed", flags.max_angular_speed, "twist limit (rad/s)");
  app.add_option("--filter-pole", flags.filter_pole, "low-pass pole (1/s, < 0)");
  app.add_option("--threads", flags.threads, "worker threads (default: one per core)");
  app.add_flag("--trajectories", flags.trajectories,
               "also write each scene's time series to DIR/trajectories/scene_<seed>.csv");
  app.add_flag("--no-plots", options.no_plots, "do not write the PNG histograms");
  app.add_flag("--quiet", flags.quiet, "no progress display");
  app.add_option("--shard", flags.shard,
                 "K/N: run only the K-th of N slices of the scenes (K from 1), for --merge to combine");
  app.add_flag("--compare", flags.compare,
               "run every controller of --controllers on every protocol of --protocols (the same --scenes, "
               "default " + std::to_string(unveil::kComparisonScenes) + ", and seeds) "
               "and write OUT/comparison.csv, comparison.md and comparison.png");
  app.add_option("--controllers", flags.controllers,
                 "with --compare (default " + flags.controllers + "; a controller that scores views of a "
                 "scene is skipped on the paper's protocols, which have none to render)");
  app.add_option("--protocols", flags.protocols, "with --compare (default " + flags.protocols + ")");
  app.add_option("--merge", flags.merge,
                 "DIR...: combine the --shard parts in these folders into --out, as one run of the study");
  return unveil::RunCli("unveil-study", app, argc, argv, [&flags, &options]() {
    return Run(flags, options);
  });
}
