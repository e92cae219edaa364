#include "lib/controller/occlusion_field_fast.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "lib/perception/labelled_cloud.h"
#include "lib/perception/pcd_file.h"

namespace unveil {
namespace {

// Fast and reference agree bit for bit: the twist, every count, min r̂ and
// each pivot's ‖ω_i‖.
void ExpectSame(const OcclusionFieldParams& params, const Points3& ooi, const Points3& obstacles,
                OcclusionFieldWorkspace* ws, const std::string& what) {
  const OcclusionFieldResult a = ComputeOcclusionField(params, ooi, obstacles);
  const OcclusionFieldResult b = ComputeOcclusionFieldFast(params, ooi, obstacles, ws);
  EXPECT_EQ(a.v_c2, b.v_c2) << what << "\nreference " << a.v_c2.transpose() << "\nfast      " << b.v_c2.transpose();
  EXPECT_EQ(a.n, b.n) << what;
  EXPECT_EQ(a.m, b.m) << what;
  EXPECT_EQ(a.skipped_ooi, b.skipped_ooi) << what;
  EXPECT_EQ(a.skipped_obstacle, b.skipped_obstacle) << what;
  EXPECT_EQ(a.active_pairs, b.active_pairs) << what;
  EXPECT_EQ(a.inside_pairs, b.inside_pairs) << what;
  EXPECT_EQ(a.min_r_hat, b.min_r_hat) << what;
  EXPECT_EQ(a.omega_norm, b.omega_norm) << what;
}

OcclusionFieldParams Experiment() {
  OcclusionFieldParams p;
  p.d_c = 1e-3;
  p.d_0 = 0.01;
  p.k = 0.05;
  return p;
}

// Many seeded random clouds: OOI points at 0.3-1 m, obstacle points scattered
// around the rays (so that many pairs act, some inside the spheres) and far
// from them; both parameter sets of the paper.
TEST(OcclusionFieldFast, EqualsTheReferenceOnRandomClouds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), depth(0.3, 1.0), along(-0.2, 1.3);
  OcclusionFieldWorkspace ws;
  int active = 0, inside = 0;
  for (int trial = 0; trial < 60; ++trial) {
    OcclusionFieldParams params = trial % 2 ? Experiment() : OcclusionFieldParams();
    const double R = params.d_c + params.d_0;
    const int n = 1 + trial % 7, m = 50 + 37 * (trial % 5);
    Points3 ooi(3, n), obstacles(3, m);
    for (int i = 0; i < n; ++i) ooi.col(i) = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), depth(rng));
    for (int j = 0; j < m; ++j) {
      if (j % 3 == 0) {
        obstacles.col(j) = Eigen::Vector3d(u(rng), u(rng), 2.0 * depth(rng));  // anywhere
      } else {  // near a ray: a point along it, moved by up to 1.5 R
        const Eigen::Vector3d p_i = ooi.col(j % n);
        obstacles.col(j) = along(rng) * p_i + 1.5 * R * Eigen::Vector3d(u(rng), u(rng), u(rng));
      }
    }
    const OcclusionFieldResult r = ComputeOcclusionField(params, ooi, obstacles);
    active += r.active_pairs;
    inside += r.inside_pairs;
    ExpectSame(params, ooi, obstacles, &ws, "trial " + std::to_string(trial));
  }
  std::printf("random clouds: %d active pairs, %d inside a sphere\n", active, inside);
  EXPECT_GT(active, 1000);  // the cases are not all trivial
  EXPECT_GT(inside, 10);
}

