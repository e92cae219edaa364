#include "sim/scene_world.h"

#include <gtest/gtest.h>

#include "lib/common/check.h"

namespace unveil {
namespace {

TEST(SceneWorld, RayHitsSphereWhereExpected) {
  SceneWorld world;
  const int body = world.AddSphere({5, 0, 0}, 1.0);
  const auto hit = world.CastRay({0, 0, 0}, {10, 0, 0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->body, body);
  EXPECT_NEAR(hit->fraction, 0.4, 1e-5);  // Bullet is single precision
  EXPECT_TRUE(hit->point_W.isApprox(Eigen::Vector3d(4, 0, 0), 1e-5));
  EXPECT_TRUE(hit->normal_W.isApprox(Eigen::Vector3d(-1, 0, 0), 1e-5));
}

TEST(SceneWorld, SegmentsThatMissOrStopShort) {
  SceneWorld world;
  world.AddSphere({5, 0, 0}, 1.0);
  EXPECT_FALSE(world.IsSegmentBlocked({0, 0, 0}, {3.9, 0, 0}));  // stops before it
  EXPECT_FALSE(world.IsSegmentBlocked({0, 1.01, 0}, {10, 1.01, 0}));  // passes by
  EXPECT_TRUE(world.IsSegmentBlocked({0, 0.99, 0}, {10, 0.99, 0}));   // grazes it
  EXPECT_TRUE(world.IsSegmentBlocked({10, 0, 0}, {0, 0, 0}));         // either way
}

TEST(SceneWorld, StartingInsideIsBlocked) {
  SceneWorld world;
  world.AddSphere({0, 0, 0}, 1.0);
  const auto hit = world.CastRay({0.2, 0, 0}, {5, 0, 0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->fraction, 0.0);
}

TEST(SceneWorld, ClosestOfSeveral) {
  SceneWorld world;
  world.AddSphere({8, 0, 0}, 1.0);
  const int near = world.AddSphere({3, 0, 0}, 0.5);
  const auto hit = world.CastRay({0, 0, 0}, {10, 0, 0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->body, near);
  EXPECT_NEAR(hit->fraction, 0.25, 1e-5);
  EXPECT_EQ(world.num_bodies(), 2);
}

TEST(SceneWorld, RejectsBadSpheres) {
  SceneWorld world;
  EXPECT_THROW(world.AddSphere({0, 0, 0}, 0.0), InputError);
  EXPECT_THROW(world.AddSphere({0, 0, 0}, -1.0), InputError);
  EXPECT_THROW(world.AddSphere({std::nan(""), 0, 0}, 1.0), InputError);
}

}  // namespace
}  // namespace unveil
