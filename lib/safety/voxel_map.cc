#include "lib/safety/voxel_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/common/check.h"

namespace unveil {

void VoxelMapParams::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(voxel_size) && voxel_size >= 0.002 && voxel_size <= 0.5,
                      "safety: voxel_size must be in [0.002, 0.5] m, got " << voxel_size);
  UNVEIL_THROW_UNLESS(min_W.allFinite() && max_W.allFinite() && (max_W.array() > min_W.array()).all(),
                      "safety: the map's box must have max > min, got min " << min_W.transpose() << ", max "
                                                                           << max_W.transpose());
  const Eigen::Vector3d cells = (max_W - min_W) / voxel_size;
  UNVEIL_THROW_UNLESS(cells.prod() <= 2e8, "safety: the map would hold " << cells.prod()
                                                                         << " voxels (at most 2e8): a coarser "
                                                                            "voxel_size or a smaller box");
  UNVEIL_THROW_UNLESS(std::isfinite(max_range) && max_range > 0.0,
                      "safety: max_range must be > 0 m, got " << max_range);
}

VoxelMap::VoxelMap(const VoxelMapParams& params) : params_(params) {
  params_.Validate();
  dims_ = ((params_.max_W - params_.min_W) / params_.voxel_size).array().ceil().cast<int>();
  blocks_ = (dims_.array() + kBlock - 1) / kBlock;
  Clear();
}

void VoxelMap::Clear() {
  voxels_.assign(static_cast<std::size_t>(dims_.cast<long long>().prod()), Voxel{0, 0, 0});
  block_occupied_.assign(static_cast<std::size_t>(blocks_.cast<long long>().prod()), 0);
  // Every voxel unseen: a block holds kBlock³ of them, fewer at the grid's far faces.
  block_unseen_.assign(block_occupied_.size(), 0);
  for (int bz = 0; bz < blocks_.z(); ++bz) {
    for (int by = 0; by < blocks_.y(); ++by) {
      for (int bx = 0; bx < blocks_.x(); ++bx) {
        const Eigen::Vector3i b(bx, by, bz);
        const Eigen::Vector3i n = (dims_ - b * kBlock).cwiseMin(kBlock);
        block_unseen_[static_cast<std::size_t>((static_cast<long long>(bz) * blocks_.y() + by) * blocks_.x() + bx)] =
            static_cast<std::uint16_t>(n.prod());
      }
    }
  }
  insertion_ = 0;
  occupied_ = observed_ = 0;
  unseen_ = static_cast<long long>(voxels_.size());
}

Eigen::Vector3i VoxelMap::Cell(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d g = (p_W - params_.min_W) / params_.voxel_size;
  return {GridCoord(g.x(), dims_.x()), GridCoord(g.y(), dims_.y()), GridCoord(g.z(), dims_.z())};
}

Eigen::Vector3d VoxelMap::Center(long long index) const {
  const long long x = index % dims_.x(), yz = index / dims_.x();
  const long long y = yz % dims_.y(), z = yz / dims_.y();
  return CellCenter(Eigen::Vector3i(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z)));
}

VoxelState VoxelMap::StateAt(long long index) const {
  const Voxel& v = voxels_[static_cast<std::size_t>(index)];
  if ((v.flags & kObservedFlag) == 0) return VoxelState::kUnknown;
  return v.log_odds > 0 ? VoxelState::kOccupied : VoxelState::kFree;
}

bool VoxelMap::Inside(const Eigen::Vector3d& p_W) const { return InGrid(Cell(p_W)); }

VoxelState VoxelMap::State(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3i c = Cell(p_W);
  return InGrid(c) ? StateAt(Index(c)) : VoxelState::kUnknown;
}

bool VoxelMap::Swept(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3i c = Cell(p_W);
  return InGrid(c) && (voxels_[static_cast<std::size_t>(Index(c))].flags & kSweptFlag) != 0;
}

bool VoxelMap::Ooi(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3i c = Cell(p_W);
  if (!InGrid(c)) return false;
  return OoiAt(Index(c));
}

void VoxelMap::Update(long long index, int delta) {
  Voxel& v = voxels_[static_cast<std::size_t>(index)];
  if ((v.flags & kObservedFlag) == 0) {
    if ((v.flags & kSweptFlag) == 0) {
      --block_unseen_[static_cast<std::size_t>(BlockOf(index))];
      --unseen_;
    }
    v.flags |= kObservedFlag;
    ++observed_;
  }
  const bool was = v.log_odds > 0;
  v.log_odds = static_cast<std::int8_t>(std::clamp(v.log_odds + delta, kMin, kMax));
  const bool is = v.log_odds > 0;
  if (was != is) {
    const int change = is ? 1 : -1;
    occupied_ += change;
    std::uint16_t& count = block_occupied_[static_cast<std::size_t>(BlockOf(index))];
    count = static_cast<std::uint16_t>(count + change);
    if (!is) v.flags &= static_cast<std::uint8_t>(~kOoiFlag);  // freed: no longer the OOI
  }
}

