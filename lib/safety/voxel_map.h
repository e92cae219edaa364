#pragma once
/// @file
/// The robot's own obstacle map: a dense world-frame voxel grid over the
/// arm's workspace, built from the classified clouds the servo receives
/// (not from a simulator's ground truth). Each voxel holds OctoMap's
/// clamped log-odds of occupancy (a hit +kHit, a ray passing through
/// −kMiss), whether it was ever observed, and whether an OOI point fell in
/// it. A cloud's points occupy their voxels; a ray is cast (3-D DDA,
/// Amanatides and Woo) from each distinct end voxel back toward the camera
/// and frees the voxels it crosses, once per cloud (as OctoMap updates a
/// scan), except those hit in the same cloud. A ray stops after
/// kMergedSteps successive voxels that another ray of the cloud has freed
/// (voxblox's "max consecutive ray collisions"): from there on toward the
/// camera their paths are the same to within a voxel (the rays meet at the
/// camera), so that the near part, which all rays share, is walked once.
/// (Stopping at the first such voxel left 41 % of a test's voxels on the
/// rays unfreed, after 2 voxels 19 %, after 3 7 %, after 4 none.)
///
/// The box bounds what is mapped. By default a point outside it is left
/// out with its ray, and so is a point beyond max_range whose ray, cut
/// there, ends outside it. With rays_beyond_box those rays are cast from
/// where they enter the box, one per voxel they start from, and hit
/// nothing: in unveil-bench's view of the vine they free 2.8x the voxels
/// in twice the time. nbv's map can take them (nbv_map_beyond_box); the
/// safety filter's does not: with them it let unveil+ strike a rigid part
/// in 3 of 20 held-out vine-dense scenes, against none (docs/collisions.md).
///
/// Dense rather than an octree: the workspace of a UR5e at 1 cm is 5·10^6
/// voxels (17 MB), and a voxel is one array access; unveil-bench compares
/// it with OctoMap (safety/map_update_256x144). A voxel's three bytes lie
/// together. (Stored in bricks of 8 x 8 x 8 voxels, or with a ray's reads
/// in bit planes that fit the L2 cache, the update was no faster: it is
/// bound by the walk's steps, about half their arithmetic and half the
/// map's reads; docs/collisions.md.)
///
/// Apart from what the clouds show, a voxel can be marked swept: the arm's
/// own bodies have filled it, so it held nothing there (the safety filter's
/// `unseen` policy, lib/safety/safety_filter.h). A voxel neither observed
/// nor swept is unseen; each block counts its unseen voxels, so that the
/// nearest unseen voxel to a body is found from a few blocks.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lib/loop/sensor.h"

namespace unveil {

struct VoxelMapParams {
  double voxel_size{0.01};  ///< m
  /// The grid's box in the world: a UR5e's reach (0.85 m) and some around
  /// its base at the origin.
  Eigen::Vector3d min_W{-1.0, -1.0, -0.2};
  Eigen::Vector3d max_W{1.0, 1.0, 1.2};
  double max_range{2.0};  ///< m: farther points are not inserted, their rays cut there
  /// Rays that end beyond the box (a point outside it, or a ray cut at
  /// max_range outside it) are cast from where they enter it, instead of
  /// left out (see the file's comment).
  bool rays_beyond_box{false};
  /// Throws InputError naming the field.
  void Validate() const;
};

enum class VoxelState : std::uint8_t { kUnknown, kFree, kOccupied };

class VoxelMap {
 public:
  static constexpr int kHit = 3;      ///< log-odds units (0.28 each: OctoMap's 0.85 hit)
  static constexpr int kMiss = 1;     ///< (OctoMap's 0.4 miss)
  static constexpr int kMin = -8, kMax = 12;  ///< the clamp
  static constexpr int kBlockBits = 3;
  static constexpr int kBlock = 1 << kBlockBits;  ///< voxels per side of the blocks that count occupied and unseen voxels
  static constexpr int kMergedSteps = 4;  ///< a ray stops after this many voxels freed by others

