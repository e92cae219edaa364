#include "lib/safety/voxel_map.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "lib/common/check.h"

namespace unveil {
namespace {

VoxelMapParams SmallMap() {
  VoxelMapParams p;
  p.voxel_size = 0.01;
  p.min_W = Eigen::Vector3d(-0.5, -0.5, -0.5);
  p.max_W = Eigen::Vector3d(0.5, 0.5, 0.5);
  return p;
}

// A known cloud: a 20 x 20 cm square of points 1 mm apart, 30 cm in front of
// a camera at the origin looking along z (world = camera frame), a few of
// them the OOI. Exactly the voxels holding points are occupied (400 of
// them), those on the rays in front are free, those behind the square
// unknown; the OOI voxels are marked.
TEST(VoxelMap, MarksTheVoxelsOfAKnownCloud) {
  VoxelMap map(SmallMap());
  std::vector<Eigen::Vector3d> points, ooi;
  std::set<long long> cells;
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) {
      const Eigen::Vector3d p(-0.0995 + 0.001 * i, -0.0995 + 0.001 * j, 0.305);
      (i < 10 && j < 10 ? ooi : points).push_back(p);
    }
  }
  const auto to_points = [](const std::vector<Eigen::Vector3d>& v) {
    Points3 m(3, static_cast<Eigen::Index>(v.size()));
    for (std::size_t k = 0; k < v.size(); ++k) m.col(static_cast<Eigen::Index>(k)) = v[k];
    return m;
  };
  map.Insert(ClassifiedCloud(0.0, Eigen::Isometry3d::Identity(), to_points(ooi), to_points(points)));
  EXPECT_EQ(map.occupied(), 400);
  for (double x = -0.095; x < 0.1; x += 0.01) {
    for (double y = -0.095; y < 0.1; y += 0.01) {
      EXPECT_EQ(map.State({x, y, 0.305}), VoxelState::kOccupied) << x << " " << y;
      EXPECT_EQ(map.Ooi({x, y, 0.305}), x < -0.09 && y < -0.09) << x << " " << y;
      EXPECT_EQ(map.State({x * 0.5, y * 0.5, 0.15}), VoxelState::kFree);  // on the rays, halfway
      EXPECT_EQ(map.State({x, y, 0.35}), VoxelState::kUnknown);          // behind the square
    }
  }
  EXPECT_EQ(map.State({0.3, 0.0, 0.1}), VoxelState::kUnknown);  // off every ray
  std::set<long long> seen;
  map.ForEachOccupied(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.5),
                      [&](const Eigen::Vector3d& c, bool) { EXPECT_NEAR(c.z(), 0.305, 0.0051); seen.insert(std::lround(c.x() * 1000) * 10000 + std::lround(c.y() * 1000)); });
  EXPECT_EQ(seen.size(), 400u);
}

// An occupied voxel seen through again and again (the leaf that hid it
// moved away): its log-odds fall by kMiss a ray until it is free.
TEST(VoxelMap, RaysFreeWhatIsNoLongerThere) {
  VoxelMap map(SmallMap());
  Points3 near(3, 1), far(3, 1), none(3, 0);
  near << 0.0, 0.0, 0.2;
  far << 0.0, 0.0, 0.4;
  map.InsertWorld(Eigen::Vector3d::Zero(), none, near);
  ASSERT_EQ(map.State(near.col(0)), VoxelState::kOccupied);
  int insertions = 0;
  while (map.State(near.col(0)) == VoxelState::kOccupied && insertions < 100) {
    map.InsertWorld(Eigen::Vector3d::Zero(), none, far);
    ++insertions;
  }
  EXPECT_EQ(insertions, VoxelMap::kHit / VoxelMap::kMiss);  // log-odds 3 → 0 by 3 rays
  EXPECT_EQ(map.State(near.col(0)), VoxelState::kFree);
  EXPECT_EQ(map.occupied(), 1);  // the far point
}

// Two points on one line of voxels from a camera at a voxel's centre, 30
// and 40 voxels ahead (and a third in the near one's voxel: one ray per
// end voxel). The far one's ray steps through the 40 voxels up to the
// camera's, freeing all but the near point's; the near one's stops after
// kMergedSteps voxels the other had freed.
TEST(VoxelMap, CountsWhatTheRaysDo) {
  VoxelMap map(SmallMap());
  Points3 points(3, 3), none(3, 0);
  points.col(0) << 0.005, 0.005, 0.405;
  points.col(1) << 0.005, 0.005, 0.305;
  points.col(2) << 0.006, 0.004, 0.306;
  map.InsertWorld(Eigen::Vector3d::Constant(0.005), none, points);
  EXPECT_EQ(map.last_rays().rays, 2);
  EXPECT_EQ(map.last_rays().steps, 40 + VoxelMap::kMergedSteps);
  EXPECT_EQ(map.last_rays().freed, 39);
  EXPECT_EQ(map.last_rays().outside, 0);
  map.InsertWorld(Eigen::Vector3d::Constant(0.005), none, points.leftCols(1));
  EXPECT_EQ(map.last_rays().rays, 1);
  EXPECT_EQ(map.last_rays().steps, 40);
  EXPECT_EQ(map.last_rays().freed, 40);  // the near point's voxel too, now that nothing hits it
}

