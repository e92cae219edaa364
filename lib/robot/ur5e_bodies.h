#pragma once
/// @file
/// The collision model of the UR5e with its camera: capsules around the
/// links, from Universal Robots' published dimensions, and on the flange the
/// camera mount, the camera's body and a tool. docs/collisions.md draws them
/// over the arm.
///
/// The links (DH frames of lib/robot/ur5e.h; lateral offsets along the joint
/// axes as in UR's drawings: the upper arm 138 mm from the base's axis, the
/// forearm 7 mm, the wrists at d4 = 133.3 mm):
///   base       r 75 mm, along the base's z from 80 to 160 mm (its bottom
///              sphere 5 mm above the base plane; fixed);
///   shoulder   r 75 mm, along joint 2's axis from the base's axis to 138 mm;
///   upper_arm  r 60 mm, shoulder to elbow, 138 mm off;
///   elbow      r 60 mm, along joint 3's axis from 7 to 138 mm;
///   forearm    r 50 mm, elbow to wrist 1, 7 mm off;
///   wrist_1    r 45 mm, along joint 4's axis from 7 to 133.3 mm;
///   wrist_2    r 45 mm, along joint 5's axis over d5;
///   wrist_3    r 45 mm, along joint 6's axis, its cap ending on the flange.
/// On the flange (Ur5eBodyParams): the mount, a capsule from the flange's
/// centre to the middle of the camera body's back face; the camera, a box (a RealSense D435:
/// 90 x 25 x 25 mm, its front face in the lens plane, centred on the optical
/// axis); the tool, a capsule along the flange's z.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "lib/robot/convex_distance.h"
#include "lib/robot/ur5e.h"

namespace unveil {

/// The parts on the flange, which differ from cell to cell.
struct Ur5eBodyParams {
  double tool_radius{0.02};  ///< m
  double tool_length{0.06};  ///< m, from the flange's face to the tool's tip along its z; 0: no tool
  double mount_radius{0.015};  ///< m
  Eigen::Vector3d camera_half_extents{0.045, 0.0125, 0.0125};  ///< m, in the camera frame (x, y, z)
  Eigen::Vector3d camera_center_C{0.0, 0.0, -0.0125};          ///< the body's centre in the camera frame, m
};

/// Throws InputError naming the field: the radii and half extents > 0, the
/// tool's length ≥ 0, everything finite.
void ValidateBodyParams(const Ur5eBodyParams& params);

enum class BodyShape { kCapsule, kBox };

/// One convex body, in the frame that carries it.
struct RobotBody {
  std::string name;
  int frame{0};  ///< into LinkFrames(): 0 the base, 6 the flange
  BodyShape shape{BodyShape::kCapsule};
  Eigen::Vector3d a_F{Eigen::Vector3d::Zero()};  ///< capsule: its segment's ends in the frame
  Eigen::Vector3d b_F{Eigen::Vector3d::Zero()};
  double radius{0.0};                               ///< capsule
  Eigen::Isometry3d X_FB{Eigen::Isometry3d::Identity()};  ///< box: its pose in the frame
  Eigen::Vector3d half_extents{Eigen::Vector3d::Zero()};  ///< box
  bool fixed() const { return frame == 0; }
};

/// A body placed in the world: a capsule or a box.
struct PlacedBody {
  BodyShape shape{BodyShape::kCapsule};
  Capsule capsule;
  Box box;
};

/// The model's bodies, in the order of the file's comment (base first, the
/// flange's mount, camera and tool last; no tool when its length is 0).
/// The mount and the camera follow model.X_EC.
std::vector<RobotBody> Ur5eBodies(const Ur5eModel& model, const Ur5eBodyParams& params = {});

/// The bodies in the world at joints q.
std::vector<PlacedBody> PlaceBodies(const Ur5eModel& model, const std::vector<RobotBody>& bodies, const Joints& q);

/// The signed distance of two placed bodies (lib/robot/convex_distance.h).
/// Throws std::logic_error for two boxes (the model has one).
double SignedDistance(const PlacedBody& a, const PlacedBody& b);

/// Where two placed bodies come nearest: their signed distance, the point
/// of each nearest the other (on its surface), and the unit direction from
/// b's point to a's (the direction that separates them).
struct BodyWitness {
  double d{0.0};
  Eigen::Vector3d on_a{Eigen::Vector3d::Zero()}, on_b{Eigen::Vector3d::Zero()};
  Eigen::Vector3d n{Eigen::Vector3d::UnitZ()};
};
/// Throws std::logic_error for two boxes.
BodyWitness NearestPoints(const PlacedBody& a, const PlacedBody& b);

/// A plane of the cell that the arm keeps to one side of (a table's top, a
/// wall: UR's "safety planes"), in the world: the half-space
/// normal_Wᵀ(x − point_W) < 0 is solid.
struct SafetyPlane {
  Eigen::Vector3d point_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d normal_W{Eigen::Vector3d::UnitZ()};  ///< unit, out of the solid
};

/// Where a placed body comes nearest a plane: its signed distance (< 0:
/// through it) and the body's point nearest it (deepest when through); the
/// separating direction is the plane's normal. A capsule's point is on the
/// cap of its lower end (the middle of its segment when both ends are as
/// low); a box's, its lowest corner (the middle of its lowest edge or face
/// when the plane is parallel to them).
struct PlaneWitness {
  double d{0.0};
  Eigen::Vector3d on_body{Eigen::Vector3d::Zero()};
};
PlaneWitness NearestToPlane(const PlacedBody& body, const SafetyPlane& plane);

/// The pairs of bodies whose contact is a self-collision: all pairs but
/// those on the same or adjacent frames, those that touch (signed distance
/// < 1 mm) with the arm stretched out at q = 0, where touching bodies are
/// joined by construction, and those whose distance the joints do not
/// change (by under 1 mm over 64 seeded random joint vectors: the base and
/// the upper arm, which turns in its plane beside it).
std::vector<std::pair<int, int>> SelfCollisionPairs(const Ur5eModel& model, const std::vector<RobotBody>& bodies);

}  // namespace unveil
