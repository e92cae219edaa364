// Hand-eye pairs files (unveil-handeye --pairs): read, and the mount judged
// by every pose read; a refusal is one line naming the file.
#include "lib/calibration/hand_eye_file.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  fuzz::ParseFile(fuzz::WriteInput("pairs.yaml", data, size), [](const std::string& path) {
    const HandEyePairsFile file = LoadHandEyePairs(path);
    if (file.poses.size() < 3 || !(file.intrinsics.fx > 0) || !(file.board.square > 0)) std::abort();
    std::vector<HandEyePair> pairs;
    for (const HandEyePose& pose : file.poses) {
      if (!pose.X_BE.matrix().allFinite()) std::abort();
      pairs.push_back({pose.X_BE, Eigen::Isometry3d::Identity()});
    }
    const HandEyeResiduals r = MountResiduals(pairs, Eigen::Isometry3d::Identity());
    if (!std::isfinite(r.translation_rms) || !std::isfinite(r.rotation_rms)) std::abort();
  });
  return 0;
}