bool VoxelMap::CastsFreeRay(const Eigen::Vector3d& origin_g, const Eigen::Vector3d& end_g,
                            std::vector<RayEnd>* ends) {
  if (InGrid({GridCoord(end_g.x(), dims_.x()), GridCoord(end_g.y(), dims_.y()), GridCoord(end_g.z(), dims_.z())})) {
    ends->push_back({-1, end_g, false});  // cut at max_range inside the box
    return true;
  }
  if (!params_.rays_beyond_box) return false;
  // From where the segment origin→end last lies in the box: the parameters
  // inside each axis's slab [0, n], intersected; one ray per voxel it starts from.
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector3d d = end_g - origin_g;
  for (int k = 0; k < 3; ++k) {
    const double n = dims_[k];
    if (d[k] == 0.0) {
      if (!(origin_g[k] >= 0.0 && origin_g[k] <= n)) return false;
      continue;
    }
    double lo = -origin_g[k] / d[k], hi = (n - origin_g[k]) / d[k];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  }
  if (!(t0 <= t1)) return false;
  Eigen::Vector3d start_g = origin_g + t1 * d;
  for (int k = 0; k < 3; ++k) {  // on the box's face: in its last cell (floor(n) is outside)
    start_g[k] = std::clamp(start_g[k], 0.0, std::nextafter(static_cast<double>(dims_[k]), 0.0));
  }
  const Eigen::Vector3i cell(GridCoord(start_g.x(), dims_.x()), GridCoord(start_g.y(), dims_.y()),
                             GridCoord(start_g.z(), dims_.z()));
  if (!InGrid(cell)) return false;  // (a non-finite camera position)
  const long long i = Index(cell);
  std::uint8_t& flags = voxels_[static_cast<std::size_t>(i)].flags;
  if ((flags & kRayFlag) == 0) {
    flags |= kRayFlag;
    ends->push_back({i, start_g, false});
  }
  return true;
}

void VoxelMap::Insert(const ClassifiedCloud& cloud) {
  InsertWorld(cloud.X_WC.translation(), cloud.X_WC * cloud.ooi_C, cloud.X_WC * cloud.obstacle_C);
}

void VoxelMap::InsertWorld(const Eigen::Vector3d& origin_W, const Points3& ooi_W, const Points3& obstacle_W) {
  // Stamps: 1..127 this insertion's hits, with the top bit its misses.
  insertion_ = static_cast<std::uint8_t>(insertion_ + 1);
  if (insertion_ >= 0x80) {  // wrapped: clear them so that none is mistaken for this insertion's
    for (Voxel& v : voxels_) v.stamp = 0;
    insertion_ = 1;
  }
  const double range2 = params_.max_range * params_.max_range;
  const Eigen::Vector3d origin_g = (origin_W - params_.min_W) / params_.voxel_size;
  // The end voxels: each hit once per insertion, its ray cast once.
  std::vector<RayEnd> ends;
  std::vector<long long> ooi_cells;
  long long outside = 0;
  const auto collect = [&](const Points3& points, bool ooi) {
    for (Eigen::Index k = 0; k < points.cols(); ++k) {
      const Eigen::Vector3d p = points.col(k);
      if (!p.allFinite()) continue;
      const Eigen::Vector3d ray = p - origin_W;
      const double r2 = ray.squaredNorm();
      const Eigen::Vector3i c = Cell(p);
      if (r2 > range2 || !InGrid(c)) {
        // Beyond range (the ray cut at max_range) or outside the box: nothing is hit.
        const Eigen::Vector3d end_W =
            r2 > range2 ? Eigen::Vector3d(origin_W + ray * (params_.max_range / std::sqrt(r2))) : p;
        if (!CastsFreeRay(origin_g, (end_W - params_.min_W) / params_.voxel_size, &ends)) ++outside;
        continue;
      }
      const long long i = Index(c);
      if (ooi) ooi_cells.push_back(i);
      std::uint8_t& stamp = voxels_[static_cast<std::size_t>(i)].stamp;
      if (stamp == insertion_) continue;
      stamp = insertion_;
      ends.push_back({i, (p - params_.min_W) / params_.voxel_size, true});
    }
  };
  collect(ooi_W, true);
  collect(obstacle_W, false);
  // Rays first: they free what they cross, once per insertion (as
  // OctoMap's update), but not this insertion's hits. A voxel at the lower
  // clamp stays there: the common case, one byte read.
  const std::uint8_t missed = static_cast<std::uint8_t>(insertion_ | 0x80);  // (hits' stamps are < 0x80)
  long long steps = 0, freed = 0;
  for (const RayEnd& end : ends) {
    int merged = 0;
    Walk(end.g, origin_g, end.hit, [&](long long i) {
      ++steps;
      Voxel& v = voxels_[static_cast<std::size_t>(i)];
      if (v.stamp == missed) return ++merged < kMergedSteps;  // another ray's path from here on
      merged = 0;
      if (v.stamp == insertion_) return true;
      v.stamp = missed;
      ++freed;
      if (v.log_odds != kMin) Update(i, -kMiss);
      return true;
    });
  }
  last_rays_ = {static_cast<long long>(ends.size()), steps, freed, outside};
  for (const RayEnd& end : ends) {
    if (end.hit) {
      Update(end.index, kHit);
    } else if (end.index >= 0) {
      voxels_[static_cast<std::size_t>(end.index)].flags &= static_cast<std::uint8_t>(~kRayFlag);
    }
  }
  for (const long long i : ooi_cells) {
    Voxel& v = voxels_[static_cast<std::size_t>(i)];
    if (v.log_odds > 0) v.flags |= kOoiFlag;
  }
}

}  // namespace unveil