  explicit VoxelMap(const VoxelMapParams& params = {});

  /// Forgets everything: every voxel unknown again.
  void Clear();
  /// Inserts a cloud (its points in the camera frame, X_WC its pose).
  void Insert(const ClassifiedCloud& cloud);
  /// The same for world-frame points seen from `origin_W`.
  void InsertWorld(const Eigen::Vector3d& origin_W, const Points3& ooi_W, const Points3& obstacle_W);

  VoxelState State(const Eigen::Vector3d& p_W) const;
  /// An OOI point fell in the voxel (and it is occupied).
  bool Ooi(const Eigen::Vector3d& p_W) const;
  bool Inside(const Eigen::Vector3d& p_W) const;

  /// Calls f(centre_W, ooi) for each occupied voxel whose centre lies in
  /// the box [lo, hi], skipping blocks without any.
  template <typename F>
  void ForEachOccupied(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W, F&& f) const;
  /// Calls f(centre_W) for each unknown voxel whose centre lies in [lo, hi].
  template <typename F>
  void ForEachUnknown(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W, F&& f) const;

  /// Marks swept each voxel, neither observed nor swept yet, whose centre
  /// lies in the box [lo, hi] and satisfies inside(centre_W); returns how
  /// many it marked.
  template <typename F>
  long long Sweep(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W, F&& inside);
  bool Swept(const Eigen::Vector3d& p_W) const;
  /// The unseen voxel nearest by distance(centre_W) among those whose
  /// centre lies in [lo, hi] and nearer than `limit`: its index and
  /// distance, or {-1, limit}. Blocks are visited in the order of
  /// bound(lo_W, hi_W), a lower bound of distance() over a block's voxel
  /// centres (the box they span), and those whose bound is not below the
  /// best found are skipped.
  struct NearestVoxel {
    long long index{-1};
    double distance{std::numeric_limits<double>::infinity()};
  };
  template <typename Bound, typename Distance>
  NearestVoxel NearestUnseen(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W, double limit, Bound&& bound,
                             Distance&& distance) const;
  long long unseen() const { return unseen_; }

  /// Walks the voxels a segment crosses, in order, calling f(index, state)
  /// until it returns false or the segment leaves the grid (nbv's rays).
  template <typename F>
  void Traverse(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, F&& f) const;

  long long occupied() const { return occupied_; }
  long long observed() const { return observed_; }
  /// What the last insertion's rays did: how many were cast, the voxels
  /// they stepped through, those they freed first in this insertion (the
  /// rest: voxels another ray had freed, or this insertion's hits), and
  /// the points left out: outside the grid's box, or beyond max_range with
  /// the ray's end outside it (no ray is cast for them; with
  /// rays_beyond_box, those whose ray misses the box).
  struct RayWork {
    long long rays{0}, steps{0}, freed{0}, outside{0};
  };
  const RayWork& last_rays() const { return last_rays_; }
  const VoxelMapParams& params() const { return params_; }
  Eigen::Vector3d Center(long long index) const;
  /// The same for a cell's grid coordinates (no division).
  Eigen::Vector3d CellCenter(const Eigen::Vector3i& cell) const {
    return params_.min_W + params_.voxel_size * (cell.cast<double>() + Eigen::Vector3d::Constant(0.5));
  }
  long long Index(const Eigen::Vector3i& cell) const {
    return (static_cast<long long>(cell.z()) * dims_.y() + cell.y()) * dims_.x() + cell.x();
  }
  long long BlockOf(long long index) const {
    const long long x = index % dims_.x(), yz = index / dims_.x();
    const long long y = yz % dims_.y(), z = yz / dims_.y();
    return ((z >> kBlockBits) * blocks_.y() + (y >> kBlockBits)) * blocks_.x() + (x >> kBlockBits);
  }
  VoxelState StateAt(long long index) const;
  /// An OOI point fell in voxel `index` (and it is occupied).
  bool OoiAt(long long index) const {
    const Voxel& v = voxels_[static_cast<std::size_t>(index)];
    return v.log_odds > 0 && (v.flags & kOoiFlag) != 0;
  }

