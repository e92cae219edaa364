/// unveil-sim: the simulated UR5e and its camera as an LCM process.
///
///   unveil-sim --scene data/scenes/vine.yaml [--lcm-url URL] [--t-max S]
///
/// Publishes UNVEIL_ROBOT_STATE at 500 Hz and UNVEIL_CLOUD at 15 Hz in real
/// time, executes UNVEIL_TWIST, and stops the arm when no valid command has
/// come for 100 ms. One line per second on stderr; a summary at the end
/// (after --t-max, or SIGINT/SIGTERM).

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "app/cli.h"
#include "app/lcm_process.h"
#include "sim/sim_node.h"

namespace {

struct Flags {
  std::string scene, lcm_url{unveil::kDefaultLcmUrl};
  double t_max{30.0};
  double speed{1.0};
};

int Run(const Flags& flags) {
  UNVEIL_THROW_UNLESS(flags.t_max > 0.0, "--t-max must be > 0, got " << flags.t_max);
  UNVEIL_THROW_UNLESS(flags.speed > 0.0 && flags.speed <= 100.0, "--speed must be in (0, 100], got " << flags.speed);
  unveil::SimNodeConfig config;
  config.scene = unveil::LoadSceneFile(flags.scene);
  auto bus = unveil::OpenBus(flags.lcm_url);
  unveil::SimNode sim(bus.get(), config);
  unveil::InstallStopHandlers();
  const auto period = std::chrono::duration<double>(1.0 / (config.control_rate * flags.speed));
  auto next = std::chrono::steady_clock::now();
  int last_second = -1;
  while (!unveil::g_stop && sim.time() < flags.t_max) {
    sim.Publish();
    while (bus->handleTimeout(0) > 0) {
    }
    sim.Advance();
    if (static_cast<int>(sim.time()) != last_second) {
      last_second = static_cast<int>(sim.time());
      const auto& c = sim.counters();
      std::fprintf(stderr, "unveil-sim: t %5.1f s  %s  OOI points %3d  twists %lld  bad %lld  frames %lld\n", sim.time(),
                   sim.stopped() ? "stopped" : "moving ", sim.last_frame().n_ooi, c.twists, c.bad_twists, c.frames);
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  const Eigen::Vector3d p_r_C = sim.X_WC().inverse() * config.scene.roi_center_W;
  std::printf("unveil-sim: %s, %.1f s simulated%s\n", flags.scene.c_str(), sim.time(),
              unveil::g_stop ? " (stopped by a signal)" : "");
  std::printf("  visible stalk points   %d at start, %d at the end (OOI pixels %d -> %d)\n", sim.first_frame().n_ooi,
              sim.last_frame().n_ooi, cv::countNonZero(sim.first_frame().frame.ooi_mask),
              cv::countNonZero(sim.last_frame().frame.ooi_mask));
  std::printf("  distance to ROI centre %.3f m (ROI radius %.3f m)\n", p_r_C.norm(), config.scene.roi_radius);
  std::printf("  commands received      %lld (%lld refused), arm stopped for %lld of %lld steps\n",
              sim.counters().twists, sim.counters().bad_twists, sim.counters().stopped_steps, sim.counters().states);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  CLI::App app{"unveil-sim: the simulated UR5e and camera as an LCM process"};
  app.add_option("--scene", flags.scene, "scene file")->required();
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default on this host, 4 MB receive buffer)");
  app.add_option("--t-max", flags.t_max, "stop after this much simulated time (s, default 30)");
  app.add_option("--speed", flags.speed, "simulated seconds per wall-clock second (default 1: real time)");
  return unveil::RunCli("unveil-sim", app, argc, argv, [&flags]() { return Run(flags); });
}
