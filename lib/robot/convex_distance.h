#pragma once
/// @file
/// Exact distances between the convex shapes of a robot's collision model
/// and a scene's: points, segments, capsules, boxes and triangles. The
/// robot's self-collision, the safety filter and the simulator's mesh
/// queries (sim/triangle_tree.h) use them; the simulator's primitives use
/// FCL and are checked against these.
///
/// A signed distance is the gap between two shapes when they are apart and
/// minus the penetration when they overlap. For a capsule the penetration is
/// that of its axis segment's nearest point (exact for a sphere, and for a
/// capsule whose axis stays outside the other shape).

#include <algorithm>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace unveil {

/// A capsule: the points within `radius` of the segment a_W–b_W.
struct Capsule {
  Eigen::Vector3d a_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d b_W{Eigen::Vector3d::Zero()};
  double radius{0.0};
};

/// A box: half extents along the axes of its pose X_WB, centred on it.
struct Box {
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d half_extents{Eigen::Vector3d::Zero()};
};

/// A triangle, its corners in the world frame. A triangle is a sheet: it
/// has no inside.
struct Triangle {
  Eigen::Vector3d a_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d b_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d c_W{Eigen::Vector3d::Zero()};
};

/// The closest points of segments p0–p1 and q0–q1: p0 + s (p1 − p0) and
/// q0 + t (q1 − q0), s and t in [0, 1] (Ericson, Real-Time Collision
/// Detection, 5.1.9; parallel segments take the first minimum found).
void ClosestPointsOfSegments(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                             const Eigen::Vector3d& q1, double* s, double* t);

/// The parameter in [0, 1] of the point of segment a–b nearest to p.
/// (Inline: the safety filter's nearest-voxel search calls it per voxel.)
inline double ClosestParameterOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 <= 1e-18) return 0.0;
  return std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
}

/// |p − nearest point of segment a–b|.
double PointSegmentDistance(const Eigen::Vector3d& p_W, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W);

/// The signed distance from p to the box's surface (negative inside: minus
/// the distance to the nearest face).
double SignedDistanceToBox(const Box& box, const Eigen::Vector3d& p_W);

/// min over the segment of SignedDistanceToBox (a convex function along the
/// segment, minimised by golden-section search to 1e-12 of its length);
/// `t` gets the parameter of the minimum when given.
double SegmentBoxSignedDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const Box& box,
                                double* t = nullptr);

/// The point of the triangle nearest to p (Ericson, 5.1.5; of a degenerate
/// triangle, the nearest point of its three edges).
Eigen::Vector3d ClosestPointOnTriangle(const Triangle& triangle, const Eigen::Vector3d& p_W);

/// The distance between segment a–b and the triangle: 0 where the segment
/// meets it, else the least of its ends' distances to the triangle and its
/// distances to the triangle's edges.
double SegmentTriangleDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const Triangle& triangle);

/// The largest gap between the projections of the box and the triangle on
/// the 13 separating axes of the pair (the box's 3 axes, the triangle's
/// normal, the 9 cross products of their edges). Positive: they are apart
/// and it is a lower bound of their distance; otherwise they overlap and
/// it is minus their penetration depth (the least translation that parts
/// them, exact for two convex polytopes).
double SeparatingAxisGap(const Box& box, const Triangle& triangle);

/// Signed distances of two capsules, a capsule and a box, and a point and a
/// capsule (see the file's comment).
double SignedDistance(const Capsule& a, const Capsule& b);
double SignedDistance(const Capsule& capsule, const Box& box);
double SignedDistance(const Eigen::Vector3d& p_W, const Capsule& capsule);

/// A capsule and a triangle: SegmentTriangleDistance − radius (a triangle
/// through the axis is `radius` deep, the rule of the file's comment).
double SignedDistance(const Capsule& capsule, const Triangle& triangle);

/// A box and a triangle: apart, their distance (the least of the
/// triangle's edges' distances to the box and the box's edges' distances to
/// the triangle); overlapping, SeparatingAxisGap (minus the penetration).
double SignedDistance(const Box& box, const Triangle& triangle);

}  // namespace unveil
