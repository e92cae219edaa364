#include "lib/robot/convex_distance.h"

#include <algorithm>
#include <cmath>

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

double ClosestParameterOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 <= 1e-18) return 0.0;
  return std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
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

}  // namespace unveil
