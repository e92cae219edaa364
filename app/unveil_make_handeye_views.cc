/// unveil-make-handeye-views: a hand-eye calibration's images in the
/// simulator: a chessboard on the table of a scene's cell, the arm's camera
/// viewing it from several flange poses (sim/handeye_views.h); writes the
/// images and the pairs file unveil-handeye reads.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app/cli.h"
#include "lib/common/yaml_reader.h"
#include "sim/handeye_views.h"
#include "sim/scene_file.h"

namespace {

struct Flags {
  std::string scene{UNVEIL_DEFAULT_SCENE};
  std::string out;
  int poses{unveil::HandEyeViewParams().poses};
  unsigned seed{unveil::HandEyeViewParams().seed};
  std::vector<double> board_position{0.30, 0.35, 0.0};
  std::vector<int> inner_corners{unveil::ChessboardSpec().cols, unveil::ChessboardSpec().rows};
  double square{0.02};
  std::optional<std::vector<double>> true_mount;
};

int Run(const Flags& flags) {
  using namespace unveil;
  const SceneDescription scene = LoadSceneFile(flags.scene);
  Ur5eModel truth = RobotOf(scene);
  if (flags.true_mount) truth.X_EC = PoseFromXyzRpyDegrees(*flags.true_mount, "--true-mount");
  ChessboardSpec board;
  board.cols = flags.inner_corners[0];
  board.rows = flags.inner_corners[1];
  board.square = flags.square;
  board.Validate();
  // Face up on the table: the board's z (into it) along the world's −z.
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_WT.translation() << flags.board_position[0], flags.board_position[1], flags.board_position[2];
  HandEyeViewParams params;
  params.poses = flags.poses;
  params.seed = flags.seed;
  const std::vector<Joints> views = HandEyeViews(truth, board, X_WT, scene.start_joints, params);
  const std::string pairs = WriteHandEyeViews(truth, scene.camera, board, X_WT, views, flags.out);
  std::printf("wrote %zu views of a %d x %d board (%.0f mm squares) and %s\n", views.size(), board.cols,
              board.rows, 1e3 * board.square, pairs.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  CLI::App app{"unveil-make-handeye-views: a hand-eye calibration's images in the simulator (docs/real-cell.md)"};
  app.add_option("--scene", flags.scene, "the scene file whose arm, camera and mount to use (default " +
                                             flags.scene + ")");
  app.add_option("--out", flags.out, "the folder for the images and pairs.yaml")->required();
  app.add_option("--poses", flags.poses, "how many flange poses (default " + std::to_string(flags.poses) + ")")
      ->check(CLI::Range(3, 200));
  app.add_option("--seed", flags.seed, "draws the poses (default " + std::to_string(flags.seed) + ")");
  app.add_option("--board-position", flags.board_position,
                 "x y z of the board's first inner corner on the table, world frame, m (default 0.30 0.35 0)")
      ->expected(3);
  app.add_option("--inner-corners", flags.inner_corners, "corners per row and per column (default 9 6)")
      ->expected(2);
  app.add_option("--square", flags.square, "a square's side, m (default 0.02)");
  app.add_option("--true-mount", flags.true_mount,
                 "x y z roll pitch yaw (m, degrees): where the camera really sits on the flange, when not where "
                 "the scene file says")
      ->expected(6);
  return unveil::RunCli("unveil-make-handeye-views", app, argc, argv, [&] { return Run(flags); });
}
