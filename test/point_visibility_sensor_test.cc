// The paper study's sensor: field of view, occlusion and the obstacle points
// the controller is given, against hand geometry.
#include "sim/point_visibility_sensor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "lib/loop/step_record.h"
#include "sim/study/study_config.h"

#include "test/sphere_test_scenes.h"

namespace unveil {
namespace {

// The field of view against angles worked out from the scene geometry: from
// the start pose (looking along world +x, camera y = world z) a sample at
// height z_W and depth 3 is inside a 43° vertical FOV iff atan(z_W / 3) ≤ 21.5°.
TEST(PointVisibilitySensor, FieldOfViewCountsAgainstHandGeometry) {
  const SphereScene scene = SceneWithoutObstacles(101);
  SceneWorld world;
  FieldOfView fov;
  fov.limited = true;
  fov.horizontal_deg = 70;
  fov.vertical_deg = 43;
  int expected = 0;
  for (const auto& p : scene.ooi_samples_W) {
    if (std::atan2(p.z(), p.x()) <= 21.5 * M_PI / 180 &&
        std::atan2(std::abs(p.y()), p.x()) <= 35 * M_PI / 180) {
      ++expected;
    }
  }
  ASSERT_GT(expected, 0);
  ASSERT_LT(expected, 101);
  EXPECT_EQ(Observe(scene, MakeObstacleCloud(scene, StudyConfig{}), world, fov, scene.X_WC0).visible, expected);
  EXPECT_EQ(Observe(scene, MakeObstacleCloud(scene, StudyConfig{}), world, FieldOfView{}, scene.X_WC0).visible, 101);
}

// A sphere on the line of sight hides exactly the samples whose segment
// from the camera passes within its radius (computed here directly).
TEST(PointVisibilitySensor, OcclusionAgainstHandGeometry) {
  SphereScene scene = SceneWithoutObstacles(100);
  const Eigen::Vector3d center(1.5, 0.0, 0.5);
  const double radius = 0.08;
  scene.obstacle_centers_W = {center};
  SceneWorld world;
  world.AddSphere(center, radius);
  int expected = 0;
  for (const auto& p : scene.ooi_samples_W) {
    const double s = std::clamp(p.dot(center) / p.squaredNorm(), 0.0, 1.0);
    if ((s * p - center).norm() > radius) ++expected;
  }
  ASSERT_LT(expected, 100);
  ASSERT_GT(expected, 0);
  const Observation o = Observe(scene, MakeObstacleCloud(scene, StudyConfig{}), world, FieldOfView{}, scene.X_WC0);
  EXPECT_EQ(o.visible, expected);
  EXPECT_EQ(o.p_ooi_C.cols(), expected);
  ASSERT_EQ(o.p_obstacle_C.cols(), 1);
  EXPECT_TRUE((scene.X_WC0 * Eigen::Vector3d(o.p_obstacle_C.col(0))).isApprox(center));
}

// The surface model gives the controller the points a depth camera would
// return: front-facing ones only, and none hidden behind a nearer sphere.
TEST(PointVisibilitySensor, SurfaceObstaclePointsAreTheVisibleOnes) {
  SphereScene scene = SceneWithoutObstacles(10);
  const Eigen::Vector3d near(1.5, 0.0, 0.0), far(3.0, 0.0, 0.0);
  scene.obstacle_centers_W = {near, far};
  StudyConfig config;
  config.obstacle_model = ObstacleModel::kSurface;
  config.obstacle_radius = 0.3;
  config.surface_spacing = 0.05;
  const ObstacleCloud cloud = MakeObstacleCloud(scene, config);
  const int per_sphere = static_cast<int>(std::ceil(4 * M_PI * 0.09 / 0.0025));
  ASSERT_EQ(cloud.points_W.size(), 2u * per_sphere);
  for (std::size_t k = 0; k < cloud.points_W.size(); ++k) {
    const Eigen::Vector3d& c = cloud.sphere[k] == 0 ? near : far;
    EXPECT_NEAR((cloud.points_W[k] - c).norm(), 0.3, 1e-12);
  }
  SceneWorld world;
  world.AddSphere(near, 0.3);
  world.AddSphere(far, 0.3);
  const Observation o = Observe(scene, cloud, world, FieldOfView{}, scene.X_WC0);
  // The far sphere (same angular size as the near one's shadow at twice the
  // distance) is entirely behind the near one: only near front points remain.
  int expected = 0;
  for (std::size_t k = 0; k < cloud.points_W.size(); ++k) {
    if (cloud.sphere[k] == 0 && cloud.normals_W[k].dot(-cloud.points_W[k]) > 0) ++expected;
  }
  EXPECT_GT(expected, per_sphere / 3);
  EXPECT_LT(expected, per_sphere / 2);  // less than a hemisphere is seen from 1.5 m
  EXPECT_EQ(o.p_obstacle_C.cols(), expected);
  for (Eigen::Index k = 0; k < o.p_obstacle_C.cols(); ++k) {
    EXPECT_NEAR((scene.X_WC0 * Eigen::Vector3d(o.p_obstacle_C.col(k)) - near).norm(), 0.3, 1e-9);
  }
}

// Behind the sensor interface: the same points, and `visible` in the record.
TEST(PointVisibilitySensor, SensorInterfaceGivesTheObservation) {
  const SphereScene scene = GenerateSphereScene(3, 40);
  SceneWorld world;
  for (const Eigen::Vector3d& c : scene.obstacle_centers_W) world.AddSphere(c, 0.4);
  const ObstacleCloud cloud = MakeObstacleCloud(scene, ObstacleModel::kSurface, 0.4, 0.1);
  FieldOfView fov;
  fov.limited = true;
  PointVisibilitySensor sensor(scene, cloud, world, fov);
  const Observation direct = Observe(scene, cloud, world, fov, scene.X_WC0);
  const std::optional<ClassifiedCloud> seen = sensor.Observe(scene.X_WC0, 0.25);
  ASSERT_TRUE(seen.has_value());
  EXPECT_EQ(seen->t, 0.25);
  EXPECT_EQ(seen->ooi_C, direct.p_ooi_C);
  EXPECT_EQ(seen->obstacle_C, direct.p_obstacle_C);
  StepRecord record;
  sensor.Record(&record);
  ASSERT_TRUE(record.visible.has_value());
  EXPECT_EQ(*record.visible, direct.visible);
}

}  // namespace
}  // namespace unveil
