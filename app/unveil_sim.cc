/// unveil-sim: the simulated UR5e and its camera as an LCM process.
///
///   unveil-sim --scene data/scenes/vine.yaml [--lcm-url URL] [--t-max S]
///
/// Publishes UNVEIL_ROBOT_STATE at 500 Hz and UNVEIL_CLOUD at 15 Hz in real
/// time, executes UNVEIL_TWIST, and stops the arm when no valid command has
/// come for 100 ms. One line per second on stderr; a summary at the end
/// (after --t-max, or SIGINT/SIGTERM).

#include <chrono>
#include <cmath>
#include <memory>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "app/cli.h"
#include "app/lcm_process.h"
#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "sim/run_files.h"
#include "sim/sim_node.h"

namespace {

struct Flags {
  std::string scene, lcm_url{unveil::kDefaultLcmUrl};
  double t_max{30.0};
  double speed{1.0};
  std::optional<std::string> out;
  bool stop_when_settled{false};
  int camera_threads{0};
};

// Watches the servo's status and parameters, as a monitor on the bus would.
struct ServoMonitor {
  std::optional<unveil::ServoStatus> last;
  std::optional<unveil::ServoParams> params;
  void HandleStatus(const lcm::ReceiveBuffer* buffer, const std::string&) {
    unveil::servo_status_t m;
    if (m.decode(buffer->data, 0, static_cast<int>(buffer->data_size)) < 0) return;
    std::string why;
    if (auto s = unveil::FromStatusMessage(m, &why)) last = *s;
  }
  void HandleParams(const lcm::ReceiveBuffer* buffer, const std::string&) {
    unveil::servo_params_t m;
    if (m.decode(buffer->data, 0, static_cast<int>(buffer->data_size)) < 0) return;
    std::string why;
    if (auto p = unveil::FromParamsMessage(m, &why)) params = *p;
  }
};

int Run(const Flags& flags) {
  UNVEIL_THROW_UNLESS(flags.t_max > 0.0, "--t-max must be > 0, got " << flags.t_max);
  UNVEIL_THROW_UNLESS(flags.speed > 0.0 && flags.speed <= 100.0, "--speed must be in (0, 100], got " << flags.speed);
  unveil::SimNodeConfig config;
  config.scene = unveil::LoadSceneFile(flags.scene);
  config.async_camera = true;  // the states keep their 500 Hz while a frame renders
  // One thread per core by default. Measured on 2 cores (4 s runs): 2 threads
  // take 58 of 60 frames with 15-17 steps over a period late; 1 thread leaves
  // a core to the control loop (5-6 late steps) but skips 11-14 frames (the
  // render takes longer than the 67 ms period): the camera rate matters more.
  UNVEIL_THROW_UNLESS(flags.camera_threads >= 0, "--camera-threads must be >= 0, got " << flags.camera_threads);
  if (flags.camera_threads > 0) config.scene.camera.threads = flags.camera_threads;
  auto bus = unveil::OpenBus(flags.lcm_url);
  unveil::SimNode sim(bus.get(), config);
  ServoMonitor monitor;
  bus->subscribe(unveil::kServoStatusChannel, &ServoMonitor::HandleStatus, &monitor);
  bus->subscribe(unveil::kServoParamsChannel, &ServoMonitor::HandleParams, &monitor);
  std::unique_ptr<unveil::RunRecordWriter> writer;
  if (flags.out) writer = std::make_unique<unveil::RunRecordWriter>(*flags.out);
  unveil::InstallStopHandlers();
  const auto wall_start = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / (config.control_rate * flags.speed));
  auto next = wall_start;
  int last_second = -1;
  double settled_at = -1.0;  // when the servo first said "settled"
  double quiet_since = -1.0; // ... and since when, by its settle detector (s)
  long long late_steps = 0;  // steps that started over a period behind the wall clock
  while (!unveil::g_stop && sim.time() < flags.t_max) {
    sim.Publish();
    while (bus->handleTimeout(0) > 0) {
    }
    // The run's record: the arm and camera from here, the controller's
    // figures from the servo's last status (the cloud sizes from the frame).
    unveil::StepRecord row;
    row.step = sim.counters().states - 1;
    row.t = sim.time();
    row.X_WC = sim.X_WC();
    row.dist_roi = (row.X_WC.inverse() * config.scene.roi_center_W).norm();
    row.new_frame = sim.published_frame();
    if (monitor.last) row.diagnostics = monitor.last->diagnostics;
    row.diagnostics.n = sim.last_frame().n_ooi;
    row.diagnostics.m = sim.last_frame().n_obstacle;
    row.visible_ooi_px = sim.last_frame().visible_ooi_px;
    row.segmented_ooi_px = sim.last_frame().segmented_ooi_px;
    const bool settled = monitor.last && monitor.last->state == unveil::ServoState::kSettled;
    if (settled && settled_at < 0.0) {
      settled_at = sim.time();
      quiet_since = monitor.last->quiet_since_utime * 1e-6;
    }
    if (flags.stop_when_settled && settled) break;
    const unveil::Joints q = sim.q();
    sim.Advance();
    if (writer) {
      row.twist = sim.executed_twist();  // what the arm executed at this step
      sim.arm().Record(&row);
      row.arm->q = q;  // the joints at the step, before it moved
      writer->Row(row);
    }
    if (static_cast<int>(sim.time()) != last_second) {
      last_second = static_cast<int>(sim.time());
      const auto& c = sim.counters();
      std::fprintf(stderr, "unveil-sim: t %5.1f s  %s  OOI points %3d  twists %lld  bad %lld  frames %lld\n", sim.time(),
                   sim.stopped() ? "stopped" : "moving ", sim.last_frame().n_ooi, c.twists, c.bad_twists, c.frames);
    }
    // More than a period late (the machine was busy): slip the schedule
    // rather than catch up with a burst of states, which no real robot sends
    // and which overflows the subscribers' queues. Simulated time then lags
    // the wall clock; a shorter delay is made up within the next step.
    const auto step = std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    next += step;
    const auto now = std::chrono::steady_clock::now();
    if (now - next > step) {
      next = now;
      ++late_steps;
    }
    std::this_thread::sleep_until(next);
  }
  sim.FinishFrame();  // the frame still rendering, if any, is the last one seen
  const unveil::FinalPose final_pose = unveil::ComputeFinalPose(sim.X_WC(), config.scene.roi_center_W);
  std::printf("unveil-sim: %s, %.1f s simulated%s\n", flags.scene.c_str(), sim.time(),
              unveil::g_stop ? " (stopped by a signal)" : "");
  std::printf("  visible stalk points   %d at start, %d at the end (OOI pixels %d -> %d)\n", sim.first_frame().n_ooi,
              sim.last_frame().n_ooi, sim.first_frame().visible_ooi_px, sim.last_frame().visible_ooi_px);
  std::printf("  distance to ROI centre %.3f m (ROI radius %.3f m)\n", final_pose.dist_roi, config.scene.roi_radius);
  std::printf("  final theta            %.4f rad\n", final_pose.theta);
  if (settled_at >= 0.0) {
    std::printf("  settled                at %.2f s (the servo's status; quiet since %.2f s)\n", settled_at,
                quiet_since);
  } else {
    std::printf("  settled                no (by --t-max)\n");
  }
  std::printf("  commands received      %lld (%lld refused), arm stopped for %lld of %lld steps\n",
              sim.counters().twists, sim.counters().bad_twists, sim.counters().stopped_steps, sim.counters().states);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf("  real time              %.1f s wall for %.1f s simulated (x%.2f), %lld steps over a period late\n",
              wall, sim.time(), sim.time() / wall, late_steps);
  std::printf("  camera frames          %lld taken, %lld skipped (due while one was rendering), %lld published\n",
              sim.counters().frames, sim.counters().frames_skipped, sim.counters().clouds_published);
  if (writer) {
    unveil::RunSummary summary;
    summary.ooi_points_start = sim.first_frame().n_ooi;
    summary.ooi_points_end = sim.last_frame().n_ooi;
    summary.ooi_pixels_start = sim.first_frame().visible_ooi_px;
    summary.ooi_pixels_end = sim.last_frame().visible_ooi_px;
    summary.final_distance_roi = final_pose.dist_roi;
    summary.final_theta = final_pose.theta;
    summary.settled = settled_at >= 0.0;
    summary.duration_s = summary.settled ? quiet_since : flags.t_max;
    summary.frames = sim.counters().frames;
    summary.steps = sim.counters().states;
    summary.wall_time_s = wall;
    // The parameters the servo ran with, as it published them; the rates are the simulator's.
    nlohmann::ordered_json parameters = {{"camera_rate", unveil::JsonNumber(config.camera_rate)},
                                         {"control_rate", unveil::JsonNumber(config.control_rate)},
                                         {"t_max", unveil::JsonNumber(flags.t_max)}};
    if (monitor.params) {
      parameters["controller"] = monitor.params->controller;
      parameters.update(nlohmann::ordered_json::parse(monitor.params->parameters_json));
    } else {
      std::fprintf(stderr, "unveil-sim: no UNVEIL_SERVO_PARAMS received: run.json has no servo parameters\n");
      parameters["controller"] = nullptr;
    }
    writer->Finish(unveil::ExperimentSetupJson(config.scene, config.segmentation), parameters, summary,
                   sim.first_frame(), sim.last_frame());
    std::printf("  wrote %s/run.csv, run.json, initial.png, final.png\n", flags.out->c_str());
  }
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
  app.add_option("--out", flags.out, "write run.csv, run.json, initial.png and final.png here");
  app.add_option("--camera-threads", flags.camera_threads,
                 "threads rendering the camera (default: the scene's, 0 = one per core)");
  app.add_flag("--stop-when-settled", flags.stop_when_settled, "stop when the servo's status says settled");
  return unveil::RunCli("unveil-sim", app, argc, argv, [&flags]() { return Run(flags); });
}
