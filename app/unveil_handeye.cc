/// unveil-handeye: the camera's mount on the flange from a hand-eye pairs
/// file (lib/calibration/hand_eye_file.h): the chessboard found in each
/// image, the mount solved (lib/calibration/hand_eye.h) and written in the
/// form a scene or experiment file takes; --check compares it with a
/// file's mount.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "app/cli.h"
#include "lib/calibration/hand_eye_file.h"
#include "lib/common/yaml_reader.h"
#include "lib/robot/robot_cell.h"

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Flags {
  std::string pairs;
  std::optional<std::string> out;
  std::optional<std::string> check;
  double tolerance_mm{1.0};
  double tolerance_deg{0.1};
};

int Run(const Flags& flags) {
  using namespace unveil;
  UNVEIL_THROW_UNLESS(flags.tolerance_mm > 0.0 && flags.tolerance_deg > 0.0,
                      "--tolerance-mm and --tolerance-deg must be > 0, got " << flags.tolerance_mm << ", "
                                                                             << flags.tolerance_deg);
  const HandEyePairsFile file = LoadHandEyePairs(flags.pairs);
  const HandEyeFileResult calibrated = CalibrateFromPairs(file, flags.pairs);
  for (std::size_t i = 0; i < file.poses.size(); ++i) {
    const std::optional<ChessboardView>& view = calibrated.views[i];
    if (view) {
      std::printf("%s: the board at %.3f m, its corners reprojected to %.2f px rms\n", file.poses[i].image.c_str(),
                  view->X_CT.translation().norm(), view->reprojection_rms);
    } else {
      std::printf("%s: the board is not found whole: left out\n", file.poses[i].image.c_str());
    }
  }
  const HandEyeResult& result = calibrated.result;
  const Eigen::Vector3d t = result.X_EC.translation(), rpy = RpyDegreesFromRotation(result.X_EC.rotation());
  std::printf("mount: position [%.5f, %.5f, %.5f] m, rpy [%.4f, %.4f, %.4f] deg (flange frame)\n", t.x(), t.y(),
              t.z(), rpy.x(), rpy.y(), rpy.z());
  const HandEyeResiduals& r = result.residuals;
  std::printf("the board in the base from each of %zu poses: within %.3f mm rms (max %.3f, %s), "
              "%.4f deg rms (max %.4f)\n",
              calibrated.used.size(), 1e3 * r.translation_rms, 1e3 * r.translation_max,
              file.poses[calibrated.used[static_cast<std::size_t>(
                             std::max_element(r.translation.begin(), r.translation.end()) - r.translation.begin())]]
                  .image.c_str(),
              r.rotation_rms / kDeg, r.rotation_max / kDeg);
  const std::string out =
      flags.out.value_or((std::filesystem::path(flags.pairs).parent_path() / "mount.yaml").string());
  SaveMountFile(out, result.X_EC, r, flags.pairs, static_cast<int>(file.poses.size()),
                static_cast<int>(calibrated.used.size()));
  std::printf("wrote %s\n", out.c_str());
  if (!flags.check) return 0;
  const Eigen::Isometry3d X_EC_file = LoadRobotCellFile(*flags.check).model.X_EC;
  const double dt = (X_EC_file.translation() - result.X_EC.translation()).norm();
  const double da = Eigen::AngleAxisd(X_EC_file.rotation().transpose() * result.X_EC.rotation()).angle();
  const bool agrees = 1e3 * dt <= flags.tolerance_mm && da / kDeg <= flags.tolerance_deg;
  std::printf("%s: its mount %s the calibrated one: %.3f mm and %.4f deg apart (tolerance %g mm, %g deg)\n",
              flags.check->c_str(), agrees ? "agrees with" : "DIFFERS from", 1e3 * dt, da / kDeg, flags.tolerance_mm,
              flags.tolerance_deg);
  return agrees ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  CLI::App app{"unveil-handeye: the camera's mount on the flange from images of a chessboard taken from several "
               "flange poses (docs/real-cell.md)"};
  app.add_option("--pairs", flags.pairs, "the pairs file: intrinsics, board, poses with their images")
      ->required();
  app.add_option("--out", flags.out, "the mount file to write (default: mount.yaml beside the pairs)");
  app.add_option("--check", flags.check,
                 "a scene or experiment file whose camera mount to compare: exit 1 when it differs by more "
                 "than the tolerance");
  app.add_option("--tolerance-mm", flags.tolerance_mm, "--check's tolerance on the position (default 1 mm)");
  app.add_option("--tolerance-deg", flags.tolerance_deg, "--check's tolerance on the rotation (default 0.1 deg)");
  return unveil::RunCli("unveil-handeye", app, argc, argv, [&] { return Run(flags); });
}
