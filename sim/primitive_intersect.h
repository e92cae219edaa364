#pragma once
/// @file
/// The exact intersection of a ray segment with a primitive, in double
/// precision, in the primitive's own frame: the solids (sphere, box,
/// cylinder, capsule) are closed, so a segment that starts inside one hits
/// it at its origin; the disc (a leaf) has no thickness and both faces.
/// Shared by the camera's analytic and Embree engines.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "sim/primitive.h"

namespace unveil {
namespace primitive_intersect {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Entry and exit of the ray o + t·d (t ∈ ℝ) through the slab |o_a + t d_a| ≤ e
// on one axis; false if it misses it. `axis_normal` is −1 or +1: which face
// the entry is on.
inline bool Slab(double o, double d, double e, double* t_in, double* t_out, double* entry_sign) {
  if (d == 0.0) {
    if (std::abs(o) > e) return false;
    *t_in = -kInf;
    *t_out = kInf;
    *entry_sign = 0.0;
    return true;
  }
  const double t0 = (-e - o) / d, t1 = (e - o) / d;
  *t_in = std::min(t0, t1);
  *t_out = std::max(t0, t1);
  *entry_sign = d > 0.0 ? -1.0 : 1.0;
  return true;
}

// The roots t_in ≤ t_out of |o + t d|² = r² in the plane of x and y (the
// infinite cylinder about z), or false: no real root. Parallel to the axis:
// the whole line inside or outside.
inline bool InfiniteCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double* t_in, double* t_out) {
  const double a = d.x() * d.x() + d.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a == 0.0) {
    if (c > 0.0) return false;
    *t_in = -kInf;
    *t_out = kInf;
    return true;
  }
  const double b = o.x() * d.x() + o.y() * d.y();
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  const double root = std::sqrt(disc);
  *t_in = (-b - root) / a;
  *t_out = (-b + root) / a;
  return true;
}

// The entry root of |o + t d − centre|² = r², or +∞.
inline double SphereEntry(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& centre, double r) {
  const Eigen::Vector3d q = o - centre;
  const double a = d.squaredNorm(), b = q.dot(d), c = q.squaredNorm() - r * r;
  const double disc = b * b - a * c;
  if (disc < 0.0) return kInf;
  return (-b - std::sqrt(disc)) / a;
}

}  // namespace primitive_intersect

// The first hit in [0, 1] of the segment o + t·d, t ∈ [0, 1], with primitive
// `p` in its own frame: t and the normal there (not normalised), or +∞.
inline __attribute__((always_inline)) double IntersectPrimitiveLocal(const Primitive& p, const Eigen::Vector3d& o,
                                                             const Eigen::Vector3d& d, Eigen::Vector3d* n) {
  using primitive_intersect::InfiniteCylinder, primitive_intersect::kInf, primitive_intersect::Slab,
      primitive_intersect::SphereEntry;
  const Eigen::Vector3d& s = p.size;
  switch (p.shape) {
    case PrimitiveShape::kSphere: {
      if (o.squaredNorm() < s.x() * s.x()) {  // from inside: at the origin, as SceneWorld::CastRay
        *n = o;
        return 0.0;
      }
      const double t = SphereEntry(o, d, Eigen::Vector3d::Zero(), s.x());
      if (!(t >= 0.0 && t <= 1.0)) return kInf;
      *n = o + t * d;
      return t;
    }
    case PrimitiveShape::kBox:
    case PrimitiveShape::kCylinder: {
      double t_in = -kInf, t_out = kInf;
      int entry_axis = -1;  // 0-2: a face of that axis; 3: the cylinder's side
      double entry_sign = 0.0;
      const int first_slab = p.shape == PrimitiveShape::kBox ? 0 : 2;
      for (int a = first_slab; a < 3; ++a) {
        double a_in, a_out, sign;
        if (!Slab(o[a], d[a], s[a], &a_in, &a_out, &sign)) return kInf;
        if (a_in > t_in) {
          t_in = a_in;
          entry_axis = a;
          entry_sign = sign;
        }
        t_out = std::min(t_out, a_out);
      }
      if (p.shape == PrimitiveShape::kCylinder) {
        double c_in, c_out;
        if (!InfiniteCylinder(o, d, s.x(), &c_in, &c_out)) return kInf;
        if (c_in > t_in) {
          t_in = c_in;
          entry_axis = 3;
        }
        t_out = std::min(t_out, c_out);
      }
      if (t_in > t_out || t_out < 0.0 || t_in > 1.0) return kInf;
      if (t_in < 0.0) {  // from inside
        *n = o;
        return 0.0;
      }
      const Eigen::Vector3d q = o + t_in * d;
      *n = entry_axis == 3 ? Eigen::Vector3d(q.x(), q.y(), 0.0) : entry_sign * Eigen::Vector3d::Unit(entry_axis);
      return t_in;
    }
    case PrimitiveShape::kCapsule: {
      const double r = s.x(), h = s.z();
      const double z_in = std::clamp(o.z(), -h, h);
      if ((o - Eigen::Vector3d(0, 0, z_in)).squaredNorm() < r * r) {
        *n = o;
        return 0.0;
      }
      double best = kInf;
      double c_in, c_out;
      // (From outside: every hit ahead has t ≥ 0; the nearest of the body's and the two ends'.)
      if (InfiniteCylinder(o, d, r, &c_in, &c_out) && c_in >= 0.0 && std::abs(o.z() + c_in * d.z()) <= h) {
        best = c_in;
        const Eigen::Vector3d q = o + c_in * d;
        *n = Eigen::Vector3d(q.x(), q.y(), 0.0);
      }
      for (const double z : {-h, h}) {
        const Eigen::Vector3d centre(0, 0, z);
        const double t = SphereEntry(o, d, centre, r);
        if (t >= 0.0 && t < best) {
          best = t;
          *n = o + t * d - centre;
        }
      }
      return best <= 1.0 ? best : kInf;
    }
    case PrimitiveShape::kDisc: {
      if (d.z() == 0.0) return kInf;
      const double t = -o.z() / d.z();
      if (!(t >= 0.0 && t <= 1.0)) return kInf;
      const double x = (o.x() + t * d.x()) / s.x(), y = (o.y() + t * d.y()) / s.y();
      if (x * x + y * y > 1.0) return kInf;
      *n = Eigen::Vector3d::UnitZ();
      return t;
    }
  }
  return kInf;
}

// The primitive's bounding box in its own frame.
inline Eigen::Vector3d PrimitiveHalfExtents(const Primitive& p) {
  const Eigen::Vector3d& s = p.size;
  switch (p.shape) {
    case PrimitiveShape::kSphere:
      return Eigen::Vector3d::Constant(s.x());
    case PrimitiveShape::kBox:
      return s;
    case PrimitiveShape::kCylinder:
      return Eigen::Vector3d(s.x(), s.x(), s.z());
    case PrimitiveShape::kCapsule:
      return Eigen::Vector3d(s.x(), s.x(), s.z() + s.x());
    case PrimitiveShape::kDisc:
      return Eigen::Vector3d(s.x(), s.y(), 0.0);
  }
  return s;
}

}  // namespace unveil
