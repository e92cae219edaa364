/// unveil-ur-node: the C++ half of unveil-ur, the UR5e driver. The Python
/// bridge on ur_rtde (scripts/unveil_ur.py) starts it and talks to it
/// through its standard input (one state record per RTDE period) and
/// output (one command record back; lib/ur/bridge_records.h):
///
///   unveil-ur-node --cell data/scenes/vine.yaml [--lcm-url URL] [--log FILE]
///                  [--command-timeout S] [--max-joint-speed RAD_S] [--dry-run]
///
/// It executes UNVEIL_TWIST through the simulator's code, stops the arm when
/// no valid twist has come within the command timeout, halts it for good on
/// a protective or emergency stop, and publishes UNVEIL_ROBOT_STATE and
/// UNVEIL_ROBOT_STATUS. One line per second and a summary on stderr; it ends
/// when its standard input does (the bridge has stopped).

#include <csignal>
#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "app/cli.h"
#include "app/lcm_process.h"
#include "lib/common/field_table.h"
#include "lib/robot/robot_cell.h"
#include "lib/ur/ur_node.h"

namespace {

struct Flags {
  std::string cell, lcm_url{unveil::kDefaultLcmUrl};
  std::optional<std::string> log;
  unveil::UrNodeConfig node;
};

int Run(const Flags& flags) {
  const unveil::RobotCell cell = unveil::LoadRobotCellFile(flags.cell);
  auto bus = unveil::OpenBus(flags.lcm_url);
  unveil::UrNode node(bus.get(), cell.model, flags.node);
  std::optional<std::ofstream> log_file;
  std::optional<unveil::CsvTableWriter<unveil::UrNodeStep>> log;
  if (flags.log) {
    log_file.emplace(unveil::OpenOutputFile(*flags.log));
    log.emplace(&*log_file, unveil::UrNodeStepFields(), *flags.log);
  }
  // The bridge's end is seen as the end of the states; a closed command pipe
  // is an error of the write, not a signal that kills the summary.
  std::signal(SIGPIPE, SIG_IGN);
  unveil::InstallStopHandlers();
  unveil::UrStateReader states(unveil::ByteSource::FromDescriptor(0, "state pipe"));
  const unveil::UrDriver& driver = node.driver();
  const long long n = unveil::RunUrNode(&states, 1, &node, log ? &*log : nullptr, [&]() {
    const auto& c = driver.counters();
    std::fprintf(stderr, "unveil-ur-node: %s%s  states %lld  twists %lld  stale %lld  bad %lld  %s\n",
                 unveil::UrDriverModeName(driver.mode()), flags.node.dry_run ? " (dry run)" : "", c.states, c.twists,
                 c.stale_twists, c.bad_twists, driver.reason().c_str());
  });
  const auto& c = driver.counters();
  std::fprintf(stderr,
               "unveil-ur-node: %lld states (%lld not measurements), %lld twists accepted (%lld stale, %lld bad), "
               "arm stopped for %lld periods; ended %s%s%s\n",
               n, c.bad_states, c.twists, c.stale_twists, c.bad_twists, c.stopped_steps,
               unveil::UrDriverModeName(driver.mode()), driver.reason().empty() ? "" : ": ", driver.reason().c_str());
  if (!node.last_error().empty()) std::fprintf(stderr, "unveil-ur-node: last refused twist: %s\n", node.last_error().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  CLI::App app{"unveil-ur-node: the UR5e driver's node between LCM and the ur_rtde bridge (scripts/unveil_ur.py)"};
  const unveil::UrNodeConfig defaults;
  app.add_option("--cell", flags.cell, "scene or experiment file: the arm's base and the camera's mount")->required();
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default on this host, 4 MB receive buffer)");
  app.add_option("--log", flags.log, "write each period's state, decision and joint speeds here (CSV)");
  app.add_option("--command-timeout", flags.node.driver.command_timeout,
                 "stop the arm when no valid twist has come for this long (s, default " +
                     unveil::FormatNumber(defaults.driver.command_timeout, 0) + ")");
  app.add_option("--max-joint-speed", flags.node.driver.max_joint_speed,
                 "joint speed limit (rad/s, every joint, default " +
                     unveil::FormatNumber(defaults.driver.max_joint_speed, 0) + "; the UR5e's is pi)");
  app.add_flag("--dry-run", flags.node.dry_run, "say on the status channel that no command reaches the arm");
  return unveil::RunCli("unveil-ur-node", app, argc, argv, [&flags]() { return Run(flags); });
}
