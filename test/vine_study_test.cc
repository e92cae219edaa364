#include "sim/study/vine_study.h"

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include "lib/common/field_table.h"
#include "lib/loop/step_record.h"
#include "lib/robot/ur5e.h"
#include "sim/raycast_camera.h"
#include "test/temp_path.h"
#include <opencv2/core.hpp>

namespace unveil {
namespace {

const std::string kVine = UNVEIL_DATA_DIR "/scenes/vine.yaml";

// Only the leaves move, within the jitter, the same way for the same seed.
TEST(VineStudy, JitterMovesOnlyTheLeaves) {
  const SceneDescription base = LoadSceneFile(kVine);
  const SceneDescription a = JitterLeaves(base, 5, 0.02, 20.0), b = JitterLeaves(base, 5, 0.02, 20.0);
  const SceneDescription c = JitterLeaves(base, 6, 0.02, 20.0);
  int leaves = 0;
  for (std::size_t i = 0; i < base.geometry.primitives.size(); ++i) {
    const Primitive& p0 = base.geometry.primitives[i];
    const Primitive& pa = a.geometry.primitives[i];
    EXPECT_TRUE(pa.X_WP.isApprox(b.geometry.primitives[i].X_WP));
    if (p0.shape != PrimitiveShape::kDisc) {
      EXPECT_TRUE(pa.X_WP.isApprox(p0.X_WP)) << p0.name;
      continue;
    }
    ++leaves;
    const Eigen::Vector3d shift = pa.X_WP.translation() - p0.X_WP.translation();
    EXPECT_LE(shift.cwiseAbs().maxCoeff(), 0.02);
    EXPECT_GT(shift.norm(), 0.0);
    // A turn about the vertical only: the leaf's normal keeps its height.
    EXPECT_NEAR((pa.X_WP.linear().col(2)).z(), (p0.X_WP.linear().col(2)).z(), 1e-12);
    EXPECT_FALSE(pa.X_WP.isApprox(c.geometry.primitives[i].X_WP));
  }
  EXPECT_EQ(leaves, 3);
}

// vine-dense: the leaves 1.3x larger, and three more across the line from
// the start camera to the stalk (proper rotations, within 3 cm of it per
// axis across, at 35, 55, 75 % of the way), the same for the same seed; the
// start view then shows less of the stalk than the plain scene's.
TEST(VineStudy, DenseLeavesCrossTheViewOfTheStalk) {
  const SceneDescription base = LoadSceneFile(kVine);
  const SceneDescription dense = DenseLeaves(base, 4);
  ASSERT_EQ(dense.geometry.primitives.size(), base.geometry.primitives.size() + 3);
  for (std::size_t i = 0; i < base.geometry.primitives.size(); ++i) {
    const double scale = base.geometry.primitives[i].shape == PrimitiveShape::kDisc ? 1.3 : 1.0;
    EXPECT_TRUE(dense.geometry.primitives[i].size.head<2>().isApprox(scale * base.geometry.primitives[i].size.head<2>()));
  }
  Eigen::Vector3d stalk = Eigen::Vector3d::Zero();
  for (const auto& p : base.geometry.primitives) {
    if (p.ooi) stalk = p.X_WP.translation();
  }
  const Eigen::Vector3d camera = CameraPose(RobotOf(base), base.start_joints).translation();
  const double fractions[] = {0.35, 0.55, 0.75};
  for (int k = 0; k < 3; ++k) {
    const Primitive& leaf = dense.geometry.primitives[base.geometry.primitives.size() + static_cast<std::size_t>(k)];
    EXPECT_EQ(leaf.shape, PrimitiveShape::kDisc);
    EXPECT_NEAR(leaf.X_WP.linear().determinant(), 1.0, 1e-12);
    const Eigen::Vector3d offset = leaf.X_WP.translation() - (camera + fractions[k] * (stalk - camera));
    EXPECT_LE(offset.norm(), 0.03 * std::sqrt(2.0) + 1e-12);
    EXPECT_NEAR(offset.dot((stalk - camera).normalized()), 0.0, 1e-12);  // across the line only
  }
  const SceneDescription again = DenseLeaves(base, 4);
  EXPECT_TRUE(again.geometry.primitives.back().X_WP.isApprox(dense.geometry.primitives.back().X_WP));
  RaycastCamera plain(base.geometry, base.camera), crowded(dense.geometry, base.camera);
  const Eigen::Isometry3d X_WC = CameraPose(RobotOf(base), base.start_joints);
  EXPECT_LT(cv::countNonZero(crowded.Render(X_WC).ooi_mask), cv::countNonZero(plain.Render(X_WC).ooi_mask));
}

// One run: the visible fractions are the seen over the unoccluded OOI
// pixels, and success follows the 95 % rule.
TEST(VineStudy, OneRun) {
  VineStudyConfig config;
  config.scene_path = kVine;
  const SceneResult r = RunVineScene(config, LoadSceneFile(kVine), 2);
  std::printf("seed 2: visible %.3f -> %.3f, %s\n", r.initial_visible, r.final_visible, r.success ? "success" : "failure");
  EXPECT_GE(r.initial_visible, 0.0);
  EXPECT_LE(r.final_visible, 1.0);
  EXPECT_EQ(r.success, r.final_visible >= 0.95);
  EXPECT_GT(r.final_visible, r.initial_visible);
}

// --trajectories on the closed-loop protocols: each run's steps in
// DIR/scene_<seed>.csv, run.csv's columns with the twist's two terms, the
// saturation, the unoccluded pixels and the verdict, and the controller's
// own diagnostics; the camera path summed from its rows is the run's.
TEST(VineStudy, TrajectoriesHoldEveryStep) {
  VineStudyConfig config;
  config.scene_path = kVine;
  config.loop.t_max = 0.3;
  config.loop.task.controller = "unveil+";
  config.trajectory_dir = TempPath("vine_trajectories");
  std::filesystem::create_directories(config.trajectory_dir);
  struct RemoveAtExit {
    std::string dir;
    ~RemoveAtExit() { std::filesystem::remove_all(dir); }
  } remove{config.trajectory_dir};
  const SceneResult r = RunVineScene(config, LoadSceneFile(kVine), 4);
  const auto cells = internal::ReadCsvCells(config.trajectory_dir + "/scene_4.csv");
  std::vector<std::string> expected = ClosedLoopTrajectoryColumns();
  for (const char* own : {"remembered", "hidden_pivots", "searching", "roll"}) expected.push_back(own);
  ASSERT_EQ(cells.front(), expected);
  const auto at = [&expected](const std::string& name) {
    return static_cast<std::size_t>(std::find(expected.begin(), expected.end(), name) - expected.begin());
  };
  ASSERT_EQ(cells.size(), 1u + 151u);  // the header, then t = 0, 2 ms, ..., 0.3 s
  double path = 0.0;
  for (std::size_t k = 1; k < cells.size(); ++k) {
    ASSERT_EQ(cells[k].size(), expected.size()) << "row " << k;
    if (k == 1) continue;
    Eigen::Vector3d a, b;
    for (int i = 0; i < 3; ++i) {
      const std::size_t column = at(std::string("p") + "xyz"[i]);
      a[i] = std::stod(cells[k - 1][column]);
      b[i] = std::stod(cells[k][column]);
    }
    path += (b - a).norm();
  }
  EXPECT_NEAR(path, r.path_length, 1e-9);
  EXPECT_EQ(std::stod(cells.back()[at("t")]), 0.3);
  EXPECT_GT(std::stoi(cells[1][at("unoccluded_ooi_px")]), 0);
}

// vine-noisy: its perception is set (a RealSense's depth noise, flying
// pixels, segmentation errors, 30-70 ms latency, the depth-edge filter),
// and a run is repeatable: the same seed gives the same figures, another
// seed others.
TEST(VineStudy, NoisyPerceptionIsSeeded) {
  ClosedLoopConfig loop;
  NoisyPerception(7, &loop);
  EXPECT_NEAR(loop.scene.camera.depth_noise * 1.0 * 1.0, 0.1 / (loop.scene.camera.intrinsics.fx * 0.05), 1e-15);
  EXPECT_GT(loop.faults.flying_fraction, 0.0);
  EXPECT_GT(loop.faults.miss_fraction, 0.0);
  EXPECT_GT(loop.faults.false_blobs, 0.0);
  EXPECT_EQ(loop.faults.seed, 7u);
  EXPECT_EQ(loop.latency_min, 0.030);
  EXPECT_EQ(loop.latency_max, 0.070);
  EXPECT_GT(loop.depth_cleaning.edge_ratio, 0.0);

  VineStudyConfig config;
  config.scene_path = kVine;
  config.protocol = "vine-noisy";
  config.loop.t_max = 1.0;
  config.loop.task.controller = "unveil+";
  const SceneDescription base = LoadSceneFile(kVine);
  const SceneResult a = RunVineScene(config, base, 3), b = RunVineScene(config, base, 3);
  EXPECT_EQ(a.path_length, b.path_length);
  EXPECT_EQ(a.final_visible, b.final_visible);
  EXPECT_EQ(a.frames, b.frames);
  VineStudyConfig clean = config;
  clean.protocol = "vine";
  EXPECT_NE(RunVineScene(clean, base, 3).path_length, a.path_length);
}

}  // namespace
}  // namespace unveil
