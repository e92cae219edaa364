#include "lib/robot/ur5e_bodies.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lib/common/check.h"
#include "test/geometry_fixtures.h"

namespace unveil {
namespace {

int Index(const std::vector<RobotBody>& bodies, const std::string& name) {
  const auto it = std::find_if(bodies.begin(), bodies.end(), [&](const RobotBody& b) { return b.name == name; });
  return it == bodies.end() ? -1 : static_cast<int>(it - bodies.begin());
}

// At random joints the camera's box sits on the camera pose with its front
// face in the lens plane, the mount runs from the flange to its back face, the tool's
// tip is tool_length along the flange's z, and each link capsule's ends are
// where the DH chain puts the joints (the upper arm from the shoulder to the
// elbow, 138 mm off both along joint 2's axis).
TEST(Ur5eBodies, BodiesFollowTheChain) {
  const Ur5eModel model = ModelWithVineMount();
  const Ur5eBodyParams params;
  const std::vector<RobotBody> bodies = Ur5eBodies(model, params);
  ASSERT_EQ(bodies.size(), 11u);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> uni(-M_PI, M_PI);
  for (int trial = 0; trial < 10; ++trial) {
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = uni(rng);
    const std::vector<PlacedBody> placed = PlaceBodies(model, bodies, q);
    const auto frames = LinkFrames(model, q);
    const Eigen::Isometry3d X_WC = CameraPose(model, q), X_WE = frames[6];
    const Box& camera = placed[static_cast<std::size_t>(Index(bodies, "camera"))].box;
    EXPECT_TRUE(camera.X_WB.translation().isApprox(X_WC * Eigen::Vector3d(0, 0, -0.0125), 1e-12));
    EXPECT_TRUE(camera.X_WB.linear().isApprox(X_WC.linear(), 1e-12));
    const Capsule& mount = placed[static_cast<std::size_t>(Index(bodies, "mount"))].capsule;
    EXPECT_TRUE(mount.a_W.isApprox(X_WE.translation(), 1e-12));
    EXPECT_TRUE(mount.b_W.isApprox(X_WC * Eigen::Vector3d(0, 0, -0.025), 1e-12));
    const Capsule& tool = placed[static_cast<std::size_t>(Index(bodies, "tool"))].capsule;
    const Eigen::Vector3d tip = tool.b_W + tool.radius * X_WE.linear().col(2);
    EXPECT_TRUE(tip.isApprox(X_WE * Eigen::Vector3d(0, 0, params.tool_length), 1e-12));
    const Capsule& upper = placed[static_cast<std::size_t>(Index(bodies, "upper_arm"))].capsule;
    const Eigen::Vector3d lateral = frames[1].linear().col(2);  // joint 2's axis
    EXPECT_TRUE(upper.a_W.isApprox(frames[1].translation() + 0.138 * lateral, 1e-12));
    EXPECT_TRUE(upper.b_W.isApprox(frames[2].translation() + 0.138 * lateral, 1e-12));
    EXPECT_NEAR((upper.a_W - upper.b_W).norm(), 0.425, 1e-12);
  }
}

// No tool when its length is 0; bad sizes are refused with the field named.
TEST(Ur5eBodies, ToolAndParams) {
  Ur5eBodyParams params;
  params.tool_length = 0.0;
  EXPECT_EQ(Index(Ur5eBodies(ModelWithVineMount(), params), "tool"), -1);
  params.tool_radius = -0.01;
  try {
    Ur5eBodies(ModelWithVineMount(), params);
    FAIL() << "a negative tool radius was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot: tool: radius must be > 0 m, got -0.01"), std::string::npos)
        << e.what();
  }
}

