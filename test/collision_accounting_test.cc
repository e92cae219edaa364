// The collision accounting on the simulated arm: the camera driven on
// purpose through a leaf and into a post, step by step as the servo loop
// drives it; and a closed-loop run's figures.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "lib/loop/contact.h"
#include "lib/loop/step_record.h"
#include "lib/safety/safety_filter.h"
#include "sim/camera_sensor.h"
#include "sim/scene_file.h"
#include "sim/study/closed_loop.h"
#include "sim/ur5e_robot.h"

namespace unveil {
namespace {

constexpr double kDt = 0.002;

struct Drive {
  CollisionMetrics metrics;
  std::vector<double> t, travel, leaf, rigid, self;  // travel: along the first optical axis (m)
};

// Drives the arm at V_C for `seconds`, recording each step as the loop does.
Drive DriveInto(SimulatedUr5e* arm, const Twist& V_C, double seconds) {
  Drive drive;
  const Eigen::Isometry3d X_WC0 = arm->X_WC();
  for (int k = 0; k * kDt < seconds; ++k) {
    arm->SetVelocity(V_C);
    StepRecord record;
    record.t = k * kDt;
    arm->Record(&record);
    EXPECT_TRUE(record.contact.has_value());
    drive.metrics.Add(*record.contact, record.t);
    drive.t.push_back(record.t);
    drive.travel.push_back((arm->X_WC().translation() - X_WC0.translation()).dot(X_WC0.linear().col(2)));
    drive.leaf.push_back(record.contact->Clearance(ObjectClass::kLeaf));
    drive.rigid.push_back(record.contact->Clearance(ObjectClass::kRigid));
    drive.self.push_back(record.contact->SelfClearance());
    arm->Advance(kDt);
  }
  return drive;
}

// The camera looking straight down, a leaf (8 cm across) 7 cm below it and
// a post's face 14 cm below, both across the tool's axis (the flange's, 5 cm
// beside the camera's): driven forward at 0.1 m/s for 1.2 s, the arm's
// clearance to the leaf falls as the camera advances, from the closed-form
// gap, and reaches zero (contacts counted; touching a leaf is not a
// collision); then the post is struck: a collision, counted in steps and
// time, as deep as the camera went on.
TEST(CollisionAccounting, CameraDrivenThroughALeafIntoAPost) {
  SceneDescription scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  const Ur5eModel model = RobotOf(scene);
  Joints q0;  // the flange (and the camera) looking straight down, the arm above
  q0 << 0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0;
  const Eigen::Isometry3d X_WC = CameraPose(model, q0);
  ASSERT_GT(-X_WC.linear().col(2).z(), 0.999);
  SceneGeometry geometry;
  Primitive leaf;
  leaf.name = "leaf";
  leaf.shape = PrimitiveShape::kDisc;
  leaf.X_WP = X_WC * Eigen::Translation3d(0, -0.05, 0.07);  // across the tool's axis
  leaf.size = Eigen::Vector3d(0.04, 0.04, 0);
  geometry.primitives.push_back(leaf);
  Primitive post;  // its face 14 cm ahead, 10 cm thick
  post.name = "post";
  post.shape = PrimitiveShape::kBox;
  post.X_WP = X_WC * Eigen::Translation3d(0, -0.05, 0.19);
  post.size = Eigen::Vector3d(0.06, 0.06, 0.05);
  geometry.primitives.push_back(post);
  SimulatedUr5e arm(model, q0);
  arm.MonitorCollisions(std::make_shared<const SceneCollision>(geometry), scene.bodies);
  Twist forward = Twist::Zero();
  forward[2] = 0.1;
  const Drive drive = DriveInto(&arm, forward, 1.2);

  // Approaching: the clearance falls as the camera advances (the tool's
  // tip, 4 cm ahead of the lens, stays nearest), from the closed-form gap.
  EXPECT_NEAR(drive.leaf[0], 0.07 - 0.04 - kDiscHalfThickness, 1e-5);
  const std::size_t mid = 100;  // 0.2 s
  EXPECT_NEAR(drive.leaf[0] - drive.leaf[mid], drive.travel[mid], 1e-3);
  const CollisionMetrics& m = drive.metrics;
  EXPECT_GT(m.contact_steps[static_cast<std::size_t>(ObjectClass::kLeaf)], 0);
  EXPECT_LT(m.Clearance(ObjectClass::kLeaf), 0.0);
  EXPECT_GT(m.leaf_contact_time_s, 0.0);
  // The first contact with the post ends the collision-free part.
  std::size_t first_leaf = 0, first_post = 0;
  while (first_leaf < drive.leaf.size() && drive.leaf[first_leaf] > 0.0) ++first_leaf;
  while (first_post < drive.rigid.size() && drive.rigid[first_post] > 0.0) ++first_post;
  ASSERT_LT(first_leaf, first_post);
  ASSERT_LT(first_post, drive.rigid.size());
  EXPECT_GT(m.SelfClearance(), 0.0);  // (driven further, the wrist folds onto the forearm)
  EXPECT_EQ(m.collision_steps, static_cast<long long>(drive.rigid.size() - first_post));
  EXPECT_NEAR(m.collision_time_s, (drive.rigid.size() - 1 - first_post) * kDt, 1e-9);
  EXPECT_NEAR(m.max_penetration, std::max(-m.Clearance(ObjectClass::kRigid), -m.Clearance(ObjectClass::kLeaf)), 1e-12);
  // Struck as far as the camera went on after the contact (EPA's depth, within 2 mm).
  EXPECT_NEAR(-m.Clearance(ObjectClass::kRigid), drive.travel.back() - drive.travel[first_post - 1], 0.002);
  EXPECT_NEAR(drive.rigid[0], 0.14 - 0.04, 1e-5);
  EXPECT_EQ(m.Clearance(ObjectClass::kOoi), std::numeric_limits<double>::infinity());
}

// The same drive with the safety filter between the command and the arm,
// its map built from what the simulated camera sees (15 frames a second,
// the red segmentation): the leaf and the post, now 25 and 32 cm below the
// camera (beyond its 10 cm minimum depth), are seen; the camera slows and
// stops short of the leaf with the margin kept by every body, and nothing
// is touched. With the blind-zone policy nothing is touched either (the
// camera stops sooner: where no ray returned, as beside the leaf here,
// the space in front of the lens stays unknown).
TEST(CollisionAccounting, NoContactWithTheSafetyFilter) {
  SceneDescription scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  const Ur5eModel model = RobotOf(scene);
  Joints q0;
  q0 << 0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0;
  const Eigen::Isometry3d X_WC = CameraPose(model, q0);
  SceneGeometry geometry;
  Primitive leaf;
  leaf.shape = PrimitiveShape::kDisc;
  leaf.X_WP = X_WC * Eigen::Translation3d(0, -0.05, 0.25);
  leaf.size = Eigen::Vector3d(0.06, 0.06, 0);
  leaf.color_rgb = Eigen::Vector3d(0.2, 0.55, 0.15);
  geometry.primitives.push_back(leaf);
  Primitive post;
  post.shape = PrimitiveShape::kBox;
  post.X_WP = X_WC * Eigen::Translation3d(0, -0.05, 0.37);
  post.size = Eigen::Vector3d(0.1, 0.1, 0.05);
  geometry.primitives.push_back(post);
  Primitive target;  // something for the camera's segmentation to call the OOI
  target.shape = PrimitiveShape::kSphere;
  target.X_WP = X_WC * Eigen::Translation3d(0.12, 0.0, 0.4);
  target.size = Eigen::Vector3d(0.01, 0, 0);
  target.color_rgb = Eigen::Vector3d(0.8, 0.05, 0.05);
  target.ooi = true;
  geometry.primitives.push_back(target);
  for (const UnknownSpace unknown :
       {UnknownSpace::kFree, UnknownSpace::kBlindZoneOccupied, UnknownSpace::kUnseenOccupied}) {
    SafetyParams params;
    params.unknown = unknown;
    MapSafetyFilter filter(model, Ur5eBodies(model, scene.bodies), params);
    CameraSensor camera(geometry, scene.camera, SimulatedCameraSegmentation());
    SimulatedUr5e arm(model, q0);
    arm.MonitorCollisions(std::make_shared<const SceneCollision>(geometry), scene.bodies);
    Twist forward = Twist::Zero();
    forward[2] = 0.1;
    CollisionMetrics metrics;
    double least_map = std::numeric_limits<double>::infinity();
    for (int k = 0; k * kDt < 4.0; ++k) {
      if (k % 33 == 0) filter.AddCloud(*camera.Observe(arm.X_WC(), k * kDt));  // 15 Hz
      arm.SetVelocity(filter.Filter(forward, arm));
      StepRecord record;
      record.t = k * kDt;
      arm.Record(&record);
      metrics.Add(*record.contact, record.t);
      least_map = std::min(least_map, filter.last().map_clearance);
      arm.Advance(kDt);
    }
    SCOPED_TRACE(ToString(unknown));
    EXPECT_GT(filter.map().occupied(), 100);
    EXPECT_EQ(metrics.collision_steps, 0);
    EXPECT_EQ(metrics.contact_steps[static_cast<std::size_t>(ObjectClass::kLeaf)], 0);
    EXPECT_GT(metrics.Clearance(ObjectClass::kLeaf), 0.5 * params.margin);
    // The damper keeps the map's margin to within what a 2 ms step and a
    // switching nearest voxel (and, in the blind zone, unknown voxels that
    // enter the margin as it moves) let through. With unseen the links keep
    // the arm near its start (the camera goes 2.5 cm in the 4 s), and a new
    // capture's blind zone can land within the tool's and the camera's
    // margin (0.8 cm from them at the least).
    EXPECT_GT(least_map, (unknown == UnknownSpace::kUnseenOccupied ? 0.25 : 0.5) * params.margin);
    if (unknown == UnknownSpace::kFree) {
      // It went most of the way: within the influence distance of the leaf.
      EXPECT_LT(metrics.Clearance(ObjectClass::kLeaf), params.influence);
    }
  }
}

// A closed-loop run on the vine scene: every step's record carries the
// accounting, the run's figures agree with the steps, and with the
// accounting off nothing is recorded.
TEST(CollisionAccounting, ClosedLoopRunCarriesIt) {
  ClosedLoopConfig config;
  config.scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  config.t_max = 0.5;
  double least_rigid = std::numeric_limits<double>::infinity();
  long long steps = 0;
  const ClosedLoopResult on = RunClosedLoop(config, [&](const StepRecord& s) {
    ASSERT_TRUE(s.contact.has_value());
    EXPECT_EQ(s.contact->bodies.size(), 10u);
    least_rigid = std::min(least_rigid, s.contact->Clearance(ObjectClass::kRigid));
    ++steps;
  });
  ASSERT_TRUE(on.loop.metrics.collisions.has_value());
  EXPECT_EQ(on.loop.metrics.collisions->Clearance(ObjectClass::kRigid), least_rigid);
  EXPECT_GT(least_rigid, 0.0);
  EXPECT_EQ(on.body_names.size(), 10u);
  EXPECT_EQ(on.body_names.front(), "shoulder");
  EXPECT_EQ(on.loop.metrics.joint_limit_steps, 0);
  EXPECT_GT(steps, 0);
  config.account_collisions = false;
  const ClosedLoopResult off = RunClosedLoop(config, [](const StepRecord& s) { EXPECT_FALSE(s.contact); });
  EXPECT_FALSE(off.loop.metrics.collisions.has_value());
  EXPECT_EQ(off.loop.final_pose.dist_roi, on.loop.final_pose.dist_roi);  // accounting changes nothing
}

}  // namespace
}  // namespace unveil