// Points outside the grid's box are left out with their rays, and so is a
// point beyond max_range whose ray's end (cut there) lies outside it; one
// whose cut end lies inside frees up to there and hits nothing.
TEST(VoxelMap, LeavesOutWhatLiesBeyondTheBox) {
  const Eigen::Vector3d origin = Eigen::Vector3d::Constant(0.005);
  Points3 far(3, 1), none(3, 0);
  far << 0.005, 0.005, 0.6;  // 0.595 m away, inside the box (0.5 m each way)
  VoxelMapParams params = SmallMap();
  params.max_range = 0.3;
  VoxelMap cut(params);
  cut.InsertWorld(origin, none, far);  // its ray cut at 0.3 m, inside
  EXPECT_EQ(cut.last_rays().rays, 1);
  EXPECT_EQ(cut.last_rays().outside, 0);
  EXPECT_EQ(cut.occupied(), 0);
  EXPECT_EQ(cut.State({0.005, 0.005, 0.25}), VoxelState::kFree);
  EXPECT_EQ(cut.State({0.005, 0.005, 0.35}), VoxelState::kUnknown);

  Points3 beyond(3, 1);
  beyond << 0.9, 0.005, 0.005;  // outside the box
  params.max_range = 0.8;
  VoxelMap cut_outside(params);
  cut_outside.InsertWorld(origin, none, beyond);  // its ray cut at 0.8 m, outside
  VoxelMap in_range(SmallMap());                  // 2 m: in range, outside
  in_range.InsertWorld(origin, none, beyond);
  for (const VoxelMap* map : {&cut_outside, &in_range}) {
    EXPECT_EQ(map->last_rays().rays, 0);
    EXPECT_EQ(map->last_rays().outside, 1);
    EXPECT_EQ(map->observed(), 0);
    EXPECT_EQ(map->State({0.2, 0.005, 0.005}), VoxelState::kUnknown);  // on the left-out ray
  }
}

// With rays_beyond_box a point outside the box casts its ray from where
// the segment enters the box: it frees the voxels up to the camera and
// hits nothing; two points whose rays enter through one voxel cast one
// ray; a camera outside the box frees what the segment crosses inside it;
// a segment that misses the box is left out.
TEST(VoxelMap, CastsTheRaysBeyondTheBoxWhenAsked) {
  VoxelMapParams params = SmallMap();
  params.rays_beyond_box = true;
  const Eigen::Vector3d origin = Eigen::Vector3d::Constant(0.005);
  Points3 beyond(3, 2), none(3, 0);
  beyond.col(0) << 0.9, 0.005, 0.005;
  beyond.col(1) << 0.9, 0.006, 0.004;  // through the same voxel of the box's face
  VoxelMap map(params);
  map.InsertWorld(origin, none, beyond);
  EXPECT_EQ(map.last_rays().rays, 1);
  EXPECT_EQ(map.last_rays().outside, 0);
  EXPECT_EQ(map.last_rays().steps, 50);  // the voxels x = 0.495 .. 0.005
  EXPECT_EQ(map.last_rays().freed, 50);
  EXPECT_EQ(map.occupied(), 0);
  for (const double x : {0.005, 0.2, 0.495}) EXPECT_EQ(map.State({x, 0.005, 0.005}), VoxelState::kFree) << x;
  EXPECT_EQ(map.State({0.005, 0.2, 0.005}), VoxelState::kUnknown);  // off the ray

  // Again: the start voxel's mark is cleared after each insertion.
  map.InsertWorld(origin, none, beyond);
  EXPECT_EQ(map.last_rays().rays, 1);

  // A camera outside the box, the segment across it; then one beside it.
  VoxelMap across(params);
  Points3 far_side(3, 1);
  far_side << -0.9, 0.005, 0.005;
  across.InsertWorld(Eigen::Vector3d(0.9, 0.005, 0.005), none, far_side);
  EXPECT_EQ(across.last_rays().rays, 1);
  EXPECT_EQ(across.last_rays().steps, 100);
  for (const double x : {-0.495, 0.0, 0.495}) EXPECT_EQ(across.State({x, 0.005, 0.005}), VoxelState::kFree) << x;
  Points3 beside(3, 1);
  beside << 0.9, -0.9, 0.005;
  across.InsertWorld(Eigen::Vector3d(0.9, 0.9, 0.005), none, beside);  // along the box, outside it
  EXPECT_EQ(across.last_rays().rays, 0);
  EXPECT_EQ(across.last_rays().outside, 1);
  const long long observed = across.observed();
  across.InsertWorld(Eigen::Vector3d::Constant(std::nan("")), none, beyond);  // a camera at NaN
  EXPECT_EQ(across.last_rays().rays, 0);
  EXPECT_EQ(across.last_rays().outside, 2);
  EXPECT_EQ(across.observed(), observed);
}

