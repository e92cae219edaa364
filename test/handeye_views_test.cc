// Hand-eye calibration in the simulator: a chessboard on the table, the
// arm's camera rendering it from 15 poses, the board found in each image,
// and the mount solved from the pairs (flange pose, board pose).
#include "sim/handeye_views.h"

#include <memory>

#include <gtest/gtest.h>

#include "lib/calibration/hand_eye.h"
#include "sim/raycast_camera.h"
#include "sim/scene_file.h"
#include "test/pose_errors.h"

namespace unveil {
namespace {

constexpr double kDeg = M_PI / 180.0;
using test::RotationError;
using test::TranslationError;

struct Cell {
  SceneDescription scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  ChessboardSpec board{9, 6, 0.02};
  Eigen::Isometry3d X_WT = [] {
    // Face up on the table in front of the arm: T's z (into the board) down.
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0.30, 0.35, 0.0);
    return X;
  }();
};

// The scene's camera, every pixel, seeing the board alone.
std::unique_ptr<RaycastCamera> BoardCamera(const Cell& cell) {
  SceneGeometry geometry;
  geometry.meshes.push_back(ChessboardMesh(cell.board, cell.X_WT));
  RaycastCameraParams params = cell.scene.camera;
  params.engine = RayEngine::kEmbree;
  params.stride = 1;
  params.threads = 1;
  return std::make_unique<RaycastCamera>(geometry, params);
}

// The pairs the arm `truth` takes: images rendered from its camera, its
// flange pose from the joints (the mount plays no part in it).
std::vector<HandEyePair> TakePairs(const Cell& cell, const Ur5eModel& truth, int poses, int* found) {
  const std::unique_ptr<RaycastCamera> camera = BoardCamera(cell);
  HandEyeViewParams view_params;
  view_params.poses = poses;
  const std::vector<Joints> views = HandEyeViews(truth, cell.board, cell.X_WT, cell.scene.start_joints, view_params);
  std::vector<HandEyePair> pairs;
  *found = 0;
  for (const Joints& q : views) {
    const RenderedFrame frame = camera->Render(CameraPose(truth, q));
    const std::optional<ChessboardView> view = DetectChessboard(frame.bgr, frame.intrinsics, cell.board);
    if (!view) continue;
    ++*found;
    EXPECT_LT(view->reprojection_rms, 0.5);
    pairs.push_back({FlangePose(truth, q), view->X_CT});
  }
  return pairs;
}

// OpenCV lists a board's corners from either end; seen from above turned
// by any angle about the camera's axis, the board is found at its pose.
TEST(HandEyeViews, TheBoardTurnedAnyWayIsFoundAtItsPose) {
  const Cell cell;
  const std::unique_ptr<RaycastCamera> camera = BoardCamera(cell);
  const Eigen::Vector3d centre_W = cell.X_WT * Eigen::Vector3d(0.08, 0.05, 0.0);
  for (const double turn_deg : {0.0, 60.0, 90.0, 150.0, 180.0, 270.0}) {
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.linear() = (Eigen::AngleAxisd(turn_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();  // looking down, turned about the vertical
    X_WC.translation() = centre_W + Eigen::Vector3d(0.0, 0.0, 0.35);
    const RenderedFrame frame = camera->Render(X_WC);
    const std::optional<ChessboardView> view = DetectChessboard(frame.bgr, frame.intrinsics, cell.board);
    ASSERT_TRUE(view.has_value()) << "turned " << turn_deg << "°";
    const Eigen::Isometry3d X_CT_true = X_WC.inverse() * cell.X_WT;
    EXPECT_LT(TranslationError(view->X_CT, X_CT_true), 0.002) << "turned " << turn_deg << "°";
    EXPECT_LT(RotationError(view->X_CT, X_CT_true), 0.3 * kDeg) << "turned " << turn_deg << "°";
  }
}

TEST(HandEyeViews, FifteenPosesRecoverTheSceneMount) {
  const Cell cell;
  const Ur5eModel model = RobotOf(cell.scene);
  int found = 0;
  const std::vector<HandEyePair> pairs = TakePairs(cell, model, 15, &found);
  ASSERT_EQ(found, 15);
  for (const HandEyePair& p : pairs) {
    // Each board pose against the one the scene puts it at.
    const Eigen::Isometry3d X_CT_true = (cell.scene.X_WB * p.X_BE * model.X_EC).inverse() * cell.X_WT;
    EXPECT_LT(TranslationError(p.X_CT, X_CT_true), 0.002);
    EXPECT_LT(RotationError(p.X_CT, X_CT_true), 0.3 * kDeg);
  }
  const HandEyeResult r = CalibrateHandEye(pairs);
  EXPECT_LT(TranslationError(r.X_EC, model.X_EC), 0.001);
  EXPECT_LT(RotationError(r.X_EC, model.X_EC), 0.1 * kDeg);
  std::printf("mount error %.3f mm, %.4f deg; residuals %.3f mm, %.4f deg rms\n",
              1e3 * TranslationError(r.X_EC, model.X_EC), RotationError(r.X_EC, model.X_EC) / kDeg,
              1e3 * r.residuals.translation_rms, r.residuals.rotation_rms / kDeg);
}

// The camera sits 4 mm and 0.8° off the mount the scene file gives: the
// calibration finds where it is, not where the file says.
TEST(HandEyeViews, APerturbedMountIsDetected) {
  const Cell cell;
  const Ur5eModel nominal = RobotOf(cell.scene);
  Ur5eModel truth = nominal;
  Eigen::Isometry3d perturbation = Eigen::Isometry3d::Identity();
  perturbation.translation() = Eigen::Vector3d(0.004, 0.0, -0.002);
  perturbation.linear() = Eigen::AngleAxisd(0.8 * kDeg, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  truth.X_EC = nominal.X_EC * perturbation;
  int found = 0;
  const std::vector<HandEyePair> pairs = TakePairs(cell, truth, 15, &found);
  ASSERT_EQ(found, 15);
  const HandEyeResult r = CalibrateHandEye(pairs);
  EXPECT_LT(TranslationError(r.X_EC, truth.X_EC), 0.001);
  EXPECT_LT(RotationError(r.X_EC, truth.X_EC), 0.1 * kDeg);
  EXPECT_GT(TranslationError(r.X_EC, nominal.X_EC), 0.003);
  EXPECT_GT(RotationError(r.X_EC, nominal.X_EC), 0.6 * kDeg);
  EXPECT_GT(MountResiduals(pairs, nominal.X_EC).translation_rms, 2.0 * r.residuals.translation_rms);
}

}  // namespace
}  // namespace unveil
