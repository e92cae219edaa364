// nbv without an oracle: views scored on the voxel map (MapViewScorer),
// and the nbv controller's decision on a map built from its clouds.
#include "lib/controller/map_view_scorer.h"

#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "lib/common/check.h"
#include "lib/controller/nbv.h"
#include "lib/controller/registry.h"
#include "lib/controller/unveil_task.h"

namespace unveil {
namespace {

Points3 ToPoints(const std::vector<Eigen::Vector3d>& v) {
  Points3 m(3, static_cast<Eigen::Index>(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) m.col(static_cast<Eigen::Index>(k)) = v[k];
  return m;
}

// A camera at p_W looking along world +x, its y axis down (world −z).
Eigen::Isometry3d LookingAlongX(const Eigen::Vector3d& p_W) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = Eigen::Vector3d(0, -1, 0);
  X.linear().col(1) = Eigen::Vector3d(0, 0, -1);
  X.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  X.translation() = p_W;
  return X;
}

// One ray along a row of voxel centres through the region: on an empty map
// it crosses exactly the 19 voxels whose centres lie within 9.5 cm of the
// region's centre (those 0.415-0.595 m along x); once a cloud has put an OOI
// point at the centre, the voxels in front of it are free and the ray stops
// at it: no unknown voxel, one OOI voxel.
TEST(MapViewScorer, CountsTheUnknownAndOoiVoxelsOnAKnownRay) {
  VoxelMap map;  // 1 cm voxels from (-1, -1, -0.2): centres at 0.005 + k cm
  const Eigen::Isometry3d X_WC = LookingAlongX({0.005, 0.005, 0.505});
  MapViewParams view;
  view.rays = 1;  // one ray, toward the region's centre
  view.tan_half_x = view.tan_half_y = 0.01;
  view.center_W = Eigen::Vector3d(0.505, 0.005, 0.505);
  view.radius = 0.095;
  MapViewScorer scorer(map, view);
  MapViewGain gain = scorer.Gain(X_WC);
  EXPECT_EQ(gain.unknown, 19);
  EXPECT_EQ(gain.ooi, 0);
  map.InsertWorld(X_WC.translation(), ToPoints({view.center_W}), Points3(3, 0));
  gain = scorer.Gain(X_WC);
  EXPECT_EQ(gain.unknown, 0);
  EXPECT_EQ(gain.ooi, 1);
  EXPECT_EQ(scorer.Score(X_WC), 1.0);
}

// The constructed case. The camera looks at the ROI centre 0.4 m ahead; a
// leaf 0.2 m ahead covers the left half of its view (x_C < -5 mm), and a
// backdrop 0.7 m ahead shows the right half (x_C > 0). The right half of the
// region about the ROI is seen free; its left half, behind the leaf, is
// unknown. nbv decides to go to the candidate that reveals the most unknown
// voxels, and that candidate is on the right: from there its rays pass the
// leaf's edge and look into the region's unknown half.
TEST(NbvOnAMap, GoesToTheCandidateRevealingTheMostUnknownVoxels) {
  const Eigen::Isometry3d X_WC = LookingAlongX({0.1, 0.0, 0.4});
  const Eigen::Vector3d roi_C(0.0, 0.0, 0.4);
  std::vector<Eigen::Vector3d> leaf, backdrop;
  for (double x = -0.15; x <= -0.005; x += 0.002) {
    for (double y = -0.15; y <= 0.15; y += 0.002) leaf.emplace_back(x, y, 0.2);
  }
  for (double x = 0.0; x <= 0.3; x += 0.002) {
    for (double y = -0.2; y <= 0.2; y += 0.002) backdrop.emplace_back(x, y, 0.7);
  }
  std::vector<Eigen::Vector3d> obstacles = leaf;
  obstacles.insert(obstacles.end(), backdrop.begin(), backdrop.end());
  const Points3 ooi_C(3, 0), obstacle_C = ToPoints(obstacles);

  const ControllerEntry& entry = *FindController("nbv");
  const NbvParams params = entry.defaults.As<NbvParams>();
  ASSERT_FALSE(params.oracle);
  EXPECT_FALSE(entry.NeedsScene(entry.defaults));  // no oracle: it runs on a robot
  std::unique_ptr<Controller> nbv = entry.make(entry.defaults);
  const Eigen::Vector3d nearest_C = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  CloudView cloud{X_WC, ooi_C, obstacle_C, 0, nearest_C, X_WC * roi_C, nullptr, nullptr};
  nbv->OnCloud(cloud);  // (no scene's views: it scores its map's)

  // The same map, built here from the same cloud, scored over the frustum
  // the cloud shows (tan 0.75 both ways: the leaf's corners).
  VoxelMap map;
  map.InsertWorld(X_WC.translation(), Points3(3, 0), X_WC * obstacle_C);
  MapViewParams view;
  view.rays = params.map_rays;
  view.tan_half_x = view.tan_half_y = 0.75;
  view.center_W = X_WC * roi_C;
  view.radius = params.map_radius;
  const MapViewScorer scorer(map, view);
  const MapViewGain here = scorer.Gain(X_WC);
  EXPECT_EQ(here.ooi, 0);
  int best_unknown = -1;
  Eigen::Isometry3d best = X_WC;
  for (const Eigen::Isometry3d& pose : NbvCandidates(X_WC, X_WC * roi_C, params.candidates, params.cone)) {
    const MapViewGain gain = scorer.Gain(pose);
    EXPECT_EQ(gain.ooi, 0);
    if (gain.unknown > best_unknown) best_unknown = gain.unknown, best = pose;
  }
  EXPECT_GT(best_unknown, here.unknown + 100) << "the constructed case: the best view reveals much more";
  const Eigen::Vector3d best_C = X_WC.inverse() * best.translation();
  EXPECT_GT(best_C.x(), 0.1) << "the best view looks past the leaf's edge, from the right";

  // nbv heads for it: its twist points from the camera to that candidate.
  const std::optional<Eigen::Isometry3d> pose = X_WC;
  const Twist v = nbv->PerCycle(CycleView{roi_C, pose, 0.002});
  ASSERT_GT(v.head<3>().norm(), 0.0);
  EXPECT_NEAR(v.head<3>().normalized().dot(best_C.normalized()), 1.0, 1e-9);
  EXPECT_EQ(v.tail<3>(), Eigen::Vector3d::Zero());
}

// nbv-oracle is nbv scoring renderings of the true scene: it needs a scene
// and refuses to decide without one.
TEST(NbvOnAMap, TheOracleNeedsTheScenesViews) {
  UnveilTaskParams params;
  ApplyControllerSpec("nbv-oracle", &params.controller, &params.own);
  EXPECT_EQ(params.controller, "nbv");
  EXPECT_TRUE(params.own.Of<NbvParams>("nbv").oracle);
  const ControllerEntry& entry = *FindController("nbv");
  EXPECT_TRUE(entry.NeedsScene(params.own.at("nbv")));
  std::unique_ptr<Controller> oracle = entry.make(params.own.at("nbv"));
  const Eigen::Isometry3d X_WC = LookingAlongX({0.1, 0.0, 0.4});
  const Points3 none(3, 0);
  const Eigen::Vector3d nearest_C = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  CloudView cloud{X_WC, none, none, 0, nearest_C, Eigen::Vector3d(0.5, 0.0, 0.4), nullptr, nullptr};
  EXPECT_THROW(oracle->OnCloud(cloud), InputError);
}

}  // namespace
}  // namespace unveil