// The degenerate cases of the reference's rules: an obstacle behind the
// camera, beyond the pivot, exactly on a ray, inside its sphere, at the
// pivot (lever floor); non-finite points and an OOI point at the camera
// centre (skipped); points far beyond the grid's range; no obstacle near any
// ray (min r̂ from the slow path); no OOI point.
TEST(OcclusionFieldFast, EqualsTheReferenceInTheDegenerateCases) {
  const OcclusionFieldParams params = Experiment();
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  OcclusionFieldWorkspace ws;
  const Eigen::Vector3d p_i(0.02, -0.01, 0.5);
  Points3 ooi(3, 4);
  ooi << p_i, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(nan, 0, 1), Eigen::Vector3d(0.1, 0.1, 0.8);
  Points3 obstacles(3, 10);
  obstacles << -0.3 * p_i,                                   // behind the camera
      1.2 * p_i,                                             // beyond the pivot
      0.5 * p_i,                                             // on the ray: no normal
      0.6 * p_i + Eigen::Vector3d(0.0005, 0, 0),             // inside the d_c sphere
      0.999999 * p_i + Eigen::Vector3d(0, 0.002, 0),         // at the pivot: lever floor
      Eigen::Vector3d(inf, 0, 1), Eigen::Vector3d(0, nan, 1),  // skipped
      Eigen::Vector3d(1e30, 0, 1), Eigen::Vector3d(0, -1e300, 0),  // beyond the grid's keys
      0.3 * p_i + Eigen::Vector3d(0, 0.004, 0);              // an ordinary active pair
  ExpectSame(params, ooi, obstacles, &ws, "degenerate");
  // Only points far from every ray: min r̂ ≥ d_0, by the slow path.
  Points3 far(3, 3);
  far << Eigen::Vector3d(0.3, 0, 0.5), Eigen::Vector3d(-0.2, 0.2, 0.9), Eigen::Vector3d(0, 0.5, 0.2);
  const OcclusionFieldResult r = ComputeOcclusionFieldFast(params, ooi, far, &ws);
  EXPECT_GE(r.min_r_hat, params.d_0);
  EXPECT_TRUE(std::isfinite(r.min_r_hat));
  ExpectSame(params, ooi, far, &ws, "far");
  // One ray. min r̂ found among the near points (within 4R of the ray's
  // box: 2.5R from it), with one more point 0.3 m off; then only beyond
  // (6R): from the whole cloud.
  const double R = params.d_c + params.d_0;
  const Eigen::Vector3d side = p_i.cross(Eigen::Vector3d::UnitX()).normalized();
  for (const double distance : {2.5 * R, 6.0 * R}) {
    Points3 one(3, 2);
    one << 0.5 * p_i + distance * side, Eigen::Vector3d(0.3, 0.3, 0.5);
    const Points3 ray = p_i;
    const OcclusionFieldResult near = ComputeOcclusionFieldFast(params, ray, one, &ws);
    EXPECT_NEAR(near.min_r_hat, distance - params.d_c, 1e-12);
    ExpectSame(params, ray, one, &ws, "one point at " + std::to_string(distance / R) + " R");
  }
  ExpectSame(params, Points3(3, 0), far, &ws, "no OOI point");
  ExpectSame(params, ooi, Points3(3, 0), &ws, "no obstacle");
  // An absurdly far OOI point: its ray takes every point (the reference's loop).
  Points3 distant(3, 1);
  distant << Eigen::Vector3d(0, 0, 1e12);
  ExpectSame(params, distant, obstacles, &ws, "distant pivot");
}

// Fuzzing (fuzz_lcm_log, under UBSan) found an OOI point so far beyond the
// obstacles' grid that its cell coordinate (2·10^32) was cast to an integer:
// undefined. (With no obstacle near a ray, min r̂ is searched in a grid of
// the whole cloud, which the far ray crosses.) Cell coordinates are clamped
// as doubles first.
TEST(OcclusionFieldFast, FuzzFindingOoiPointFarBeyondTheGrid) {
  const OcclusionFieldParams params = Experiment();
  OcclusionFieldWorkspace ws;
  Points3 obstacles(3, 3);  // far from every ray
  obstacles << Eigen::Vector3d(0.3, 0.2, 0.5), Eigen::Vector3d(-0.2, 0.3, 0.6), Eigen::Vector3d(0.25, -0.3, 0.4);
  for (const double far : {1e30, -3e32, 1e300}) {
    for (int axis = 0; axis < 3; ++axis) {
      Points3 ooi(3, 2);
      ooi << Eigen::Vector3d(0.0, 0.0, 0.4), Eigen::Vector3d(0.01, 0.0, 0.5);
      ooi(axis, 1) = far;
      ExpectSame(params, ooi, obstacles, &ws, "OOI point at " + std::to_string(far) + " on axis " + std::to_string(axis));
    }
  }
}

