#include "sim/scene_collision.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "test/geometry_fixtures.h"

namespace unveil {
namespace {

constexpr std::size_t kRigid = static_cast<std::size_t>(ObjectClass::kRigid);
constexpr std::size_t kLeaf = static_cast<std::size_t>(ObjectClass::kLeaf);
constexpr std::size_t kEnv = static_cast<std::size_t>(ObjectClass::kEnv);

Primitive Shape(PrimitiveShape shape, const Eigen::Isometry3d& X_WP, const Eigen::Vector3d& size) {
  Primitive p;
  p.shape = shape;
  p.X_WP = X_WP;
  p.size = size;
  return p;
}

PlacedBody CapsuleBody(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  PlacedBody body;
  body.shape = BodyShape::kCapsule;
  body.capsule = {a, b, r};
  return body;
}

// FCL's capsule-capsule and capsule-box clearances against the closed forms
// (lib/robot/convex_distance.h, itself checked against closed forms), at
// random poses and random gaps, apart and overlapping. Within 0.1 mm: FCL's
// GJK stops at its distance tolerance (the largest error seen, 1.4e-5 m, in
// the clang build).
TEST(SceneCollision, CapsuleCapsuleAndCapsuleBoxAgainstClosedForms) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-0.3, 0.3), size(0.02, 0.1);
  int overlapping = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Isometry3d X_capsule = RandomPose(&rng), X_box = RandomPose(&rng);
    const double r = size(rng), h = size(rng);
    const Eigen::Vector3d half(size(rng), size(rng), size(rng));
    SceneGeometry scene;
    scene.primitives.push_back(Shape(PrimitiveShape::kCapsule, X_capsule, Eigen::Vector3d(r, 0, h)));
    scene.primitives.push_back(Shape(PrimitiveShape::kBox, X_box, half));
    scene.primitives.back().object_class = ObjectClass::kEnv;
    const SceneCollision collision(scene);
    const Capsule scene_capsule{X_capsule * Eigen::Vector3d(0, 0, -h), X_capsule * Eigen::Vector3d(0, 0, h), r};
    const Box scene_box{X_box, half};
    // A robot capsule near both.
    const Eigen::Vector3d centre = 0.5 * (X_capsule.translation() + X_box.translation());
    const Eigen::Vector3d a = centre + Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
    const Eigen::Vector3d b = centre + Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
    const PlacedBody body = CapsuleBody(a, b, size(rng));
    const auto clearance = collision.Clearance(body);
    const double capsules = SignedDistance(body.capsule, scene_capsule);
    const double with_box = SignedDistance(body.capsule, scene_box);
    if (capsules > 0) {
      EXPECT_NEAR(clearance[kRigid], capsules, 1e-4) << trial;
    } else {
      ++overlapping;
      EXPECT_LE(clearance[kRigid], 0.0) << trial;
    }
    if (with_box > 0) {
      EXPECT_NEAR(clearance[kEnv], with_box, 1e-4) << trial;
    } else {
      EXPECT_LE(clearance[kEnv], 0.0) << trial;
    }
    EXPECT_EQ(clearance[kLeaf], std::numeric_limits<double>::infinity());
  }
  EXPECT_GT(overlapping, 0);  // the trials reach the overlapping case
}

// A sphere (a capsule of no length) sunk into a box's top face by 3 cm:
// the penetration is 3 cm (EPA's, within 1e-4 m).
TEST(SceneCollision, PenetrationDepth) {
  SceneGeometry scene;
  scene.primitives.push_back(Shape(PrimitiveShape::kBox, Eigen::Isometry3d::Identity(), {0.5, 0.5, 0.1}));
  const SceneCollision collision(scene);
  const Eigen::Vector3d c(0.1, -0.2, 0.1 + 0.05 - 0.03);
  EXPECT_NEAR(collision.Clearance(CapsuleBody(c, c, 0.05))[kRigid], -0.03, 1e-4);
  // Just apart: 2 mm.
  const Eigen::Vector3d above(0.1, -0.2, 0.1 + 0.05 + 0.002);
  EXPECT_NEAR(collision.Clearance(CapsuleBody(above, above, 0.05))[kRigid], 0.002, 1e-6);
}

