#pragma once
/// @file
/// A bounding-volume hierarchy over a set of triangles, for the least signed
/// distance of a robot body (a capsule or a box) to them: the collision
/// accounting's query against a scene's meshes (sim/scene_collision.h).
///
/// The tree holds axis-aligned boxes, each node split at the median of its
/// triangles' centroids along their widest axis, up to 4 triangles a leaf.
/// A query walks it depth first, the nearer child first, and leaves out a
/// node whose lower bound (from its box and its bounding sphere) is no less
/// than the least distance found: the result is the exact minimum over
/// every triangle of the closed forms of lib/robot/convex_distance.h.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "lib/robot/convex_distance.h"
#include "lib/robot/ur5e_bodies.h"

namespace unveil {

class TriangleTree {
 public:
  explicit TriangleTree(std::vector<Triangle> triangles);

  /// min over the triangles of SignedDistance(body, triangle); +∞ for none.
  double SignedDistance(const PlacedBody& body) const;

  std::size_t size() const { return triangles_.size(); }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;  // the box of its triangles
    Eigen::Vector3d centre;  // the box's centre, and
    double radius{0.0};      // the radius of the sphere about it that holds them
    int first{0}, count{0};  // a leaf's triangles: triangles_[first, first + count)
    int left{-1}, right{-1};
  };
  int Build(int first, int count);

  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
};

}  // namespace unveil