 private:
  // kRayFlag: a ray that hits nothing starts here in this insertion (cleared at its end).
  static constexpr std::uint8_t kObservedFlag = 1, kOoiFlag = 2, kSweptFlag = 4, kRayFlag = 8;
  struct Voxel {
    std::int8_t log_odds;
    std::uint8_t flags;  // kObservedFlag, kOoiFlag, kSweptFlag, kRayFlag
    std::uint8_t stamp;  // the insertion that last hit (or, top bit set, crossed) the voxel, mod 128
  };

  Eigen::Vector3i Cell(const Eigen::Vector3d& p_W) const;
  // floor(g) clamped to [-1, n] before the cast: a far or non-finite
  // coordinate is outside, not an integer overflow.
  static int GridCoord(double g, int n) {
    const double f = std::floor(g);
    return f >= -1.0 ? (f <= n ? static_cast<int>(f) : n) : -1;
  }
  bool InGrid(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  }
  void Update(long long index, int delta);
  // A ray to be cast toward the camera: from voxel `index` (-1: not
  // flagged), at grid coordinates g (the first point's, or where the ray
  // enters the box or is cut at max_range); hit: a point lies there.
  struct RayEnd {
    long long index;
    Eigen::Vector3d g;
    bool hit;
  };
  // Adds the ray origin→end (grid coordinates) that hits nothing: end in
  // the box, or with rays_beyond_box from where the segment enters it
  // (once per start voxel); false when no ray is cast for it.
  bool CastsFreeRay(const Eigen::Vector3d& origin_g, const Eigen::Vector3d& end_g, std::vector<RayEnd>* ends);
  // Visits the cells of the segment a→b (grid coordinates), the first one
  // excluded when `skip_first`; f(index) returns false to stop.
  template <typename F>
  void Walk(const Eigen::Vector3d& a_g, const Eigen::Vector3d& b_g, bool skip_first, F&& f) const;

  VoxelMapParams params_;
  Eigen::Vector3i dims_, blocks_;
  std::vector<Voxel> voxels_;
  std::vector<std::uint16_t> block_occupied_;
  std::vector<std::uint16_t> block_unseen_;
  std::uint8_t insertion_{0};
  long long occupied_{0}, observed_{0}, unseen_{0};
  RayWork last_rays_;
};

// --- templates -------------------------------------------------------------

template <typename F>
void VoxelMap::ForEachOccupied(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W, F&& f) const {
  const Eigen::Vector3i lo = Cell(lo_W).cwiseMax(0), hi = Cell(hi_W).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  if ((hi.array() < lo.array()).any()) return;
  const Eigen::Vector3i blo = lo / kBlock, bhi = hi / kBlock;
  for (int bz = blo.z(); bz <= bhi.z(); ++bz) {
    for (int by = blo.y(); by <= bhi.y(); ++by) {
      for (int bx = blo.x(); bx <= bhi.x(); ++bx) {
        if (block_occupied_[static_cast<std::size_t>((static_cast<long long>(bz) * blocks_.y() + by) * blocks_.x() + bx)] == 0) continue;
        const Eigen::Vector3i c0 = (Eigen::Vector3i(bx, by, bz) * kBlock).cwiseMax(lo);
        const Eigen::Vector3i c1 = (Eigen::Vector3i(bx, by, bz) * kBlock + Eigen::Vector3i::Constant(kBlock - 1)).cwiseMin(hi);
        for (int z = c0.z(); z <= c1.z(); ++z) {
          for (int y = c0.y(); y <= c1.y(); ++y) {
            for (int x = c0.x(); x <= c1.x(); ++x) {
              const long long i = Index({x, y, z});
              const Voxel& v = voxels_[static_cast<std::size_t>(i)];
              if (v.log_odds > 0) f(CellCenter({x, y, z}), (v.flags & kOoiFlag) != 0);
            }
          }
        }
      }
    }
  }
}

template <typename F>
void VoxelMap::ForEachUnknown(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W, F&& f) const {
  const Eigen::Vector3i lo = Cell(lo_W).cwiseMax(0), hi = Cell(hi_W).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const long long i = Index({x, y, z});
        if ((voxels_[static_cast<std::size_t>(i)].flags & kObservedFlag) == 0) f(CellCenter({x, y, z}));
      }
    }
  }
}

