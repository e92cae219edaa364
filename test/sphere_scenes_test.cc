#include "sim/sphere_scenes.h"

#include <gtest/gtest.h>

namespace unveil {
namespace {

TEST(SphereScenes, LayoutFollowsThePaper) {
  const SphereScene scene = GenerateSphereScene(42, 100);
  ASSERT_EQ(scene.obstacle_centers_W.size(), 5u);
  ASSERT_EQ(scene.ooi_samples_W.size(), 100u);
  for (const auto& c : scene.obstacle_centers_W) {
    EXPECT_GE(c.x(), 1.3); EXPECT_LT(c.x(), 2.3);
    EXPECT_GE(c.y(), -1.2); EXPECT_LT(c.y(), -0.2);
    EXPECT_GE(c.z(), -0.4); EXPECT_LT(c.z(), 0.6);
  }
  EXPECT_TRUE(scene.ooi_samples_W.front().isApprox(Eigen::Vector3d(3, -0.1, 0.6)));
  EXPECT_TRUE(scene.ooi_samples_W.back().isApprox(Eigen::Vector3d(3, 0.1, 1.4)));
  EXPECT_TRUE(scene.roi_center_W.isApprox(Eigen::Vector3d(3, 0, 1.0)));
  // R_WC = [0 0 1; 1 0 0; 0 1 0]: the optical axis z_C is the world's +x.
  EXPECT_TRUE((scene.X_WC0.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((scene.X_WC0.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(scene.X_WC0.translation().isZero(0.0));
  // The camera starts inside the ROI of radius 3.262: ‖p_r‖ = √10 = 3.162.
  EXPECT_LT(scene.roi_center_W.norm(), 3.262);
}

TEST(SphereScenes, SeedsAreReproducibleAndDistinct) {
  const SphereScene a = GenerateSphereScene(7, 10), b = GenerateSphereScene(7, 10);
  const SphereScene c = GenerateSphereScene(8, 10);
  for (int j = 0; j < 5; ++j) {
    EXPECT_EQ(a.obstacle_centers_W[j], b.obstacle_centers_W[j]);
    EXPECT_NE(a.obstacle_centers_W[j], c.obstacle_centers_W[j]);
  }
}

// The offsets are uniform on (−0.5, 0.5)³: over many scenes their mean is
// ≈ 0 (σ of the mean ≈ 0.29/√5000 ≈ 0.004) and they fill the cube.
TEST(SphereScenes, ObstaclesAreUniformInTheCube) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1), hi = Eigen::Vector3d::Constant(-1);
  const Eigen::Vector3d offset(1.8, -0.7, 0.1);
  int count = 0;
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    for (const auto& c : GenerateSphereScene(seed, 2).obstacle_centers_W) {
      const Eigen::Vector3d u = c - offset;
      sum += u;
      lo = lo.cwiseMin(u);
      hi = hi.cwiseMax(u);
      ++count;
    }
  }
  EXPECT_LT((sum / count).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT(lo.maxCoeff(), -0.49);
  EXPECT_GT(hi.minCoeff(), 0.49);
}

}  // namespace
}  // namespace unveil
