#include "sim/triangle_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include "test/geometry_fixtures.h"

namespace unveil {
namespace {

// A cloud of small triangles, like a plant's leaves, and random capsules
// and boxes among them (apart, touching, through): the tree's least signed
// distance equals the least over every triangle, to the bit.
TEST(TriangleTree, EqualsTheLeastOverEveryTriangle) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> uni(-0.5, 0.5), small(-0.03, 0.03), radius(0.01, 0.08);
  std::vector<Triangle> triangles;
  for (int i = 0; i < 1500; ++i) {
    const Eigen::Vector3d c{uni(rng), uni(rng), uni(rng)};
    triangles.push_back({c + Eigen::Vector3d(small(rng), small(rng), small(rng)),
                         c + Eigen::Vector3d(small(rng), small(rng), small(rng)),
                         c + Eigen::Vector3d(small(rng), small(rng), small(rng))});
  }
  const TriangleTree tree(triangles);
  EXPECT_EQ(tree.size(), triangles.size());
  int penetrating = 0;
  for (int trial = 0; trial < 200; ++trial) {
    PlacedBody body;
    if (trial % 2 == 0) {
      const Eigen::Vector3d a{uni(rng), uni(rng), uni(rng)};
      body.capsule = {a, a + 0.3 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng)), radius(rng)};
    } else {
      body.shape = BodyShape::kBox;
      body.box = {RandomPose(&rng), Eigen::Vector3d(radius(rng), radius(rng), radius(rng))};
      body.box.X_WB.translation() *= 0.5;
    }
    double brute = std::numeric_limits<double>::infinity();
    for (const Triangle& t : triangles) {
      brute = std::min(brute, body.shape == BodyShape::kCapsule ? SignedDistance(body.capsule, t) : SignedDistance(body.box, t));
    }
    EXPECT_EQ(tree.SignedDistance(body), brute) << trial;
    penetrating += brute < 0.0 ? 1 : 0;
  }
  // Both sides of the pruning's bounds ran: bodies in contact and apart.
  EXPECT_GT(penetrating, 20);
  EXPECT_LT(penetrating, 180);
}

// The same kind of cloud in FCL's mesh hierarchy (what MoveIt queries),
// bodies apart from it: FCL's distance (GJK per triangle) and the tree's
// agree.
TEST(TriangleTree, AgreesWithFclWhereApart) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uni(-0.5, 0.5), small(-0.03, 0.03), radius(0.01, 0.08);
  std::vector<Triangle> triangles;
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel();
  for (int i = 0; i < 1500; ++i) {
    const Eigen::Vector3d c{uni(rng), uni(rng), uni(rng)};
    const Triangle t{c + Eigen::Vector3d(small(rng), small(rng), small(rng)),
                     c + Eigen::Vector3d(small(rng), small(rng), small(rng)),
                     c + Eigen::Vector3d(small(rng), small(rng), small(rng))};
    triangles.push_back(t);
    model->addTriangle(t.a_W, t.b_W, t.c_W);
  }
  model->endModel();
  const TriangleTree tree(triangles);
  int apart = 0;
  for (int trial = 0; trial < 200; ++trial) {
    PlacedBody body;
    std::shared_ptr<fcl::CollisionGeometryd> shape;
    fcl::Transform3d X = fcl::Transform3d::Identity();
    if (trial % 2 == 0) {
      const Eigen::Vector3d a = 1.4 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng)), axis = 0.3 * Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
      body.capsule = {a, a + axis, radius(rng)};
      shape = std::make_shared<fcl::Capsuled>(body.capsule.radius, axis.norm());
      X.translation() = a + 0.5 * axis;
      X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
    } else {
      body.shape = BodyShape::kBox;
      body.box = {RandomPose(&rng), Eigen::Vector3d(radius(rng), radius(rng), radius(rng))};
      body.box.X_WB.translation() *= 0.7;
      shape = std::make_shared<fcl::Boxd>(2.0 * body.box.half_extents);
      X = fcl::Transform3d(body.box.X_WB.matrix());
    }
    const double d = tree.SignedDistance(body);
    if (d <= 1e-4) continue;  // FCL's depth is its own when they touch
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(shape.get(), X, model.get(), fcl::Transform3d::Identity(), request, result);
    if (body.shape == BodyShape::kBox) {
      EXPECT_NEAR(d, result.min_distance, 1e-6) << trial;  // a polytope: GJK is exact
    } else {
      // GJK on the capsule's curved support stops short of the minimum, up
      // to 0.1 % above it (libccd's relative tolerance); never below.
      EXPECT_LE(d, result.min_distance + 1e-9) << trial;
      EXPECT_GE(d, result.min_distance * (1.0 - 2e-3)) << trial;
    }
    ++apart;
  }
  EXPECT_GT(apart, 50);
}

TEST(TriangleTree, EmptyIsInfinitelyFar) {
  const TriangleTree tree({});
  PlacedBody body;
  body.capsule = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 0.1};
  EXPECT_EQ(tree.SignedDistance(body), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace unveil