template <typename F>
long long VoxelMap::Sweep(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W, F&& inside) {
  const Eigen::Vector3i lo = Cell(lo_W).cwiseMax(0), hi = Cell(hi_W).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  long long marked = 0;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const long long i = Index({x, y, z});
        Voxel& v = voxels_[static_cast<std::size_t>(i)];
        if ((v.flags & (kObservedFlag | kSweptFlag)) != 0 || !inside(CellCenter({x, y, z}))) continue;
        v.flags |= kSweptFlag;
        --block_unseen_[static_cast<std::size_t>(BlockOf(i))];
        --unseen_;
        ++marked;
      }
    }
  }
  return marked;
}

template <typename Bound, typename Distance>
VoxelMap::NearestVoxel VoxelMap::NearestUnseen(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W, double limit,
                                               Bound&& bound, Distance&& distance) const {
  NearestVoxel best{-1, limit};
  const Eigen::Vector3i lo = Cell(lo_W).cwiseMax(0), hi = Cell(hi_W).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  if ((hi.array() < lo.array()).any()) return best;
  // Branch and bound: the blocks with unseen voxels, nearest bound first,
  // each split into octants (4, 2, then single voxels) visited the same way.
  struct Cube {
    double bound;
    Eigen::Vector3i c0, c1;  // its cells, clipped to [lo, hi]
    int size;
  };
  const auto cube = [&](const Eigen::Vector3i& origin, int size) {
    Cube c{0.0, origin.cwiseMax(lo), (origin + Eigen::Vector3i::Constant(size - 1)).cwiseMin(hi), size};
    if ((c.c1.array() < c.c0.array()).any()) {
      c.bound = std::numeric_limits<double>::infinity();
    } else {
      c.bound = bound(CellCenter(c.c0), CellCenter(c.c1));
    }
    return c;
  };
  const auto by_bound = [](const Cube& a, const Cube& b) { return a.bound < b.bound; };
  const auto visit = [&](const Cube& top, const auto& self) -> void {
    if (!(top.bound < best.distance)) return;
    if (top.size == 2) {
      for (int z = top.c0.z(); z <= top.c1.z(); ++z) {
        for (int y = top.c0.y(); y <= top.c1.y(); ++y) {
          for (int x = top.c0.x(); x <= top.c1.x(); ++x) {
            const long long i = Index({x, y, z});
            if ((voxels_[static_cast<std::size_t>(i)].flags & (kObservedFlag | kSweptFlag)) != 0) continue;
            const double d = distance(CellCenter({x, y, z}));
            if (d < best.distance) best = {i, d};
          }
        }
      }
      return;
    }
    const int half = top.size / 2;
    const Eigen::Vector3i origin = top.c0 - top.c0.unaryExpr([&](int v) { return v % top.size; });
    Cube octants[8];
    int n = 0;
    for (int k = 0; k < 8; ++k) {
      const Cube c = cube(origin + half * Eigen::Vector3i(k & 1, (k >> 1) & 1, (k >> 2) & 1), half);
      if (c.bound < best.distance) octants[n++] = c;
    }
    for (int k = 1; k < n; ++k) {  // by bound, stably (std::sort's for so few)
      const Cube c = octants[k];
      int j = k;
      for (; j > 0 && c.bound < octants[j - 1].bound; --j) octants[j] = octants[j - 1];
      octants[j] = c;
    }
    for (int k = 0; k < n; ++k) self(octants[k], self);
  };
  const Eigen::Vector3i blo = lo / kBlock, bhi = hi / kBlock;
  std::vector<Cube> blocks;
  for (int bz = blo.z(); bz <= bhi.z(); ++bz) {
    for (int by = blo.y(); by <= bhi.y(); ++by) {
      for (int bx = blo.x(); bx <= bhi.x(); ++bx) {
        if (block_unseen_[static_cast<std::size_t>((static_cast<long long>(bz) * blocks_.y() + by) * blocks_.x() + bx)] == 0) continue;
        const Cube c = cube(Eigen::Vector3i(bx, by, bz) * kBlock, kBlock);
        if (c.bound < best.distance) blocks.push_back(c);
      }
    }
  }
  std::sort(blocks.begin(), blocks.end(), by_bound);
  for (const Cube& block : blocks) visit(block, visit);
  return best;
}

