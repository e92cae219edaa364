#include "lib/safety/safety_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "lib/safety/safety_flags.h"
#include "test/brute_force_qp.h"
#include "test/geometry_fixtures.h"

namespace unveil {
namespace {

Joints Looking() {  // the camera looking straight down, the arm above it
  Joints q;
  q << 0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0;
  return q;
}

// A map whose grid puts a voxel centre exactly at p_W.
SafetyParams ParamsWithVoxelAt(const Eigen::Vector3d& p_W) {
  SafetyParams params;
  const double s = params.map.voxel_size;
  params.map.min_W = p_W - Eigen::Vector3d::Constant(s * 100.5);
  params.map.max_W = params.map.min_W + Eigen::Vector3d::Constant(s * 200);
  return params;
}

// The arm's bodies, the camera's front face their end (no tool).
std::vector<RobotBody> BodiesWithoutTool(const Ur5eModel& model) {
  Ur5eBodyParams no_tool;
  no_tool.tool_length = 0.0;
  return Ur5eBodies(model, no_tool);
}

void Occupy(MapSafetyFilter* filter, const Eigen::Vector3d& p_W) {
  Points3 points(3, 1), none(3, 0);
  points.col(0) = p_W;
  filter->mutable_map()->InsertWorld(p_W + Eigen::Vector3d(0, 0, 0.5), none, points);
}

// The program's brute-force solution for the twist V (in u = [v; ρω], where
// the filter's norm is Euclidean), or none if no face is feasible.
std::optional<Twist> BruteForceTwist(const Twist& V, std::vector<LinearConstraint> constraints, double rho) {
  for (LinearConstraint& c : constraints) c.g.tail<3>() /= rho;
  Eigen::VectorXd u0(6);
  u0 << V.head<3>(), rho * V.tail<3>();
  const std::optional<Eigen::VectorXd> u = BruteForce(u0, constraints);
  if (!u) return std::nullopt;
  Twist brute;
  brute << u->head<3>(), u->tail<3>() / rho;
  return brute;
}

Twist Approach() {  // forward (toward the voxel), sideways and turning
  Twist V;
  V << 0.05, -0.03, 0.2, 0.1, -0.2, 0.3;
  return V;
}

// The blind-zone policy counts the unknown space in front of the lens where
// the last cloud was taken: a cloud that returned nothing (every pixel
// nearer than the minimum depth, say) taken at the camera's pose puts
// unknown voxels at its lens; the same cloud taken 8 cm farther along the
// optical axis puts them 8-18 cm ahead of it, and nothing is near the
// camera. With the free policy neither counts.
TEST(SafetyFilter, TheBlindZoneIsTheLastCapturesOwn) {
  const Ur5eModel model = ModelWithVineMount();
  const Eigen::Isometry3d X_WC = CameraPose(model, Looking());
  Ur5eBodyParams bodies;
  const auto clearance_after = [&](UnknownSpace unknown, const Eigen::Isometry3d& capture) {
    SafetyParams params;
    params.unknown = unknown;
    params.map.min_W = X_WC.translation() - Eigen::Vector3d::Constant(0.5);
    params.map.max_W = X_WC.translation() + Eigen::Vector3d::Constant(0.5);
    MapSafetyFilter filter(model, Ur5eBodies(model, bodies), params);
    filter.FilterAt(Approach(), Looking());
    EXPECT_EQ(filter.last().map_clearance, std::numeric_limits<double>::infinity());  // no cloud yet
    filter.AddCloud(ClassifiedCloud(0.0, capture, Points3(3, 0), Points3(3, 0)));
    filter.FilterAt(Approach(), Looking());
    return filter.last().map_clearance;
  };
  const Eigen::Isometry3d ahead = X_WC * Eigen::Translation3d(0, 0, 0.08);
  EXPECT_LE(clearance_after(UnknownSpace::kBlindZoneOccupied, X_WC), 0.015);
  const double from_ahead = clearance_after(UnknownSpace::kBlindZoneOccupied, ahead);
  EXPECT_GT(from_ahead, 0.06) << "the zone starts 8 cm ahead";
  EXPECT_LT(from_ahead, 0.09);
  EXPECT_EQ(clearance_after(UnknownSpace::kFree, X_WC), std::numeric_limits<double>::infinity());
}

// The unseen policy with nothing seen: the first step takes the space
// within start_clearance of the bodies as swept, so a twist that carries
// the camera sideways moves the links only until they near the margin of
// that neighbourhood (the camera goes on as far as turning the wrists
// takes it); with blind (nothing seen, no capture) it goes the whole way.
// The links keep the margin (to within what a 5 ms step lets through) from
// every unseen voxel at every step.
TEST(SafetyFilter, TheUnseenPolicyKeepsTheLinksInTheSweptSpace) {
  const Ur5eModel model = ModelWithVineMount();
  const Ur5eBodyParams body_params;
  const std::vector<RobotBody> bodies = Ur5eBodies(model, body_params);
  const SafetyParams defaults;
  struct Travel {
    double camera{0.0};  // m: how far the camera went
    double links{0.0};   // m: how far the links' capsules' ends went
    double least{std::numeric_limits<double>::infinity()};  // the map clearance after the first step
  };
  const auto travel = [&](UnknownSpace unknown) {
    SafetyParams params;
    params.unknown = unknown;
    MapSafetyFilter filter(model, bodies, params);
    Joints q = Looking();
    Twist V = Twist::Zero();
    V[0] = 0.1;
    Travel t;
    const double dt = 0.005;
    for (int k = 0; k < 300; ++k) {  // 1.5 s: 15 cm unfiltered
      const Twist filtered = filter.FilterAt(V, q);
      if (k > 0) t.least = std::min(t.least, filter.last().map_clearance);
      q += JointVelocityMap(model, q) * filtered * dt;
    }
    const std::vector<PlacedBody> before = PlaceBodies(model, bodies, Looking()), after = PlaceBodies(model, bodies, q);
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (bodies[b].frame < 1 || bodies[b].frame > 5) continue;
      t.links = std::max({t.links, (after[b].capsule.a_W - before[b].capsule.a_W).norm(),
                          (after[b].capsule.b_W - before[b].capsule.b_W).norm()});
    }
    t.camera = (CameraPose(model, q).translation() - CameraPose(model, Looking()).translation()).norm();
    if (unknown == UnknownSpace::kUnseenOccupied) {
      const Capsule& forearm = before[4].capsule;  // base, shoulder, upper arm, elbow, forearm
      const Eigen::Vector3d middle = 0.5 * (forearm.a_W + forearm.b_W);
      const Eigen::Vector3d out = (middle - forearm.a_W).unitOrthogonal();
      EXPECT_TRUE(filter.map().Swept(middle + out * (forearm.radius + 0.04)));
      EXPECT_FALSE(filter.map().Swept(middle + out * (forearm.radius + 0.06)));
    }
    return t;
  };
  const Travel blind = travel(UnknownSpace::kBlindZoneOccupied);
  EXPECT_NEAR(blind.camera, 0.15, 0.005);
  EXPECT_GT(blind.links, 0.1);
  EXPECT_EQ(blind.least, std::numeric_limits<double>::infinity());
  const Travel unseen = travel(UnknownSpace::kUnseenOccupied);
  EXPECT_LT(unseen.camera, 0.12);
  // (to within a voxel: the neighbourhood is the voxels whose centre lies in it)
  EXPECT_LT(unseen.links, defaults.start_clearance - defaults.margin + defaults.map.voxel_size);
  EXPECT_GT(unseen.links, 0.02);
  EXPECT_GT(unseen.least, defaults.margin - 0.003);
  EXPECT_LT(unseen.least, defaults.margin + 0.005);
}

// Obstacles beyond the influence distance of every body: the twist comes
// out exactly as it went in, no constraint binding.
TEST(SafetyFilter, LeavesTheTwistAloneFarFromObstacles) {
  const Ur5eModel model = ModelWithVineMount();
  const Eigen::Isometry3d X_WC = CameraPose(model, Looking());
  const Eigen::Vector3d far = X_WC * Eigen::Vector3d(0, 0, 0.5);
  Ur5eBodyParams bodies;
  MapSafetyFilter filter(model, Ur5eBodies(model, bodies), ParamsWithVoxelAt(far));
  Occupy(&filter, far);
  ASSERT_EQ(filter.map().occupied(), 1);
  const Twist V = Approach();
  EXPECT_EQ(filter.FilterAt(V, Looking()), V);
  EXPECT_EQ(filter.last().map_clearance, std::numeric_limits<double>::infinity());  // no body near the map
  EXPECT_EQ(filter.last().active, 0);  // (the arm's own pairs within reach bind nothing)
  EXPECT_FALSE(filter.last().changed);
}

// One voxel on the optical axis exactly at the margin from the camera's
// front face (no tool): its constraint asks ḋ ≥ 0. The filter's twist is
// the brute-force solution of the program, and it has lost exactly the
// approaching component: V' = V − W⁻¹g (gᵀV)/(gᵀW⁻¹g), gᵀV' = 0.
TEST(SafetyFilter, RemovesExactlyTheApproachAtTheMargin) {
  const Ur5eModel model = ModelWithVineMount();
  const Eigen::Isometry3d X_WC = CameraPose(model, Looking());
  SafetyParams probe;
  const double half_voxel = 0.5 * probe.map.voxel_size;
  const Eigen::Vector3d voxel = X_WC * Eigen::Vector3d(0, 0, probe.margin + half_voxel);
  const SafetyParams params = ParamsWithVoxelAt(voxel);
  const std::vector<RobotBody> bodies = BodiesWithoutTool(model);
  MapSafetyFilter filter(model, bodies, params);
  Occupy(&filter, voxel);
  double clearance = 0.0;
  const std::vector<LinearConstraint> constraints = filter.Constraints(Looking(), &clearance);
  EXPECT_NEAR(clearance, params.margin, 1e-12);
  // The camera's constraint: h = 0, and the approach violates it.
  const auto camera = std::find_if(constraints.begin(), constraints.end(),
                                   [](const LinearConstraint& c) { return std::abs(c.h) < 1e-12; });
  ASSERT_NE(camera, constraints.end());
  const Twist V = Approach();
  ASSERT_LT(camera->g.dot(V), 0.0);
  const Twist safe = filter.FilterAt(V, Looking());
  const double rho = params.rotation_length;
  const std::optional<Twist> brute = BruteForceTwist(V, constraints, rho);
  ASSERT_TRUE(brute.has_value());
  EXPECT_LT((safe - *brute).norm(), 1e-9) << safe.transpose() << "\n" << brute->transpose();
  // Exactly the approaching component removed.
  Eigen::Matrix<double, 6, 1> w_inverse;
  w_inverse << 1, 1, 1, 1 / (rho * rho), 1 / (rho * rho), 1 / (rho * rho);
  const Eigen::VectorXd Wg = w_inverse.cwiseProduct(camera->g);
  const Twist expected = V - Wg * (camera->g.dot(V) / camera->g.dot(Wg));
  EXPECT_LT((safe - expected).norm(), 1e-9);
  EXPECT_NEAR(camera->g.dot(safe), 0.0, 1e-12);
  EXPECT_TRUE(filter.last().changed);
  EXPECT_EQ(filter.last().active, 1);
  // Moving away is left alone.
  EXPECT_EQ(filter.FilterAt(-V, Looking()), -V);
}

// A safety plane (a wall, known without being seen) beyond the arm's reach
// direction, the nearest body at the margin: its constraint asks ḋ ≥ 0; the
// filter's twist is the brute-force program's and does not approach the
// wall (the bodies behind it bind too); the constraint is the rate of that body's
// distance; moving away is left alone, and the wall 1 m farther adds no
// constraint.
TEST(SafetyFilter, KeepsTheMarginToASafetyPlane) {
  const Ur5eModel model = ModelWithVineMount();
  const Joints q = Looking();
  const Eigen::Isometry3d X_WC = CameraPose(model, q);
  const std::vector<RobotBody> bodies = BodiesWithoutTool(model);
  const SafetyParams params;
  SafetyPlane wall;
  wall.normal_W = -Eigen::Vector3d(X_WC.translation().x(), X_WC.translation().y(), 0.0).normalized();
  wall.point_W = X_WC.translation();
  const std::vector<PlacedBody> placed = PlaceBodies(model, bodies, q);
  double nearest = std::numeric_limits<double>::infinity();
  std::size_t which = 0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double d = NearestToPlane(placed[b], wall).d;
    if (!bodies[b].fixed() && d < nearest) {
      nearest = d;
      which = b;
    }
  }
  wall.point_W += wall.normal_W * (nearest - params.margin);
  ASSERT_NEAR(NearestToPlane(placed[which], wall).d, params.margin, 1e-12);
  MapSafetyFilter filter(model, bodies, params, {wall});
  const std::vector<LinearConstraint> constraints = filter.Constraints(q);
  const auto at_margin = std::find_if(constraints.begin(), constraints.end(),
                                      [](const LinearConstraint& c) { return std::abs(c.h) < 1e-12; });
  ASSERT_NE(at_margin, constraints.end());
  Twist V;  // toward the wall, turning
  V << X_WC.linear().transpose() * (-0.1 * wall.normal_W), 0.1, -0.2, 0.3;
  ASSERT_LT(at_margin->g.dot(V), 0.0);
  const Twist safe = filter.FilterAt(V, q);
  const double rho = params.rotation_length;
  const std::optional<Twist> brute = BruteForceTwist(V, constraints, rho);
  ASSERT_TRUE(brute.has_value());
  EXPECT_LT((safe - *brute).norm(), 1e-9) << safe.transpose() << "\n" << brute->transpose();
  EXPECT_GE(at_margin->g.dot(safe), -1e-12);  // no nearer the wall
  EXPECT_TRUE(filter.last().changed);
  EXPECT_EQ(filter.FilterAt(-V, q), -V);
  // The constraint is the rate of the nearest body's distance.
  const double dt = 1e-6;
  const Joints q1 = q + JointVelocityMap(model, q) * V * dt;
  const double d1 = NearestToPlane(PlaceBodies(model, bodies, q1)[which], wall).d;
  EXPECT_NEAR((d1 - params.margin) / dt, at_margin->g.dot(V), 1e-4);
  wall.point_W -= wall.normal_W;
  MapSafetyFilter far(model, bodies, params, {wall});
  EXPECT_EQ(far.Constraints(q).size(), MapSafetyFilter(model, bodies, params).Constraints(q).size());
  EXPECT_EQ(far.FilterAt(V, q), V);
}

