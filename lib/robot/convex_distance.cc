#include "lib/robot/convex_distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace unveil {

void ClosestPointsOfSegments(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                             const Eigen::Vector3d& q1, double* s, double* t) {
  constexpr double kTiny = 1e-18;
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  if (a <= kTiny && e <= kTiny) {  // two points
    *s = *t = 0.0;
    return;
  }
  if (a <= kTiny) {  // the first is a point
    *s = 0.0;
    *t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= kTiny) {  // the second is a point
    *t = 0.0;
    *s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  // Not parallel: the nearest s on the first line, clamped; parallel: s = 0.
  *s = denom > kTiny * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  *t = (b * *s + f) / e;
  if (*t < 0.0) {
    *t = 0.0;
    *s = std::clamp(-c / a, 0.0, 1.0);
  } else if (*t > 1.0) {
    *t = 1.0;
    *s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

double PointSegmentDistance(const Eigen::Vector3d& p_W, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) {
  const double t = ClosestParameterOnSegment(a_W, b_W, p_W);
  return (p_W - (a_W + t * (b_W - a_W))).norm();
}

namespace {

// The signed distance of p_B (in the box's frame) to a box centred there.
double SignedDistanceInBox(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& p_B) {
  const Eigen::Vector3d q = p_B.cwiseAbs() - half_extents;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

}  // namespace

double SignedDistanceToBox(const Box& box, const Eigen::Vector3d& p_W) {
  return SignedDistanceInBox(box.half_extents, box.X_WB.inverse() * p_W);
}

double SegmentBoxSignedDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const Box& box, double* t) {
  // The signed distance of a convex set is a convex function of the point,
  // hence of the parameter along the segment: golden-section search finds
  // its minimum. 60 rounds shrink [0, 1] to 0.618^60 ≈ 3e-13.
  const Eigen::Isometry3d X_BW = box.X_WB.inverse();
  const Eigen::Vector3d a_B = X_BW * a_W, ab_B = X_BW.linear() * (b_W - a_W);
  const auto f = [&](double u) { return SignedDistanceInBox(box.half_extents, a_B + u * ab_B); };
  const double golden = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 60; ++i) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - golden * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + golden * (hi - lo);
      f2 = f(x2);
    }
  }
  // The ends too: the minimum of a convex function over [0, 1] may sit on one.
  double best_u = 0.5 * (lo + hi), best = f(best_u);
  for (const double u : {0.0, 1.0}) {
    const double value = f(u);
    if (value < best) best = value, best_u = u;
  }
  if (t != nullptr) *t = best_u;
  return best;
}

double SignedDistance(const Capsule& a, const Capsule& b) {
  double s = 0.0, t = 0.0;
  ClosestPointsOfSegments(a.a_W, a.b_W, b.a_W, b.b_W, &s, &t);
  const Eigen::Vector3d pa = a.a_W + s * (a.b_W - a.a_W), pb = b.a_W + t * (b.b_W - b.a_W);
  return (pa - pb).norm() - a.radius - b.radius;
}

double SignedDistance(const Capsule& capsule, const Box& box) {
  return SegmentBoxSignedDistance(capsule.a_W, capsule.b_W, box) - capsule.radius;
}

double SignedDistance(const Eigen::Vector3d& p_W, const Capsule& capsule) {
  return PointSegmentDistance(p_W, capsule.a_W, capsule.b_W) - capsule.radius;
}

