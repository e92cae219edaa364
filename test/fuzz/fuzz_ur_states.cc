// unveil-ur-node's state pipe (lib/ur/bridge_records.h) into the driver
// (lib/robot/ur_driver.h): the input's bytes, in short reads, read record by
// record and stepped, with a twist offered between states (its six values
// and state time from the input too). Every command is finite and within
// the speed limit, none moves the arm for a state that is not running
// normally, and a refusal of the stream is one line naming it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "lib/common/check.h"
#include "lib/ur/bridge_records.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  std::size_t at = 0;
  UrStateReader reader(ByteSource(
      [&](char* buffer, std::size_t n) {
        const std::size_t k = std::min({n, size - at, std::size_t{1} + (at * 2654435761u) % 97});
        std::memcpy(buffer, data + at, k);
        at += k;
        return k;
      },
      "fuzz pipe"));
  UrDriverConfig config;
  UrDriver driver(Ur5eModel{}, config);
  try {
    while (const std::optional<UrState> state = reader.Next()) {
      const UrCommand command = driver.Step(*state);
      const bool normal = state->safety_mode == kUrSafetyNormal || state->safety_mode == kUrSafetyReduced;
      if (!command.qdot.allFinite() || command.qdot.cwiseAbs().maxCoeff() > config.max_joint_speed * (1 + 1e-12) ||
          (command.speed && (!normal || state->robot_mode != kUrRobotModeRunning))) {
        std::abort();
      }
      // The twist: the state's joint speeds, as six numbers of the input.
      Twist V_C;
      for (int i = 0; i < 6; ++i) V_C[i] = state->qdot[i];
      driver.watchdog()->Offer(V_C.allFinite() ? std::optional<Twist>(V_C) : std::nullopt, state->utime,
                               driver.now_us());
    }
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz pipe: state ", 0) != 0 || what.find('\n') != std::string::npos) {
      std::fprintf(stderr, "fuzz: the refusal is not one line naming the pipe: %s\n", what.c_str());
      std::abort();
    }
  }
  return 0;
}