// The velocity the constraint models is the body point's: nᵀ J_c M V
// against the change of the nearest body's distance when the arm moves by
// M V dt.
TEST(SafetyFilter, ConstraintIsTheDistanceRate) {
  const Ur5eModel model = ModelWithVineMount();
  const Joints q = Looking();
  const Eigen::Isometry3d X_WC = CameraPose(model, q);
  const Eigen::Vector3d voxel = X_WC * Eigen::Vector3d(0.01, 0.02, 0.06);
  const std::vector<RobotBody> bodies = BodiesWithoutTool(model);
  MapSafetyFilter filter(model, bodies, ParamsWithVoxelAt(voxel));
  Occupy(&filter, voxel);
  double d0 = 0.0;
  const std::vector<LinearConstraint> constraints = filter.Constraints(q, &d0);
  ASSERT_FALSE(constraints.empty());
  // The nearest body's constraint has the largest h (h falls with d).
  const auto nearest = std::max_element(constraints.begin(), constraints.end(),
                                        [](const LinearConstraint& a, const LinearConstraint& b) { return a.h < b.h; });
  const Twist V = Approach();
  const double dt = 1e-6;
  const Joints q1 = q + JointVelocityMap(model, q) * V * dt;
  double d1 = 0.0;
  filter.Constraints(q1, &d1);
  EXPECT_NEAR((d1 - d0) / dt, nearest->g.dot(V), 1e-4);
}