Eigen::Vector3d ClosestPointOnTriangle(const Triangle& tri, const Eigen::Vector3d& p) {
  const Eigen::Vector3d &a = tri.a_W, &b = tri.b_W, &c = tri.c_W;
  const Eigen::Vector3d ab = b - a, ac = c - a;
  if (ab.cross(ac).squaredNorm() <= 1e-30 * std::max(1.0, ab.squaredNorm() * ac.squaredNorm())) {
    // Degenerate: the nearest of its three edges' points.
    Eigen::Vector3d best = a;
    double best2 = std::numeric_limits<double>::infinity();
    for (const auto& [u, v] : {std::pair{&a, &b}, std::pair{&b, &c}, std::pair{&c, &a}}) {
      const Eigen::Vector3d q = *u + ClosestParameterOnSegment(*u, *v, p) * (*v - *u);
      if ((q - p).squaredNorm() < best2) best2 = (q - p).squaredNorm(), best = q;
    }
    return best;
  }
  // Ericson's Voronoi-region walk: the corners, the edges, the face.
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double SegmentTriangleDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const Triangle& tri) {
  const std::array<const Eigen::Vector3d*, 3> corner{&tri.a_W, &tri.b_W, &tri.c_W};
  const Eigen::Vector3d n = (tri.b_W - tri.a_W).cross(tri.c_W - tri.a_W);
  // Where the segment crosses the triangle's plane inside it: 0.
  const double da = n.dot(a_W - tri.a_W), db = n.dot(b_W - tri.a_W);
  if (n.squaredNorm() > 0.0 && ((da <= 0.0 && db >= 0.0) || (da >= 0.0 && db <= 0.0)) && da != db) {
    const Eigen::Vector3d p = a_W + (da / (da - db)) * (b_W - a_W);
    bool inside = true;
    for (int i = 0; i < 3 && inside; ++i) {
      const Eigen::Vector3d& u = *corner[i];
      const Eigen::Vector3d& v = *corner[(i + 1) % 3];
      inside = n.dot((v - u).cross(p - u)) >= 0.0;
    }
    if (inside) return 0.0;
  }
  // Apart (or in the plane): an end nearest to the triangle, or the
  // segment nearest to one of its edges.
  double best = std::min((ClosestPointOnTriangle(tri, a_W) - a_W).norm(), (ClosestPointOnTriangle(tri, b_W) - b_W).norm());
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& u = *corner[i];
    const Eigen::Vector3d& v = *corner[(i + 1) % 3];
    double s = 0.0, t = 0.0;
    ClosestPointsOfSegments(a_W, b_W, u, v, &s, &t);
    best = std::min(best, ((a_W + s * (b_W - a_W)) - (u + t * (v - u))).norm());
  }
  return best;
}

double SeparatingAxisGap(const Box& box, const Triangle& tri) {
  const Eigen::Matrix3d& R = box.X_WB.linear();
  const Eigen::Vector3d centre = box.X_WB.translation();
  const std::array<Eigen::Vector3d, 3> edge{tri.b_W - tri.a_W, tri.c_W - tri.b_W, tri.a_W - tri.c_W};
  double gap = -std::numeric_limits<double>::infinity();
  const auto along = [&](const Eigen::Vector3d& axis, double scale) {
    const double length = axis.norm();
    // Parallel edges give no axis: the other axes cover their pair.
    if (length <= 1e-9 * scale || length == 0.0) return;
    const Eigen::Vector3d L = axis / length;
    const double c = centre.dot(L);
    const double r = box.half_extents.x() * std::abs(R.col(0).dot(L)) + box.half_extents.y() * std::abs(R.col(1).dot(L)) +
                     box.half_extents.z() * std::abs(R.col(2).dot(L));
    const double t0 = tri.a_W.dot(L), t1 = tri.b_W.dot(L), t2 = tri.c_W.dot(L);
    const double lo = std::min({t0, t1, t2}), hi = std::max({t0, t1, t2});
    gap = std::max(gap, std::max(lo - (c + r), (c - r) - hi));
  };
  for (int i = 0; i < 3; ++i) along(R.col(i), 1.0);
  along(edge[0].cross(edge[1]), edge[0].norm() * edge[1].norm());
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) along(R.col(i).cross(edge[j]), edge[j].norm());
  }
  return gap;
}

double SignedDistance(const Capsule& capsule, const Triangle& triangle) {
  return SegmentTriangleDistance(capsule.a_W, capsule.b_W, triangle) - capsule.radius;
}

double SignedDistance(const Box& box, const Triangle& tri) {
  const double gap = SeparatingAxisGap(box, tri);
  if (gap <= 0.0) return gap;
  // Apart: the nearest points are a corner or an edge of one against the
  // other, so the triangle's edges against the box and the box's edges
  // against the triangle cover them.
  double best = std::numeric_limits<double>::infinity();
  const std::array<const Eigen::Vector3d*, 3> corner{&tri.a_W, &tri.b_W, &tri.c_W};
  for (int i = 0; i < 3; ++i) best = std::min(best, SegmentBoxSignedDistance(*corner[i], *corner[(i + 1) % 3], box));
  const Eigen::Vector3d& h = box.half_extents;
  const auto vertex = [&](int k) {
    return box.X_WB * Eigen::Vector3d((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z());
  };
  for (int k = 0; k < 8; ++k) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      if ((k & bit) == 0) best = std::min(best, SegmentTriangleDistance(vertex(k), vertex(k | bit), tri));
    }
  }
  return best;
}

}  // namespace unveil