// A forearm-sized capsule lying inside a table (2 x 2 m, 4 cm thick) at
// its mid-plane: the penetration is the slab's half thickness plus the
// radius (the closed form: FCL's EPA gives far more on such a box).
TEST(SceneCollision, PenetrationIntoAThinWideBox) {
  SceneGeometry scene;
  scene.primitives.push_back(Shape(PrimitiveShape::kBox, Eigen::Isometry3d(Eigen::Translation3d(0.6, 0, -0.02)),
                                   {1.0, 1.0, 0.02}));
  scene.primitives.back().object_class = ObjectClass::kEnv;
  const SceneCollision collision(scene);
  const PlacedBody forearm = CapsuleBody({0.3, 0.1, -0.02}, {0.65, -0.1, -0.02}, 0.05);
  EXPECT_NEAR(collision.Clearance(forearm)[kEnv], -(0.02 + 0.05), 1e-9);
}

// A disc leaf (a flat ellipse, semi-axes 5 and 3 cm) under a capsule lying
// across it 2 cm above its centre: 2 cm less the capsule's radius and the
// disc's half thickness; its rim seen from beyond the semi-axis a.
TEST(SceneCollision, DiscLeaf) {
  const Eigen::Isometry3d X_WP = Eigen::Translation3d(0.4, 0.1, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized());
  SceneGeometry scene;
  scene.primitives.push_back(Shape(PrimitiveShape::kDisc, X_WP, {0.05, 0.03, 0}));
  const SceneCollision collision(scene);
  EXPECT_EQ(collision.objects(ObjectClass::kLeaf), 1);
  const PlacedBody over = CapsuleBody(X_WP * Eigen::Vector3d(-0.1, 0, 0.02), X_WP * Eigen::Vector3d(0.1, 0, 0.02), 0.005);
  EXPECT_NEAR(collision.Clearance(over)[kLeaf], 0.02 - 0.005 - kDiscHalfThickness, 1e-5);
  const Eigen::Vector3d beyond = X_WP * Eigen::Vector3d(0.08, 0, 0);
  EXPECT_NEAR(collision.Clearance(CapsuleBody(beyond, beyond, 0.01))[kLeaf], 0.03 - 0.01, 1e-4);
  const PlacedBody through = CapsuleBody(X_WP * Eigen::Vector3d(0, 0, -0.05), X_WP * Eigen::Vector3d(0, 0, 0.05), 0.01);
  EXPECT_LT(collision.Clearance(through)[kLeaf], 0.0);
}

// A mesh with a leaf material and a rigid one: each class's triangles are
// its own; the camera's box above the leaf quad is at the closed-form gap.
TEST(SceneCollision, MeshByClass) {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->vertices_W = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0},             // a leaf quad at z = 0
                      {0.5, 0, 0}, {0.6, 0, 0}, {0.6, 0, 0.1}};                       // a rigid triangle
  mesh->triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}};
  mesh->materials.resize(2);
  mesh->materials[0].object_class = ObjectClass::kLeaf;
  mesh->material = {0, 0, 1};
  SceneGeometry scene;
  scene.meshes.push_back(mesh);
  const SceneCollision collision(scene);
  EXPECT_EQ(collision.objects(ObjectClass::kLeaf), 1);
  EXPECT_EQ(collision.objects(ObjectClass::kRigid), 1);
  PlacedBody camera;
  camera.shape = BodyShape::kBox;
  camera.box = {Eigen::Isometry3d(Eigen::Translation3d(0.05, 0.05, 0.1)), Eigen::Vector3d(0.045, 0.0125, 0.0125)};
  const auto clearance = collision.Clearance(camera);
  EXPECT_NEAR(clearance[kLeaf], 0.1 - 0.0125, 1e-6);
  // The rigid triangle's nearest point to the box: its corner (0.5, 0, 0)
  // to the box's corner (0.095, 0.0375, 0.0875).
  EXPECT_NEAR(clearance[kRigid], Eigen::Vector3d(0.5 - 0.095, -0.0375, -0.0875).norm(), 1e-6);
}

}  // namespace
}  // namespace unveil