// One voxel on the optical axis 7 cm from the camera's front face: within
// the default influence (10 cm) the camera's constraint is there, with its
// damper's bound −ξ(d − d_s)/(d_i − d_s); with the influence at 5 cm no
// body has a constraint from the map.
TEST(SafetyFilter, TheInfluenceIsWhereTheConstraintsStart) {
  const Ur5eModel model = ModelWithVineMount();
  const Eigen::Isometry3d X_WC = CameraPose(model, Looking());
  const Eigen::Vector3d voxel = X_WC * Eigen::Vector3d(0, 0, 0.07 + 0.5 * SafetyParams().map.voxel_size);
  SafetyParams params = ParamsWithVoxelAt(voxel);
  const std::vector<RobotBody> bodies = BodiesWithoutTool(model);
  MapSafetyFilter wide(model, bodies, params);
  Occupy(&wide, voxel);
  double clearance = 0.0;
  const std::vector<LinearConstraint> with = wide.Constraints(Looking(), &clearance);
  EXPECT_NEAR(clearance, 0.07, 1e-12);
  const double bound = -params.approach_speed * (0.07 - params.margin) / (params.influence - params.margin);
  EXPECT_TRUE(std::any_of(with.begin(), with.end(), [&](const LinearConstraint& c) { return std::abs(c.h - bound) < 1e-12; }));
  params.influence = 0.05;
  MapSafetyFilter narrow(model, bodies, params);
  Occupy(&narrow, voxel);
  const std::vector<LinearConstraint> without = narrow.Constraints(Looking(), &clearance);
  EXPECT_EQ(clearance, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(std::any_of(without.begin(), without.end(), [&](const LinearConstraint& c) { return std::abs(c.h - bound) < 1e-12; }));
}

// --safety-margin and --safety-influence reach the filter's parameters and
// the run record; without them the parameters are SafetyParams' defaults.
TEST(SafetyFromFlags, TheMarginAndInfluenceReachTheParametersAndTheRecord) {
  SafetyFlags flags;
  flags.safety = "on";
  const SafetyParams defaults;
  const std::optional<SafetyParams> plain = SafetyFromFlags(flags, false);
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->margin, defaults.margin);
  EXPECT_EQ(plain->influence, defaults.influence);
  flags.margin = 0.01;
  flags.influence = 0.05;
  const std::optional<SafetyParams> tuned = SafetyFromFlags(flags, false);
  ASSERT_TRUE(tuned);
  EXPECT_EQ(tuned->margin, 0.01);
  EXPECT_EQ(tuned->influence, 0.05);
  EXPECT_NO_THROW(tuned->Validate());
  const nlohmann::ordered_json record = SafetyParamsJson(tuned);
  EXPECT_EQ(record.at("margin").get<double>(), 0.01);
  EXPECT_EQ(record.at("influence").get<double>(), 0.05);
}

}  // namespace
}  // namespace unveil
