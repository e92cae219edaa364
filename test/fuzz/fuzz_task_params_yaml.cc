// Controller parameter files (--params), then one control cycle with them.
#include "lib/controller/task_params_file.h"
#include "lib/controller/unveil_task.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  fuzz::ParseFile(fuzz::WriteInput("params.yaml", data, size), [](const std::string& path) {
    const UnveilTaskParams params = LoadTaskParams(path, UnveilTaskParams::PaperExperiment());
    // What was accepted runs: a finite twist within the limits it states.
    UnveilTask task(params);
    Points3 ooi(3, 1), obstacle(3, 1);
    ooi << 0.0, 0.0, 0.4;
    obstacle << 0.005, 0.0, 0.2;
    task.setCameraPose(Eigen::Isometry3d::Identity());
    task.setRoiCenter(Eigen::Vector3d(0.05, 0.0, 0.5));
    task.setPointsAt(Eigen::Isometry3d::Identity(), ooi, obstacle);
    task.computeControlLaw();
    const Twist twist = task.twist();
    if (!twist.allFinite() || twist.head<3>().norm() > params.max_linear_speed * (1 + 1e-9) ||
        twist.tail<3>().norm() > params.max_angular_speed * (1 + 1e-9)) {
      std::abort();
    }
  });
  return 0;
}