// A body's distance to a plane against closed forms: a capsule's lower end
// less its radius, a tilted box's lowest corner; through the plane, the
// deepest point and a negative distance.
TEST(Ur5eBodies, NearestToPlane) {
  SafetyPlane table;  // z = 0.1, solid below
  table.point_W = Eigen::Vector3d(0.3, -0.2, 0.1);
  PlacedBody capsule;
  capsule.capsule = {Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0.2, 0.1, 0.25), 0.05};
  PlaneWitness w = NearestToPlane(capsule, table);
  EXPECT_NEAR(w.d, 0.25 - 0.1 - 0.05, 1e-15);
  EXPECT_TRUE(w.on_body.isApprox(Eigen::Vector3d(0.2, 0.1, 0.2)));
  capsule.capsule.b_W.z() = 0.5;  // level: the middle of the segment
  w = NearestToPlane(capsule, table);
  EXPECT_NEAR(w.d, 0.35, 1e-15);
  EXPECT_TRUE(w.on_body.isApprox(Eigen::Vector3d(0.1, 0.05, 0.45)));
  capsule.capsule.a_W.z() = 0.08;  // through it by 7 cm
  w = NearestToPlane(capsule, table);
  EXPECT_NEAR(w.d, -0.07, 1e-15);
  EXPECT_TRUE(w.on_body.isApprox(Eigen::Vector3d(0, 0, 0.03)));
  // A cube of half side 0.1 turned 45° about x: its lowest edge is 0.1·√2
  // below its centre; against a wall x = 1 (solid beyond), its face.
  PlacedBody box;
  box.shape = BodyShape::kBox;
  box.box.X_WB = Eigen::Translation3d(0.5, 0, 0.6) * Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX());
  box.box.half_extents = Eigen::Vector3d::Constant(0.1);
  w = NearestToPlane(box, table);
  EXPECT_NEAR(w.d, 0.5 - 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(w.on_body.z(), 0.6 - 0.1 * std::sqrt(2.0), 1e-12);
  SafetyPlane wall;
  wall.point_W = Eigen::Vector3d(1, 0, 0);
  wall.normal_W = -Eigen::Vector3d::UnitX();
  w = NearestToPlane(box, wall);
  EXPECT_NEAR(w.d, 0.4, 1e-12);
  EXPECT_NEAR(w.on_body.x(), 0.6, 1e-12);
}

// The upright arm is 3 cm or more from itself; folding the elbow all the way
// (q3 = 180°) brings the wrist down onto the upper arm: a self-collision in
// one of the counted pairs. No pair is on adjacent frames, and the base and
// the upper arm (whose distance the joints do not change) are not a pair.
TEST(Ur5eBodies, SelfCollisionPairs) {
  const Ur5eModel model = ModelWithVineMount();
  const std::vector<RobotBody> bodies = Ur5eBodies(model);
  const auto pairs = SelfCollisionPairs(model, bodies);
  ASSERT_FALSE(pairs.empty());
  for (const auto& [i, j] : pairs) {
    EXPECT_GE(std::abs(bodies[static_cast<std::size_t>(i)].frame - bodies[static_cast<std::size_t>(j)].frame), 2)
        << bodies[static_cast<std::size_t>(i)].name << " " << bodies[static_cast<std::size_t>(j)].name;
  }
  const auto nearest = [&](const Joints& q, std::string* which) {
    const auto placed = PlaceBodies(model, bodies, q);
    double d = 1e9;
    for (const auto& [i, j] : pairs) {
      const double dij = SignedDistance(placed[static_cast<std::size_t>(i)], placed[static_cast<std::size_t>(j)]);
      if (dij < d) {
        d = dij;
        *which = bodies[static_cast<std::size_t>(i)].name + "-" + bodies[static_cast<std::size_t>(j)].name;
      }
    }
    return d;
  };
  std::string which;
  Joints upright;
  upright << 0, -M_PI / 2, 0, -M_PI / 2, 0, 0;
  EXPECT_GT(nearest(upright, &which), 0.03) << which;
  Joints folded;
  folded << 0, -M_PI / 2, M_PI, 0, 0, 0;
  EXPECT_LT(nearest(folded, &which), 0.0) << which;
  EXPECT_NE(which.find("wrist"), std::string::npos) << which;
  const int base = Index(bodies, "base"), upper = Index(bodies, "upper_arm");
  EXPECT_EQ(std::count(pairs.begin(), pairs.end(), std::make_pair(base, upper)), 0);
}

}  // namespace
}  // namespace unveil
