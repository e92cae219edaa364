#pragma once
/// @file
/// The scene's solids for the collision accounting: the signed clearance of
/// a robot body (lib/robot/ur5e_bodies.h) to the nearest object of each
/// class (lib/loop/contact.h).
///
/// Primitives are queried with FCL 0.7 (the collision library MoveIt uses),
/// a disc as a flat ellipsoid (kDiscHalfThickness thick each side): the
/// distance when apart is FCL's (GJK); when overlapping, minus the deepest
/// contact's penetration (EPA; the closed form for a robot capsule against
/// a sphere, capsule or box).
///
/// A class's mesh triangles, of every mesh, go into one TriangleTree
/// (sim/triangle_tree.h): the exact closed forms of a capsule or a box to a
/// triangle. A triangle is a sheet, so a mesh counts as its surface: a body
/// wholly inside a closed mesh and touching none of its triangles reads the
/// distance to them. A leaf's cut-out quad counts as the whole quad (its
/// contacts are an upper bound).

#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "lib/loop/contact.h"
#include "lib/robot/ur5e.h"
#include "lib/robot/ur5e_bodies.h"
#include "sim/scene_geometry.h"

namespace unveil {

/// Half the thickness a disc (a leaf primitive) is given (m).
inline constexpr double kDiscHalfThickness = 0.0005;

class SceneCollision {
 public:
  explicit SceneCollision(const SceneGeometry& geometry);
  ~SceneCollision();
  SceneCollision(const SceneCollision&) = delete;
  SceneCollision& operator=(const SceneCollision&) = delete;

  /// The body's signed clearance to each class (m), +∞ for a class the scene
  /// does not have.
  std::array<double, kObjectClassCount> Clearance(const PlacedBody& body) const;

  /// How many objects of the class (primitives, and a mesh's triangles of
  /// the class as one).
  int objects(ObjectClass object_class) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The robot's clearances at joints q: each moving body of `bodies` (all
/// but the fixed ones, in order) to each class of `scene`, and to the other
/// bodies of `self_pairs` (SelfCollisionPairs()). What the collision
/// accounting records each step, and what a drawn start must keep clear.
ContactStep ContactAt(const SceneCollision& scene, const Ur5eModel& model, const std::vector<RobotBody>& bodies,
                      const std::vector<std::pair<int, int>>& self_pairs, const Joints& q);

}  // namespace unveil