// Traverse visits exactly the voxels a segment passes through (dense
// samples of random segments), in order along it.
TEST(VoxelMap, TraverseVisitsTheCellsOfASegment) {
  const VoxelMap map(SmallMap());
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> uni(-0.45, 0.45);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(uni(rng), uni(rng), uni(rng)), b(uni(rng), uni(rng), uni(rng));
    std::vector<long long> walked;
    map.Traverse(a, b, [&](long long i, VoxelState) {
      walked.push_back(i);
      return true;
    });
    std::vector<long long> sampled;
    for (int k = 0; k <= 20000; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (k / 20000.0);
      const Eigen::Vector3i c = ((p - map.params().min_W) / map.params().voxel_size).array().floor().cast<int>();
      const long long i = map.Index(c);
      if (sampled.empty() || sampled.back() != i) sampled.push_back(i);
    }
    // Sampling can miss a corner a segment only grazes: the walk holds every sampled cell, in order.
    std::size_t at = 0;
    for (const long long i : walked) {
      if (at < sampled.size() && sampled[at] == i) ++at;
    }
    EXPECT_EQ(at, sampled.size()) << trial;
    EXPECT_LE(walked.size(), sampled.size() + 3) << trial;
  }
}

// The unseen voxels (neither observed nor swept), against a brute force
// over the whole grid: the count after a cloud and a sweep that overlap, and
// the nearest to random spheres (distance |c − p| − r, the blocks' bound the
// distance to their centre less their half diagonal).
TEST(VoxelMap, NearestUnseenIsTheBruteForcesNearest) {
  VoxelMapParams params = SmallMap();
  params.max_W = Eigen::Vector3d(0.5, 0.37, 0.23);  // partial blocks at the far faces
  VoxelMap map(params);
  const long long all = map.unseen();
  EXPECT_EQ(all, 100LL * 87 * 73);
  Points3 points(3, 50), none(3, 0);
  for (int k = 0; k < 50; ++k) points.col(k) = Eigen::Vector3d(-0.1 + 0.004 * k, 0.05, 0.2);
  map.InsertWorld(Eigen::Vector3d(0, 0, -0.2), none, points);
  const Eigen::Vector3d centre(0.0, 0.0, 0.0);
  const double radius = 0.12;
  const long long swept = map.Sweep(Eigen::Vector3d::Constant(-radius), Eigen::Vector3d::Constant(radius),
                                    [&](const Eigen::Vector3d& c) { return (c - centre).norm() <= radius; });
  EXPECT_GT(swept, 6000);
  EXPECT_EQ(map.Sweep(Eigen::Vector3d::Constant(-radius), Eigen::Vector3d::Constant(radius),
                      [&](const Eigen::Vector3d&) { return true; }) > 0,
            true);  // the box's corners were left
  map.InsertWorld(Eigen::Vector3d(0, 0, -0.2), none, points);  // observes swept voxels again: counted once
  long long brute = 0;
  std::vector<long long> unseen;
  for (long long i = 0; i < 100LL * 87 * 73; ++i) {
    const Eigen::Vector3d c = map.Center(i);
    if (map.State(c) == VoxelState::kUnknown && !map.Swept(c)) {
      ++brute;
      unseen.push_back(i);
    }
  }
  EXPECT_EQ(map.unseen(), brute);
  EXPECT_LT(brute, all - swept);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-0.3, 0.3);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d p(uni(rng), uni(rng), uni(rng));
    const double r = 0.03;
    const Eigen::Vector3d lo = p - Eigen::Vector3d::Constant(0.15), hi = p + Eigen::Vector3d::Constant(0.15);
    const auto distance = [&](const Eigen::Vector3d& c) { return (c - p).norm() - r; };
    const VoxelMap::NearestVoxel found = map.NearestUnseen(
        lo, hi, 0.1,
        [&](const Eigen::Vector3d& c0, const Eigen::Vector3d& c1) {
          return distance(0.5 * (c0 + c1)) - 0.5 * (c1 - c0).norm();
        },
        distance);
    double best = 0.1;
    for (const long long i : unseen) {
      const Eigen::Vector3d c = map.Center(i);
      if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) best = std::min(best, distance(c));
    }
    EXPECT_EQ(found.distance, best) << trial;
    EXPECT_EQ(found.index >= 0, best < 0.1) << trial;
    if (found.index >= 0) {
      EXPECT_EQ(distance(map.Center(found.index)), best);
    }
  }
}

TEST(VoxelMap, RefusesBadParams) {
  VoxelMapParams p;
  p.voxel_size = 0.0;
  EXPECT_THROW(VoxelMap{p}, InputError);
  p = VoxelMapParams();
  p.max_W.x() = p.min_W.x();
  EXPECT_THROW(VoxelMap{p}, InputError);
}

}  // namespace
}  // namespace unveil
