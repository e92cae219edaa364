/// unveil-servo: the unveiling servo as an LCM process.
///
///   unveil-servo --scene data/scenes/vine.yaml [--params FILE] [--lcm-url URL]
///
/// Subscribes UNVEIL_CLOUD and UNVEIL_ROBOT_STATE, answers the newest robot
/// state with UNVEIL_TWIST (zero, with the reason in the status, when its
/// input is stale, invalid or missing; states that queued up while it was
/// busy are run through the task but not answered) and publishes UNVEIL_SERVO_STATUS at
/// --status-rate and at once on a change of state or reason. The ROI comes
/// from the scene file; so do the arm's base, camera mount, tool and safety
/// planes, for the safety filter that guards each twist (on by default;
/// lib/servo/servo_node.h).
/// One line per second on stderr; stops on SIGINT/SIGTERM.

#include <chrono>
#include <memory>
#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "app/cli.h"
#include "app/lcm_process.h"
#include "app/safety_cli.h"
#include "lib/common/field_table.h"
#include "lib/controller/task_params_file.h"
#include "lib/lcm/log_event.h"
#include "lib/servo/servo_node.h"
#include "lib/loop/roi_file.h"

namespace {

struct Flags {
  std::string scene, lcm_url{unveil::kDefaultLcmUrl};
  std::optional<std::string> params, log, controller;
  unveil::SafetyFlags safety;
  double t_max{0.0};
  double status_rate{1.0 / unveil::ServoNodeConfig().status_period};
};

const char* StateName(unveil::ServoState s) {
  switch (s) {
    case unveil::ServoState::kWaiting: return "waiting";
    case unveil::ServoState::kReaching: return "reaching";
    case unveil::ServoState::kUnveiling: return "unveiling";
    case unveil::ServoState::kSettled: return "settled";
    case unveil::ServoState::kStopped: return "stopped";
  }
  return "?";
}

int Run(const Flags& flags) {
  const unveil::RoiDescription roi = unveil::LoadRoiFile(flags.scene);
  unveil::ServoNodeConfig config;
  if (flags.params) config.task = unveil::LoadTaskParams(*flags.params, config.task);
  unveil::ApplyControllerFlag(flags.controller, &config.task);
  unveil::RequireScoredViews(config.task, "unveil-servo");
  config.SetRoi(roi);
  config.safety = unveil::SafetyFromFlags(flags.safety, unveil::kServoSafetyByDefault);
  if (config.safety) config.cell = unveil::LoadSafetyCell(flags.scene);
  UNVEIL_THROW_UNLESS(flags.status_rate >= 10.0 && flags.status_rate <= 1000.0,
                      "--status-rate must be in [10, 1000] Hz, got " << flags.status_rate);
  config.status_period = 1.0 / flags.status_rate;
  auto bus = unveil::OpenBus(flags.lcm_url);
  // The servo's own log: every message it handled and published, in order.
  std::unique_ptr<lcm::LogFile> log;
  unveil::ServoNode::Recorder recorder;
  if (flags.log) {
    log = std::make_unique<lcm::LogFile>(*flags.log, "w");
    UNVEIL_THROW_UNLESS(log->good(), "--log " << *flags.log << ": cannot open for writing");
    recorder = [&log](const std::string& channel, const void* data, int size) {
      unveil::WriteLogEvent(log.get(), channel, data, size,
                            std::chrono::duration_cast<std::chrono::microseconds>(
                                std::chrono::system_clock::now().time_since_epoch()).count());
    };
  }
  unveil::ServoNode servo(bus.get(), config, recorder);
  unveil::InstallStopHandlers();
  const auto start = std::chrono::steady_clock::now();
  auto next_line = start;
  while (!unveil::g_stop) {
    servo.Spin(50);
    const auto now = std::chrono::steady_clock::now();
    if (flags.t_max > 0 && std::chrono::duration<double>(now - start).count() > flags.t_max) break;
    if (now >= next_line) {
      next_line += std::chrono::seconds(1);
      const auto& c = servo.counters();
      const auto& s = servo.status();
      std::fprintf(stderr, "unveil-servo: %-9s (%s)  n %4d  active pairs %5d  twists %lld  clouds %lld  bad %lld\n",
                   StateName(s.state), unveil::ToString(s.diagnostics.status).c_str(), s.diagnostics.n,
                   s.diagnostics.active_pairs, c.twists, c.clouds,
                   c.bad_clouds + c.bad_states);
    }
  }
  const auto& c = servo.counters();
  std::printf("unveil-servo: %lld twists for %lld robot states, %lld clouds, %lld statuses; %lld states superseded "
              "by a newer one before their answer; refused %lld clouds, %lld states; ignored %lld clouds out of "
              "order; %lld robot clock resets%s%s\n",
              c.twists, c.states, c.clouds, c.statuses, c.superseded_states, c.bad_clouds, c.bad_states,
              c.out_of_order_clouds, c.clock_resets,
              servo.safety() ? ("; safety filter changed " + std::to_string(c.safety_changed) + " twists (" +
                                std::to_string(c.safety_infeasible) + " to zero), " +
                                std::to_string(c.cell_mismatches) + " states off the cell's kinematics")
                                   .c_str()
                             : "",
              c.last_error.empty() ? "" : (" (last: " + c.last_error + ")").c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  CLI::App app{"unveil-servo: the unveiling servo as an LCM process"};
  app.add_option("--scene", flags.scene,
                 "scene (or experiment) file: its roi: {center, radius} in the world, and for the safety filter its "
                 "robot: {base, tool, safety_planes} and camera: {mount} (nothing else of it is read)")
      ->required();
  app.add_option("--params", flags.params, "servo task parameters (YAML; default the paper's experiment)");
  unveil::AddControllerFlag(app, &flags.controller);
  unveil::AddSafetyFlags(app, &flags.safety,
                         unveil::SafetyFlagHelp(unveil::kServoSafetyByDefault) + "; its map from the clouds the servo takes");
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default on this host, 4 MB receive buffer)");
  app.add_option("--log", flags.log,
                 "record every message the servo handled and published to this LCM log (complete, in "
                 "order: unveil-replay --input FILE replays it exactly)");
  app.add_option("--status-rate", flags.status_rate,
                 "status messages per second (default " + unveil::FormatNumber(flags.status_rate, 0) +
                     "; at once on a change of state)");
  app.add_option("--t-max", flags.t_max, "stop after this many wall-clock seconds (0: run until a signal)");
  return unveil::RunCli("unveil-servo", app, argc, argv, [&flags]() { return Run(flags); });
}
