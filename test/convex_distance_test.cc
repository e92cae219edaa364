#include "lib/robot/convex_distance.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "test/geometry_fixtures.h"

namespace unveil {
namespace {

// Two parallel capsules side by side, two crossing at right angles one
// above the other, two end to end on one line, two overlapping: the gap is
// the axes' distance minus the radii.
TEST(ConvexDistance, CapsuleCapsuleClosedForms) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d X = RandomPose(&rng);  // the same answer in any frame
    const auto capsule = [&](Eigen::Vector3d a, Eigen::Vector3d b, double r) { return Capsule{X * a, X * b, r}; };
    // Parallel, 0.3 apart, overlapping in x.
    EXPECT_NEAR(SignedDistance(capsule({0, 0, 0}, {1, 0, 0}, 0.05), capsule({0.5, 0.3, 0}, {1.5, 0.3, 0}, 0.1)),
                0.3 - 0.15, 1e-12);
    // Crossing at right angles, 0.2 apart along z, the nearest points inside both.
    EXPECT_NEAR(SignedDistance(capsule({-1, 0, 0}, {1, 0, 0}, 0.02), capsule({0.3, -1, 0.2}, {0.3, 1, 0.2}, 0.03)),
                0.2 - 0.05, 1e-12);
    // End to end on one line, 0.4 between the ends.
    EXPECT_NEAR(SignedDistance(capsule({0, 0, 0}, {1, 0, 0}, 0.1), capsule({1.4, 0, 0}, {2, 0, 0}, 0.1)), 0.2, 1e-12);
    // Skew, the nearest point of one at its end: from (1, 0, 0) to the
    // line x = 2 (z = 0.5) is √(1 + 0.25).
    EXPECT_NEAR(SignedDistance(capsule({0, 0, 0}, {1, 0, 0}, 0.1), capsule({2, -1, 0.5}, {2, 1, 0.5}, 0.1)),
                std::sqrt(1.25) - 0.2, 1e-12);
    // Overlapping by 0.05.
    EXPECT_NEAR(SignedDistance(capsule({0, 0, 0}, {1, 0, 0}, 0.1), capsule({0, 0.15, 0}, {1, 0.15, 0}, 0.1)), -0.05,
                1e-12);
    // A point and a degenerate (zero-length) capsule: a sphere.
    EXPECT_NEAR(SignedDistance(capsule({0, 0, 0}, {0, 0, 0}, 0.1), capsule({0, 0.5, 0}, {0, 0.5, 0}, 0.2)), 0.2, 1e-12);
  }
}

// A capsule above a box's face, parallel to it; pointing at a corner; at an
// edge; through the box: against the closed forms.
TEST(ConvexDistance, CapsuleBoxClosedForms) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d X = RandomPose(&rng);
    const Box box{X, Eigen::Vector3d(0.2, 0.1, 0.05)};
    const auto capsule = [&](Eigen::Vector3d a, Eigen::Vector3d b, double r) { return Capsule{X * a, X * b, r}; };
    // Parallel to the top face (z = 0.05), 0.3 above it, over the face.
    EXPECT_NEAR(SignedDistance(capsule({-0.1, 0, 0.35}, {0.1, 0, 0.35}, 0.02), box), 0.3 - 0.02, 1e-9);
    // Along the diagonal, its end 0.1·√3 from the corner (0.2, 0.1, 0.05).
    const Eigen::Vector3d corner(0.2, 0.1, 0.05), out = Eigen::Vector3d(1, 1, 1).normalized();
    EXPECT_NEAR(SignedDistance(capsule(corner + 0.1 * out, corner + 0.5 * out, 0.01), box), 0.1 - 0.01, 1e-9);
    // Parallel to the edge x = 0.2, z = 0.05 (along y), at 45° from both faces.
    EXPECT_NEAR(SignedDistance(capsule({0.3, -0.5, 0.15}, {0.3, 0.5, 0.15}, 0.01), box), 0.1 * std::sqrt(2.0) - 0.01,
                1e-9);
    // Through the box along x, on its centre line: the deepest point is the
    // centre, 0.05 from the nearest faces (z).
    EXPECT_NEAR(SignedDistance(capsule({-1, 0, 0}, {1, 0, 0}, 0.01), box), -0.05 - 0.01, 1e-9);
  }
}

