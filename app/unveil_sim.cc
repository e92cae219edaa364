/// unveil-sim: the simulated UR5e and its camera as an LCM process.
///
///   unveil-sim --scene data/scenes/vine.yaml [--lcm-url URL] [--t-max S]
///
/// Publishes UNVEIL_ROBOT_STATE at 500 Hz and UNVEIL_CLOUD at 15 Hz in real
/// time, executes UNVEIL_TWIST, and stops the arm when no valid command has
/// come for 100 ms. One line per second on stderr; a summary at the end
/// (after --t-max, or SIGINT/SIGTERM).

#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "app/camera_flags.h"
#include "app/cli.h"
#include "app/lcm_process.h"
#include "sim/lcm/sim_node.h"
#include "sim/lcm/sim_process.h"

namespace {

struct Flags {
  std::string scene, lcm_url{unveil::kDefaultLcmUrl};
  unveil::SimProcessOptions process;  // --t-max, --speed, --out, --stop-when-settled
  int camera_threads{0};
  unveil::CameraFlags camera;
};

int Run(const Flags& flags) {
  unveil::SimNodeConfig config;
  config.scene = unveil::LoadSceneFile(flags.scene, unveil::StderrProgress("unveil-sim"));
  unveil::ApplyCameraFlags(flags.camera, &config.scene, &config.segmentation, &config.depth_cleaning, &config.faults);
  config.async_camera = true;  // the states keep their 500 Hz while a frame renders
  // One thread per core by default. Measured on 2 cores (4 s runs): 2 threads
  // take 58 of 60 frames with 15-17 steps over a period late; 1 thread leaves
  // a core to the control loop (5-6 late steps) but skips 11-14 frames (the
  // render takes longer than the 67 ms period): the camera rate matters more.
  UNVEIL_THROW_UNLESS(flags.camera_threads >= 0, "--camera-threads must be >= 0, got " << flags.camera_threads);
  if (flags.camera_threads > 0) config.scene.camera.threads = flags.camera_threads;
  auto bus = unveil::OpenBus(flags.lcm_url);
  unveil::SimNode sim(bus.get(), config);
  unveil::InstallStopHandlers();
  const unveil::SimProcessResult r = unveil::RunSimProcess(
      bus.get(), &sim, config, flags.process, []() { return unveil::g_stop != 0; },
      [&sim]() {
        const auto& c = sim.counters();
        std::fprintf(stderr, "unveil-sim: t %5.1f s  %s  OOI points %3d  twists %lld  bad %lld  frames %lld\n",
                     sim.time(), sim.stopped() ? "stopped" : "moving ", sim.last_frame().n_ooi, c.twists,
                     c.bad_twists, c.frames);
      });
  std::printf("unveil-sim: %s, %.1f s simulated%s\n", flags.scene.c_str(), r.time,
              unveil::g_stop ? " (stopped by a signal)" : "");
  std::printf("  visible stalk points   %d at start, %d at the end (OOI pixels %d -> %d)\n", sim.first_frame().n_ooi,
              sim.last_frame().n_ooi, sim.first_frame().visible_ooi_px, sim.last_frame().visible_ooi_px);
  std::printf("  distance to ROI centre %.3f m (ROI radius %.3f m)\n", r.final_pose.dist_roi, config.scene.roi_radius);
  std::printf("  final theta            %.4f rad\n", r.final_pose.theta);
  if (r.settled_at >= 0.0) {
    std::printf("  settled                at %.2f s (the servo's status; quiet since %.2f s)\n", r.settled_at,
                r.quiet_since);
  } else {
    std::printf("  settled                no (by --t-max)\n");
  }
  std::printf("  commands received      %lld (%lld refused, %lld stale), arm stopped for %lld of %lld steps\n",
              sim.counters().twists, sim.counters().bad_twists, sim.counters().stale_twists,
              sim.counters().stopped_steps, sim.counters().states);
  if (r.collisions) {
    const unveil::CollisionSummary& c = *r.collisions;
    std::printf("  collisions             %lld steps (%.2f s) against a rigid part, the fruit, the OOI, the table or "
                "itself; %lld steps (%.2f s) touching a leaf; deepest %.4f m\n",
                c.collision_steps, c.collision_time_s, c.leaf_contact_steps, c.leaf_contact_time_s, c.max_penetration);
    std::printf("  smallest clearance     ");
    for (int k = 0; k < unveil::kObjectClassCount; ++k) {
      std::printf("%s %.3f m, ", unveil::ObjectClassNames()[static_cast<std::size_t>(k)].c_str(), c.clearance[static_cast<std::size_t>(k)]);
    }
    std::printf("itself %.3f m\n", c.clearance_self);
  }
  std::printf("  real time              %.1f s wall for %.1f s simulated (x%.2f), %lld steps over a period late, "
              "at most %.1f ms behind\n",
              r.wall_time_s, r.time, r.time / r.wall_time_s, r.late_steps, r.max_lag_s * 1e3);
  std::printf("  camera frames          %lld taken, %lld skipped (due while one was rendering), %lld published\n",
              sim.counters().frames, sim.counters().frames_skipped, sim.counters().clouds_published);
  if (flags.process.out) {
    if (!r.have_servo_params) {
      std::fprintf(stderr, "unveil-sim: no UNVEIL_SERVO_PARAMS received: run.json has no servo parameters\n");
    }
    std::printf("  wrote %s/run.csv, run.json, initial.png, final.png\n", flags.process.out->c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  CLI::App app{"unveil-sim: the simulated UR5e and camera as an LCM process"};
  app.add_option("--scene", flags.scene, "scene file")->required();
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default on this host, 4 MB receive buffer)");
  const unveil::SimProcessOptions defaults;
  app.add_option("--t-max", flags.process.t_max,
                 "stop after this much simulated time (s, default " + unveil::FormatNumber(defaults.t_max, 0) + ")");
  app.add_option("--speed", flags.process.speed,
                 "simulated seconds per wall-clock second (default " + unveil::FormatNumber(defaults.speed, 0) +
                     ": real time)");
  app.add_option("--out", flags.process.out, "write run.csv, run.json, initial.png and final.png here");
  app.add_option("--camera-threads", flags.camera_threads,
                 "threads rendering the camera (default: the scene's, 0 = one per core)");
  app.add_flag("--stop-when-settled", flags.process.stop_when_settled, "stop when the servo's status says settled");
  unveil::AddCameraFlags(app, &flags.camera);
  return unveil::RunCli("unveil-sim", app, argc, argv, [&flags]() { return Run(flags); });
}