template <typename F>
void VoxelMap::Walk(const Eigen::Vector3d& a_g, const Eigen::Vector3d& b_g, bool skip_first, F&& f) const {
  // Amanatides and Woo: from a's cell, step along the axis whose next cell
  // boundary the segment meets first; the walk crosses 1 + Σ|Δcell| cells.
  // The cell is three scalars and the axis is chosen by selects (the map
  // update 12-14 % faster than with an indexed cell; arithmetic blends
  // were slower than selects). b clamped to one cell beyond the grid still
  // bounds the steps: the walk leaves the grid before it would reach b.
  int x = GridCoord(a_g.x(), dims_.x()), y = GridCoord(a_g.y(), dims_.y()), z = GridCoord(a_g.z(), dims_.z());
  if (!InGrid({x, y, z})) return;
  const int steps = std::abs(GridCoord(b_g.x(), dims_.x()) - x) + std::abs(GridCoord(b_g.y(), dims_.y()) - y) +
                    std::abs(GridCoord(b_g.z(), dims_.z()) - z);
  const Eigen::Vector3d d = b_g - a_g;
  int step[3];
  double t_max[3], t_delta[3];
  const int cell[3] = {x, y, z};
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 0) {
      step[k] = 1;
      t_max[k] = (cell[k] + 1 - a_g[k]) / d[k];
      t_delta[k] = 1.0 / d[k];
    } else if (d[k] < 0) {
      step[k] = -1;
      t_max[k] = (a_g[k] - cell[k]) / -d[k];
      t_delta[k] = -1.0 / d[k];
    } else {
      step[k] = 0;
      t_max[k] = t_delta[k] = std::numeric_limits<double>::infinity();
    }
  }
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const unsigned nx = static_cast<unsigned>(dims_.x()), ny = static_cast<unsigned>(dims_.y()),
                 nz = static_cast<unsigned>(dims_.z());
  long long index = Index({x, y, z});
  const long long sx = step[0], sy = step[1] * static_cast<long long>(dims_.x()),
                  sz = step[2] * static_cast<long long>(dims_.x()) * dims_.y();
  if (!skip_first && !f(index)) return;
  for (int n = 0; n < steps; ++n) {
    const bool kx = (tx < ty) & (tx < tz);
    const bool ky = !kx & (ty < tz);
    const bool kz = !(kx | ky);
    x += kx ? step[0] : 0;
    y += ky ? step[1] : 0;
    z += kz ? step[2] : 0;
    tx += kx ? t_delta[0] : 0.0;
    ty += ky ? t_delta[1] : 0.0;
    tz += kz ? t_delta[2] : 0.0;
    if ((static_cast<unsigned>(x) >= nx) | (static_cast<unsigned>(y) >= ny) | (static_cast<unsigned>(z) >= nz)) return;
    index += kx ? sx : (ky ? sy : sz);
    if (!f(index)) return;
  }
}

template <typename F>
void VoxelMap::Traverse(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, F&& f) const {
  const Eigen::Vector3d a = (from_W - params_.min_W) / params_.voxel_size;
  const Eigen::Vector3d b = (to_W - params_.min_W) / params_.voxel_size;
  Walk(a, b, false, [&](long long i) { return f(i, StateAt(i)); });
}

}  // namespace unveil