// SignedDistanceToBox: outside a face, off a corner, inside.
TEST(ConvexDistance, PointBoxClosedForms) {
  const Box box{Eigen::Isometry3d(Eigen::Translation3d(1, 2, 3)), Eigen::Vector3d(0.5, 0.25, 0.125)};
  EXPECT_NEAR(SignedDistanceToBox(box, Eigen::Vector3d(1, 2, 4)), 1.0 - 0.125, 1e-15);
  // Off the box by (1, 1, 0) beyond its faces: off the edge x = 1.5, y = 2.25.
  EXPECT_NEAR(SignedDistanceToBox(box, Eigen::Vector3d(2.5, 3.25, 3.125)), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(SignedDistanceToBox(box, Eigen::Vector3d(2.5, 3.25, 4.125)), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(SignedDistanceToBox(box, Eigen::Vector3d(1.1, 2.0, 3.0)), -0.125, 1e-15);
  EXPECT_NEAR(SignedDistanceToBox(box, Eigen::Vector3d(1.45, 2.0, 3.0)), -0.05, 1e-12);
}

// The unit right triangle in the plane z = 0 of a random frame: closest
// points, segments, capsules and boxes whose distances are known.
TEST(ConvexDistance, TriangleClosedForms) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d X = RandomPose(&rng);
    const Triangle tri{X * Eigen::Vector3d(0, 0, 0), X * Eigen::Vector3d(1, 0, 0), X * Eigen::Vector3d(0, 1, 0)};
    const auto closest = [&](Eigen::Vector3d p) { return X.inverse() * ClosestPointOnTriangle(tri, X * p); };
    EXPECT_LT((closest({0.2, 0.2, 0.5}) - Eigen::Vector3d(0.2, 0.2, 0)).norm(), 1e-12);  // the face
    EXPECT_LT((closest({-1, -1, 0.3}) - Eigen::Vector3d(0, 0, 0)).norm(), 1e-12);       // a corner
    EXPECT_LT((closest({1, 1, 0}) - Eigen::Vector3d(0.5, 0.5, 0)).norm(), 1e-12);        // the hypotenuse
    EXPECT_LT((closest({0.5, -0.3, 0.2}) - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);   // an edge
    const auto segment = [&](Eigen::Vector3d a, Eigen::Vector3d b) { return SegmentTriangleDistance(X * a, X * b, tri); };
    EXPECT_NEAR(segment({0.2, 0.2, -1}, {0.2, 0.2, 1}), 0.0, 1e-12);          // through the face
    EXPECT_NEAR(segment({0.2, 0.2, 0.3}, {0.6, 0.1, 0.3}), 0.3, 1e-12);       // parallel, above it
    EXPECT_NEAR(segment({2, -1, 0.4}, {2, 1, 0.4}), std::sqrt(1.16), 1e-12);  // beside the corner (1, 0, 0)
    EXPECT_NEAR(segment({-1, 0.5, 0}, {-0.5, 0.5, 0}), 0.5, 1e-12);           // in its plane
    EXPECT_NEAR(segment({0.6, 0.6, -1}, {0.6, 0.6, 1}), 0.2 / std::sqrt(2.0), 1e-12);  // past the hypotenuse
    EXPECT_NEAR(SignedDistance(Capsule{X * Eigen::Vector3d(0.2, 0.2, 0.3), X * Eigen::Vector3d(0.6, 0.1, 0.3), 0.1}, tri),
                0.2, 1e-12);
    EXPECT_NEAR(SignedDistance(Capsule{X * Eigen::Vector3d(0.2, 0.2, -1), X * Eigen::Vector3d(0.2, 0.2, 1), 0.1}, tri),
                -0.1, 1e-12);
    const auto box = [&](Eigen::Vector3d centre, double yaw, double half) {
      return Box{X * Eigen::Translation3d(centre) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()),
                 Eigen::Vector3d::Constant(half)};
    };
    // Face to face, 0.4 apart.
    EXPECT_NEAR(SeparatingAxisGap(box({0.2, 0.2, 0.5}, 0.0, 0.1), tri), 0.4, 1e-12);
    EXPECT_NEAR(SignedDistance(box({0.2, 0.2, 0.5}, 0.0, 0.1), tri), 0.4, 1e-12);
    // Through the face: 0.05 deep along z (0.35 along x and y).
    EXPECT_NEAR(SignedDistance(box({0.25, 0.25, 0.05}, 0.0, 0.1), tri), -0.05, 1e-12);
    // A box beside and above the corner (0, 0, 0): its corner
    // (-0.4, -0.4, 0.4) is the nearest, 0.4√3 away; the largest of the axes'
    // gaps is 0.4√2 (along (-1, -1, 0)), a lower bound only.
    EXPECT_NEAR(SignedDistance(box({-0.5, -0.5, 0.5}, 0.0, 0.1), tri), 0.4 * std::sqrt(3.0), 1e-9);
    EXPECT_NEAR(SeparatingAxisGap(box({-0.5, -0.5, 0.5}, 0.0, 0.1), tri), 0.4 * std::sqrt(2.0), 1e-12);
  }
}

