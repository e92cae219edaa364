// The soak: the simulator and the servo as the LCM nodes
// unveil-sim and unveil-servo run (SimNode, ServoNode), on one in-process bus
// (memq://), in lock step at 500 Hz and as fast as the machine goes, for
// --minutes of simulated time. Every camera frame is rendered (15 Hz: in
// lock step, faster than real time, a worker thread would skip most), and
// 10 % of the clouds are lost and the rest 30 ms late on the way. Every
// simulated minute (--restart-every) the simulator restarts (a new SimNode: a
// robot whose clock begins again); the servo runs throughout, as a
// long-lived process would.
//
// Checked, with one line per simulated minute and a summary:
// - resident memory is flat: from the end of the first minute (caches warm)
//   to the end, it grows by no more than --rss-growth-mb (not in a sanitizer
//   build, whose runtime keeps memory by design);
// - no queue grows: the bus is empty after every step, no step handles more
//   than the five messages a step can cause, and the simulator never holds
//   more than two clouds in flight;
// - every message is accounted for, on every channel: what was published was
//   received, and what was received was taken or refused with a count.
// Exit 0 when every check holds, 1 otherwise (the line says which), 2 for a
// bad flag. Usage: lcm_soak [--minutes M] [--rss-growth-mb MB] [--restart-every S] [--scene FILE]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "lib/lcm/channels.h"
#include "lib/servo/servo_node.h"
#include "sim/lcm/sim_node.h"

