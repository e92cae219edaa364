// LCM log files (unveil-replay --log): every event through the servo node.
#include <sstream>

#include <Eigen/Core>

#include "lib/replay/lcm_log_replay.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  fuzz::ParseFile(fuzz::WriteInput("run.lcm", data, size), [](const std::string& path) {
    ServoNodeConfig config;
    config.roi_center_W = Eigen::Vector3d(0.4, 0.0, 0.3);
    std::ostringstream csv;  // the replay CSV, written as unveil-replay writes it
    ReplayLcmLog(path, config, &csv);
  });
  return 0;
}