// Random triangles against the minimum over dense samples of the triangle
// (the closed forms of point-segment and point-box distance): the closest
// point, a capsule's and a box's distance never above it and within the
// sampling's resolution of it; a box that overlaps a sample overlaps the
// triangle; the separating axes' gap is never above the distance.
TEST(ConvexDistance, RandomTrianglesAgainstSampling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-0.3, 0.3), radius(0.01, 0.1);
  constexpr int kGrid = 80;
  int overlapping = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Triangle tri{{uni(rng), uni(rng), uni(rng)}, {uni(rng), uni(rng), uni(rng)}, {uni(rng), uni(rng), uni(rng)}};
    const Eigen::Vector3d p{uni(rng), uni(rng), uni(rng)};
    const Capsule capsule{{uni(rng), uni(rng), uni(rng)}, {uni(rng), uni(rng), uni(rng)}, radius(rng)};
    Box box{RandomPose(&rng), Eigen::Vector3d(radius(rng), radius(rng), radius(rng)) * 2};
    box.X_WB.translation() *= 0.3;
    double to_point = std::numeric_limits<double>::infinity(), to_capsule = to_point, to_box = to_point;
    for (int i = 0; i <= kGrid; ++i) {
      for (int j = 0; i + j <= kGrid; ++j) {
        const double u = static_cast<double>(i) / kGrid, v = static_cast<double>(j) / kGrid;
        const Eigen::Vector3d s = tri.a_W + u * (tri.b_W - tri.a_W) + v * (tri.c_W - tri.a_W);
        to_point = std::min(to_point, (s - p).norm());
        to_capsule = std::min(to_capsule, SignedDistance(s, capsule));
        to_box = std::min(to_box, SignedDistanceToBox(box, s));
      }
    }
    const double step = std::max({(tri.b_W - tri.a_W).norm(), (tri.c_W - tri.a_W).norm()}) / kGrid;
    const double exact_point = (ClosestPointOnTriangle(tri, p) - p).norm();
    EXPECT_LE(exact_point, to_point + 1e-12) << trial;
    EXPECT_GE(exact_point, to_point - step) << trial;
    const double exact_capsule = SignedDistance(capsule, tri);
    EXPECT_LE(exact_capsule, to_capsule + 1e-12) << trial;
    EXPECT_GE(exact_capsule, to_capsule - step) << trial;
    const double exact_box = SignedDistance(box, tri);
    EXPECT_LE(SeparatingAxisGap(box, tri), exact_box + 1e-12) << trial;
    if (to_box > 0.0) {
      // Apart (or touching within the samples' step): the sampled distance.
      EXPECT_LE(exact_box, to_box + 1e-12) << trial;
      EXPECT_GE(exact_box, to_box - step) << trial;
    } else {
      EXPECT_LE(exact_box, 0.0) << trial;
      ++overlapping;
    }
  }
  EXPECT_GT(overlapping, 10);  // the overlap branch ran
}

// Random capsule pairs and capsule-box pairs against the minimum over dense
// samples of the segments (the closed forms of point-segment and point-box
// distance): never below it, and within the sampling's resolution.
TEST(ConvexDistance, RandomPairsAgainstSampling) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-0.5, 0.5), radius(0.01, 0.1);
  constexpr int kSamples = 2000;
  for (int trial = 0; trial < 200; ++trial) {
    const Capsule a{{uni(rng), uni(rng), uni(rng)}, {uni(rng), uni(rng), uni(rng)}, radius(rng)};
    const Capsule b{{uni(rng), uni(rng), uni(rng)}, {uni(rng), uni(rng), uni(rng)}, radius(rng)};
    const Box box{RandomPose(&rng), Eigen::Vector3d(radius(rng), radius(rng), radius(rng)) * 2};
    double capsules = std::numeric_limits<double>::infinity(), with_box = capsules;
    for (int i = 0; i <= kSamples; ++i) {
      const Eigen::Vector3d p = a.a_W + (a.b_W - a.a_W) * (static_cast<double>(i) / kSamples);
      capsules = std::min(capsules, PointSegmentDistance(p, b.a_W, b.b_W) - a.radius - b.radius);
      with_box = std::min(with_box, SignedDistanceToBox(box, p) - a.radius);
    }
    const double step = (a.b_W - a.a_W).norm() / kSamples;
    const double exact_capsules = SignedDistance(a, b), exact_box = SignedDistance(a, box);
    EXPECT_LE(exact_capsules, capsules + 1e-12) << trial;
    EXPECT_GE(exact_capsules, capsules - step) << trial;
    EXPECT_LE(exact_box, with_box + 1e-12) << trial;
    EXPECT_GE(exact_box, with_box - step) << trial;
  }
}

}  // namespace
}  // namespace unveil