// No obstacle point within d_0 of any ray: min r̂ comes from the search
// beyond the capsules (blocks nearest first, pruned by the best so far),
// over clouds spread on both sides of the camera, near and far.
TEST(OcclusionFieldFast, MinRHatBeyondTheCapsulesEqualsTheReference) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const OcclusionFieldParams params = Experiment();
  const double R = params.d_c + params.d_0;
  OcclusionFieldWorkspace ws;
  int searched = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 5, m = 200 + 50 * (trial % 7);
    const double spread = trial % 2 ? 0.5 : 3.0;
    Points3 ooi(3, n), obstacles(3, m);
    for (int i = 0; i < n; ++i) ooi.col(i) = Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 0.5 + 0.4 * u(rng));
    int kept = 0;
    while (kept < m) {  // keep only points farther than R from every ray segment
      const Eigen::Vector3d p = spread * Eigen::Vector3d(u(rng), u(rng), u(rng));
      bool near = false;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = ooi.col(i);
        const double t = std::clamp(p.dot(d) / d.squaredNorm(), 0.0, 1.0);
        near = near || (p - t * d).norm() <= 1.01 * R;
      }
      if (!near) obstacles.col(kept++) = p;
    }
    const OcclusionFieldResult r = ComputeOcclusionField(params, ooi, obstacles);
    EXPECT_EQ(r.active_pairs, 0);
    searched += std::isfinite(r.min_r_hat) ? 1 : 0;
    ExpectSame(params, ooi, obstacles, &ws, "far trial " + std::to_string(trial));
  }
  EXPECT_GT(searched, 30);  // most trials have an along-ray pair to find
}

// A cloud large enough (m ≥ 2^16) for the fast path to share its work with a
// helper thread: both threads, and one, equal the reference; first with
// pairs that act, then with every point beyond d_0 (the search for min r̂ on
// both threads).
TEST(OcclusionFieldFast, EqualsTheReferenceOnALargeCloudOnBothThreads) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0), depth(0.3, 1.0), along(-0.2, 1.3);
  const OcclusionFieldParams two = Experiment();
  OcclusionFieldParams one = two;
  one.threads = 1;
  const double R = two.d_c + two.d_0;
  const int n = 40, m = 70000;
  Points3 ooi(3, n), obstacles(3, m);
  for (int i = 0; i < n; ++i) ooi.col(i) = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), depth(rng));
  for (int j = 0; j < m; ++j) {
    obstacles.col(j) = j % 50 == 0 ? Eigen::Vector3d(along(rng) * ooi.col(j % n) + 1.5 * R * Eigen::Vector3d(u(rng), u(rng), u(rng)))
                                   : Eigen::Vector3d(u(rng), u(rng), 2.0 * depth(rng));
  }
  obstacles.col(5) = Eigen::Vector3d(std::nan(""), 0, 1);  // skipped, in the first half
  obstacles.col(m - 5) = Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 1);  // and in the second
  OcclusionFieldWorkspace ws;
  EXPECT_GT(ComputeOcclusionField(two, ooi, obstacles).active_pairs, 100);
  ExpectSame(two, ooi, obstacles, &ws, "large, two threads");
  ExpectSame(one, ooi, obstacles, &ws, "large, one thread");
  // Every obstacle point pushed beyond R of every ray: min r̂ by the search.
  Points3 far(3, m);
  int kept = 0;
  while (kept < m) {
    const Eigen::Vector3d p(u(rng), u(rng), 1.0 + u(rng));
    bool near = false;
    for (int i = 0; i < n && !near; ++i) {
      const Eigen::Vector3d d = ooi.col(i);
      const double t = std::clamp(p.dot(d) / d.squaredNorm(), 0.0, 1.0);
      near = (p - t * d).norm() <= 1.01 * R;
    }
    if (!near) far.col(kept++) = p;
  }
  const OcclusionFieldResult r = ComputeOcclusionField(two, ooi, far);
  EXPECT_EQ(r.active_pairs, 0);
  EXPECT_TRUE(std::isfinite(r.min_r_hat));
  ExpectSame(two, ooi, far, &ws, "large and far, two threads");
  ExpectSame(one, ooi, far, &ws, "large and far, one thread");
}

// The shipped clouds of data/samples (a tube behind a leaf, rendered by the
// simulator at 256x144): the real distribution of OOI and obstacle points.
TEST(OcclusionFieldFast, EqualsTheReferenceOnRenderedClouds) {
  OcclusionFieldWorkspace ws;
  for (const char* name : {"vine_000", "vine_001", "vine_002"}) {
    const LabelledCloudPtr cloud = LoadLabelledPcd(std::string(UNVEIL_DATA_DIR "/samples/pcd/") + name + ".pcd");
    const ClassifiedPoints points = SplitByLabel(*cloud);
    const OcclusionFieldResult r = ComputeOcclusionField(Experiment(), points.ooi_C, points.obstacle_C);
    std::printf("%s: n %d, m %d, active pairs %d\n", name, r.n, r.m, r.active_pairs);
    EXPECT_GT(r.active_pairs, 0);
    ExpectSame(Experiment(), points.ooi_C, points.obstacle_C, &ws, name);
  }
}

}  // namespace
}  // namespace unveil
