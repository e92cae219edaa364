// ur_twist_source URL SECONDS SILENT_FROM SILENT_FOR SEED STATUS_OUT: the
// servo's side of the UR driver's process test (ur_driver_process_test.sh).
// It answers each UNVEIL_ROBOT_STATE with a twist for that state: mostly
// servo-sized, 2 % a hundred times larger, 1 % with a NaN, over SECONDS of
// the states' clock, except from SILENT_FROM for SILENT_FOR seconds (after
// the first state), when it sends nothing; or until the states stop. It writes the UNVEIL_ROBOT_STATUS
// messages it saw to STATUS_OUT, one line each: utime, mode, safety mode,
// reason.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"

namespace {

struct Source {
  lcm::LCM* bus;
  double seconds, silent_from, silent_for;
  std::mt19937 rng;
  std::ofstream status;
  std::optional<std::int64_t> first;
  std::int64_t last{0};
  long long answered{0}, states{0};

  void OnState(const lcm::ReceiveBuffer* buffer, const std::string&) {
    unveil::robot_state_t message;
    std::string why;
    if (!unveil::DecodeMessage(buffer->data, buffer->data_size, &message, &why)) return;
    ++states;
    if (!first) first = message.utime;
    last = message.utime;
    const double t = static_cast<double>(message.utime - *first) * 1e-6;
    if (t >= silent_from && t < silent_from + silent_for) return;
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    unveil::Twist V_C;
    for (int i = 0; i < 3; ++i) V_C[i] = 0.05 * unit(rng);
    for (int i = 3; i < 6; ++i) V_C[i] = 0.3 * unit(rng);
    const double kind = 0.5 * (unit(rng) + 1.0);
    if (kind < 0.02) V_C *= 100.0;
    unveil::twist_t twist = unveil::ToTwistMessage(V_C, message.utime);
    if (kind >= 0.02 && kind < 0.03) twist.w[1] = std::numeric_limits<double>::quiet_NaN();
    bus->publish(unveil::kTwistChannel, &twist);
    ++answered;
  }

  void OnStatus(const lcm::ReceiveBuffer* buffer, const std::string&) {
    unveil::robot_status_t m;
    std::string why;
    if (!unveil::DecodeMessage(buffer->data, buffer->data_size, &m, &why)) return;
    status << m.utime << "," << static_cast<int>(m.mode) << "," << m.safety_mode << "," << static_cast<int>(m.dry_run)
           << "," << m.reason << "\n";
    status.flush();
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: ur_twist_source URL SECONDS SILENT_FROM SILENT_FOR SEED STATUS_OUT\n");
    return 2;
  }
  lcm::LCM bus(argv[1]);
  if (!bus.good()) {
    std::fprintf(stderr, "ur_twist_source: cannot open %s\n", argv[1]);
    return 1;
  }
  Source source{&bus, std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4]),
                std::mt19937(static_cast<unsigned>(std::atoi(argv[5]))), std::ofstream(argv[6]), {}, 0, 0, 0};
  bus.subscribe(unveil::kRobotStateChannel, &Source::OnState, &source);
  bus.subscribe(unveil::kRobotStatusChannel, &Source::OnStatus, &source);
  // Until SECONDS of states, or the states stop for 2 s (60 s for the first).
  auto heard = std::chrono::steady_clock::now();
  long long seen = 0;
  while (!source.first || static_cast<double>(source.last - *source.first) * 1e-6 < source.seconds) {
    bus.handleTimeout(100);
    const auto now = std::chrono::steady_clock::now();
    if (source.states != seen) {
      seen = source.states;
      heard = now;
    } else if (now - heard > std::chrono::seconds(source.first ? 2 : 60)) {
      std::fprintf(stderr, "ur_twist_source: no robot state for %d s\n", source.first ? 2 : 60);
      break;
    }
  }
  std::printf("ur_twist_source: %lld states seen, %lld answered\n", source.states, source.answered);
  return 0;
}
