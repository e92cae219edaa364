// Scene files (--scene), then the robot they describe at its start joints.
#include "sim/scene_file.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  fuzz::ParseFile(fuzz::WriteInput("scene.yaml", data, size), [](const std::string& path) {
    const SceneDescription scene = LoadSceneFile(path);
    const Ur5eModel robot = RobotOf(scene);
    if (!CameraPose(robot, scene.start_joints).matrix().allFinite()) std::abort();
  });
  return 0;
}
