#include "sim/triangle_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace unveil {
namespace {

constexpr int kLeafSize = 4;

Eigen::Vector3d Centroid(const Triangle& t) { return (t.a_W + t.b_W + t.c_W) / 3.0; }

// The gap between two axis-aligned boxes (0 where they overlap).
double BoxGap(const Eigen::Vector3d& lo1, const Eigen::Vector3d& hi1, const Eigen::Vector3d& lo2,
              const Eigen::Vector3d& hi2) {
  return (lo1 - hi2).cwiseMax(lo2 - hi1).cwiseMax(0.0).norm();
}

// What a query needs of the body, computed once.
struct Query {
  const PlacedBody& body;
  Eigen::Vector3d lo, hi;  // the box of the capsule's axis, or of the box body
  Eigen::Isometry3d X_BW;  // a box body: world to its frame
};

Query QueryOf(const PlacedBody& body) {
  Query q{body, {}, {}, Eigen::Isometry3d::Identity()};
  if (body.shape == BodyShape::kCapsule) {
    q.lo = body.capsule.a_W.cwiseMin(body.capsule.b_W);
    q.hi = body.capsule.a_W.cwiseMax(body.capsule.b_W);
  } else {
    const Eigen::Vector3d extent = body.box.X_WB.linear().cwiseAbs() * body.box.half_extents;
    q.lo = body.box.X_WB.translation() - extent;
    q.hi = body.box.X_WB.translation() + extent;
    q.X_BW = body.box.X_WB.inverse();
  }
  return q;
}

}  // namespace

TriangleTree::TriangleTree(std::vector<Triangle> triangles) : triangles_(std::move(triangles)) {
  if (triangles_.empty()) return;
  nodes_.reserve(2 * triangles_.size() / kLeafSize + 2);
  Build(0, static_cast<int>(triangles_.size()));
}

int TriangleTree::Build(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Eigen::Vector3d centroid_lo = lo, centroid_hi = hi;
  for (int i = first; i < first + count; ++i) {
    const Triangle& t = triangles_[i];
    lo = lo.cwiseMin(t.a_W).cwiseMin(t.b_W).cwiseMin(t.c_W);
    hi = hi.cwiseMax(t.a_W).cwiseMax(t.b_W).cwiseMax(t.c_W);
    centroid_lo = centroid_lo.cwiseMin(Centroid(t));
    centroid_hi = centroid_hi.cwiseMax(Centroid(t));
  }
  Node node;
  node.lo = lo;
  node.hi = hi;
  node.centre = 0.5 * (lo + hi);
  for (int i = first; i < first + count; ++i) {
    const Triangle& t = triangles_[i];
    for (const Eigen::Vector3d* p : {&t.a_W, &t.b_W, &t.c_W}) node.radius = std::max(node.radius, (*p - node.centre).norm());
  }
  node.first = first;
  node.count = count;
  if (count > kLeafSize) {
    int axis = 0;
    (centroid_hi - centroid_lo).maxCoeff(&axis);
    const int half = count / 2;
    std::nth_element(triangles_.begin() + first, triangles_.begin() + first + half, triangles_.begin() + first + count,
                     [axis](const Triangle& a, const Triangle& b) { return Centroid(a)[axis] < Centroid(b)[axis]; });
    node.left = Build(first, half);
    node.right = Build(first + half, count - half);
  }
  nodes_[index] = node;
  return index;
}

double TriangleTree::SignedDistance(const PlacedBody& body) const {
  double best = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return best;
  const Query q = QueryOf(body);
  const bool capsule = body.shape == BodyShape::kCapsule;
  // A lower bound of the body's signed distance to anything in the node.
  // A capsule: its axis's distance to the node's box or to its sphere's
  // centre less the sphere's radius, less the capsule's radius. A box: the
  // gap of the boxes when it is positive (they are apart), and the largest
  // gap along one of the box's axes to the sphere (a separating axis's gap,
  // a bound of the overlap's depth too: SeparatingAxisGap).
  const auto bound = [&](const Node& n) {
    if (capsule) {
      return std::max(BoxGap(q.lo, q.hi, n.lo, n.hi),
                      PointSegmentDistance(n.centre, body.capsule.a_W, body.capsule.b_W) - n.radius) -
             body.capsule.radius;
    }
    const double along_axes = ((q.X_BW * n.centre).cwiseAbs() - body.box.half_extents).maxCoeff() - n.radius;
    const double gap = BoxGap(q.lo, q.hi, n.lo, n.hi);
    return gap > 0.0 ? std::max(gap, along_axes) : along_axes;
  };
  std::array<std::pair<int, double>, 128> stack;
  int top = 0;
  stack[top++] = {0, bound(nodes_[0])};
  while (top > 0) {
    const auto [index, lower] = stack[--top];
    if (lower >= best) continue;
    const Node& n = nodes_[index];
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const Triangle& t = triangles_[i];
        if (capsule) {
          best = std::min(best, unveil::SignedDistance(body.capsule, t));
        } else {
          const double gap = SeparatingAxisGap(body.box, t);
          if (gap < best) best = std::min(best, gap <= 0.0 ? gap : unveil::SignedDistance(body.box, t));
        }
      }
      continue;
    }
    const double bl = bound(nodes_[n.left]), br = bound(nodes_[n.right]);
    // The nearer child on top, to be walked first.
    if (bl <= br) {
      if (br < best) stack[top++] = {n.right, br};
      if (bl < best) stack[top++] = {n.left, bl};
    } else {
      if (bl < best) stack[top++] = {n.left, bl};
      if (br < best) stack[top++] = {n.right, br};
    }
  }
  return best;
}

}  // namespace unveil