namespace unveil {
namespace {

// Under a sanitizer, resident memory grows by design (ASan keeps freed
// blocks in quarantine, TSan its shadow of every access): the check of it is
// skipped there, and LeakSanitizer looks for leaks instead.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define UNVEIL_SOAK_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define UNVEIL_SOAK_SANITIZED 1
#endif
#ifdef UNVEIL_SOAK_SANITIZED
constexpr bool kResidentMemoryIsChecked = false;
#else
constexpr bool kResidentMemoryIsChecked = true;
#endif

double ResidentMb() {
  std::ifstream statm("/proc/self/statm");
  long long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// Counts what the bus delivers on a channel.
struct Delivered {
  long long count{0};
  void Handle(const lcm::ReceiveBuffer*, const std::string&) { ++count; }
};

int Fail(const std::string& what) {
  std::printf("lcm_soak: FAILED: %s\n", what.c_str());
  return 1;
}

int Run(double minutes, double rss_growth_mb, double restart_every, const std::string& scene_path) {
  lcm::LCM bus("memq://");
  if (!bus.good()) return Fail("memq:// LCM failed");
  SimNodeConfig sim_config;
  sim_config.scene = LoadSceneFile(scene_path);
  sim_config.cloud_loss = 0.1;
  sim_config.cloud_delay = 0.03;
  ServoNodeConfig servo_config;
  servo_config.roi_center_W = sim_config.scene.roi_center_W;
  servo_config.task.reaching.roi_radius = sim_config.scene.roi_radius;
  const char* channels[] = {kRobotStateChannel, kCloudChannel, kTwistChannel, kServoStatusChannel,
                            kServoParamsChannel};
  Delivered delivered[5];
  for (int i = 0; i < 5; ++i) bus.subscribe(channels[i], &Delivered::Handle, &delivered[i]);
  ServoNode servo(&bus, servo_config);

  const long long steps_per_minute = static_cast<long long>(60.0 * sim_config.control_rate);
  const long long total_steps = static_cast<long long>(minutes * static_cast<double>(steps_per_minute));
  const long long steps_per_restart = std::max(1LL, static_cast<long long>(restart_every * sim_config.control_rate));
  SimNodeCounters sims;  // over every simulator's run
  std::unique_ptr<SimNode> sim;
  int most_events = 0;
  std::size_t most_in_flight = 0;
  double rss_start = 0.0;
  const auto wall_start = std::chrono::steady_clock::now();
  std::printf("lcm_soak: %.1f simulated minutes at %.0f Hz, %s, the simulator restarted every %g s\n", minutes,
              sim_config.control_rate, scene_path.c_str(), restart_every);
  for (long long step = 0; step < total_steps; ++step) {
    if (step % steps_per_restart == 0) {
      if (sim) {
        sim->FinishFrame();
        sims += sim->counters();
      }
      sim.reset();
      sim = std::make_unique<SimNode>(&bus, sim_config);
    }
    const int events = sim->LockStep(&bus, [&]() {
      most_in_flight = std::max(most_in_flight, sim->clouds_in_flight());
      return true;
    });
    most_events = std::max(most_events, events);
    if ((step + 1) % steps_per_minute == 0 || step + 1 == total_steps) {
      const double rss = ResidentMb();
      if (step + 1 == steps_per_minute) rss_start = rss;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      std::printf("  t %6.1f min  wall %7.1f s  resident %7.1f MB  twists %9lld  clouds %7lld  out of order %lld  "
                  "clock resets %lld\n",
                  static_cast<double>(step + 1) / static_cast<double>(steps_per_minute), wall, rss,
                  servo.counters().twists, servo.counters().clouds, servo.counters().out_of_order_clouds,
                  servo.counters().clock_resets);
      std::fflush(stdout);
    }
  }
  sim->FinishFrame();
  DrainBus(&bus);
  sims += sim->counters();
  const double rss_end = ResidentMb();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const ServoNodeCounters& c = servo.counters();
  std::printf("lcm_soak: %.1f simulated minutes in %.1f s of wall time (x%.1f real time)\n", minutes, wall,
              minutes * 60.0 / wall);
  std::printf("  resident memory        %.1f MB after the first minute, %.1f MB at the end (%+.1f MB)\n", rss_start,
              rss_end, rss_end - rss_start);
  std::printf("  robot states           %lld published, %lld delivered, %lld taken, %lld refused\n", sims.states,
              delivered[0].count, c.states, c.bad_states);
  std::printf("  clouds                 %lld frames: %lld lost on the way, %lld published, %lld delivered, "
              "%lld taken, %lld refused, %lld out of order\n",
              sims.frames, sims.clouds_lost, sims.clouds_published, delivered[1].count, c.clouds, c.bad_clouds,
              c.out_of_order_clouds);
  std::printf("  twists                 %lld published, %lld delivered, %lld taken by the simulators, %lld refused, "
              "%lld stale\n",
              c.twists, delivered[2].count, sims.twists, sims.bad_twists, sims.stale_twists);
  std::printf("  statuses, parameters   %lld and %lld published, %lld and %lld delivered\n", c.statuses, c.params,
              delivered[3].count, delivered[4].count);
  std::printf("  queues                 at most %d messages handled in a step, %zu clouds in flight; "
              "%lld robot clock resets\n",
              most_events, most_in_flight, c.clock_resets);
  const long long restarts = (total_steps + steps_per_restart - 1) / steps_per_restart - 1;
  if (!kResidentMemoryIsChecked) {
    std::printf("  (a sanitizer build: resident memory is not checked; LeakSanitizer checks for leaks)\n");
  } else if (minutes >= 2.0 && rss_end - rss_start > rss_growth_mb) {
    return Fail("resident memory grew by " + std::to_string(rss_end - rss_start) + " MB, over " +
                std::to_string(rss_growth_mb));
  }
  if (most_events > 5) return Fail("a step handled " + std::to_string(most_events) + " messages");
  if (most_in_flight > 2) return Fail(std::to_string(most_in_flight) + " clouds in flight");
  if (sims.states != total_steps || delivered[0].count != sims.states || c.states + c.bad_states != sims.states ||
      c.bad_states != 0) {
    return Fail("robot states do not add up");
  }
  if (sims.frames != sims.clouds_lost + sims.clouds_published || delivered[1].count != sims.clouds_published ||
      c.clouds + c.bad_clouds + c.out_of_order_clouds != sims.clouds_published || c.bad_clouds != 0) {
    return Fail("clouds do not add up");
  }
  // One twist per state; each reaches the simulator of its time.
  if (c.twists != c.states || delivered[2].count != c.twists ||
      sims.twists + sims.bad_twists + sims.stale_twists != c.twists || sims.bad_twists + sims.stale_twists != 0) {
    return Fail("twists do not add up");
  }
  if (delivered[3].count != c.statuses || delivered[4].count != c.params) return Fail("statuses do not add up");
  if (c.clock_resets != restarts) {
    return Fail(std::to_string(c.clock_resets) + " clock resets for " + std::to_string(restarts) + " restarts");
  }
  // Each restart can cost the new camera's first cloud, which arrives
  // before the new robot's first state (out of order until then).
  if (c.out_of_order_clouds > restarts) return Fail("clouds out of order beyond the restarts");
  std::printf("lcm_soak: every check holds\n");
  return 0;
}

}  // namespace
}  // namespace unveil

int main(int argc, char** argv) {
  double minutes = 30.0, rss_growth_mb = 16.0, restart_every = 60.0;
  std::string scene = UNVEIL_DATA_DIR "/scenes/vine.yaml";
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if ((flag == "--minutes" || flag == "--rss-growth-mb" || flag == "--restart-every" || flag == "--scene") &&
        i + 1 < argc) {
      const std::string value = argv[++i];
      char* end = nullptr;
      if (flag == "--scene") {
        scene = value;
        continue;
      }
      const double v = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0' || !(v > 0)) {
        std::fprintf(stderr, "lcm_soak: %s must be a number > 0, got '%s'\n", flag.c_str(), value.c_str());
        return 2;
      }
      (flag == "--minutes" ? minutes : flag == "--restart-every" ? restart_every : rss_growth_mb) = v;
    } else {
      std::fprintf(stderr, "lcm_soak: unknown or incomplete flag '%s' (usage: lcm_soak [--minutes M] "
                           "[--rss-growth-mb MB] [--restart-every S] [--scene FILE])\n", flag.c_str());
      return 2;
    }
  }
  try {
    return unveil::Run(minutes, rss_growth_mb, restart_every, scene);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lcm_soak: %s\n", e.what());
    return 2;
  }
}
