#include "lib/controller/occlusion_field_fast.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace unveil {
namespace {

// Cell coordinates packed in 21 bits each (offset by 2^20): ±2^20 cells of
// side R (d_c + d_0 ≥ 1e-3 m in practice) cover far more than a camera sees.
constexpr std::int64_t kOffset = 1 << 20;
constexpr std::int64_t kMask = (std::int64_t{1} << 21) - 1;

bool CellOf(const Eigen::Vector3d& p, double inv_h, std::int64_t c[3]) {
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(p[a] * inv_h);
    if (!(std::abs(f) < static_cast<double>(kOffset))) return false;
    c[a] = static_cast<std::int64_t>(f);
  }
  return true;
}

// The cell index of coordinate v, clamped to the grid's range (points beyond
// it are in the overflow list).
std::int64_t ClampedCell(double v, double inv_h) {
  const double f = std::floor(v * inv_h);
  const double limit = static_cast<double>(kOffset - 1);
  return static_cast<std::int64_t>(std::max(-limit, std::min(limit, f)));
}

void Decode(std::int64_t key, std::int64_t c[3]) {
  c[0] = ((key >> 42) & kMask) - kOffset;
  c[1] = ((key >> 21) & kMask) - kOffset;
  c[2] = (key & kMask) - kOffset;
}

std::int64_t FloorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

constexpr std::int64_t kBlock = 8;  // cells per block side, in the min r̂ search

// A lower bound of the distance from the segment 0 -> p to any point of the
// axis-aligned cube at `corner` of side `side`: the distance from its centre
// less its half diagonal, with a margin for rounding.
double LowerBound(const Eigen::Vector3d& p, double p_sq, const Eigen::Vector3d& corner, double side) {
  const Eigen::Vector3d centre = corner + Eigen::Vector3d::Constant(0.5 * side);
  const double t = std::max(0.0, std::min(1.0, centre.dot(p) / p_sq));
  const double distance = (centre - t * p).norm();
  const double half_diagonal = 0.5 * std::sqrt(3.0) * side;
  return distance - half_diagonal - 1e-9 * (distance + half_diagonal) - 1e-12;
}

// Beyond this many cells along a ray, the ray takes every point (the
// reference's own loop): no sampling of an absurdly long segment.
constexpr double kMaxSamples = 1e6;

std::int64_t Key(std::int64_t x, std::int64_t y, std::int64_t z) {
  return ((x + kOffset) & kMask) << 42 | ((y + kOffset) & kMask) << 21 | ((z + kOffset) & kMask);
}

// r̂ of an along-ray pair with ComputeRayObstaclePair()'s arithmetic, or +∞
// for a pair in another case of eq. (nearest).
double AlongRayRHat(const OcclusionFieldParams& params, const Eigen::Vector3d& p_i, const Eigen::Vector3d& p_o) {
  const double ray_length = p_i.norm();
  const Eigen::Vector3d ray_dir = p_i / ray_length;
  const double projection = ray_dir.dot(p_o);
  if (!(projection > 0.0 && projection < ray_length)) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d p_hat = projection * ray_dir;
  return (p_hat - p_o).norm() - params.d_c;
}

}  // namespace

OcclusionFieldResult ComputeOcclusionFieldFast(const OcclusionFieldParams& params, const Points3& p_ooi_C,
                                               const Points3& p_obstacle_C, OcclusionFieldWorkspace* ws) {
  OcclusionFieldResult result;
  result.min_r_hat = std::numeric_limits<double>::infinity();
  const double h = params.d_c + params.d_0;  // the capsule's radius R, and the cell's side
  const double inv_h = 1.0 / h;

  // Bin the finite obstacle points (the others are skipped and counted, as
  // by the reference). A point too far for the grid's keys goes to an
  // overflow list that every ray checks.
  ws->binned_.clear();
  ws->far_.clear();
  ws->finite_.clear();
  std::vector<std::uint32_t>& far = ws->far_;  // beyond ±2^20 cells: evaluated with every ray
  for (Eigen::Index j = 0; j < p_obstacle_C.cols(); ++j) {
    const Eigen::Vector3d p = p_obstacle_C.col(j);
    if (!p.allFinite()) {
      ++result.skipped_obstacle;
      continue;
    }
    ws->finite_.push_back(static_cast<std::uint32_t>(j));
    std::int64_t c[3];
    if (CellOf(p, inv_h, c)) {
      ws->binned_.emplace_back(Key(c[0], c[1], c[2]), static_cast<std::uint32_t>(j));
    } else {
      far.push_back(static_cast<std::uint32_t>(j));
    }
  }
  result.m = static_cast<int>(ws->binned_.size() + far.size());
  std::sort(ws->binned_.begin(), ws->binned_.end());
  ws->cells_.clear();
  ws->points_.clear();
  for (std::size_t k = 0; k < ws->binned_.size(); ++k) {
    if (ws->cells_.empty() || ws->cells_.back().key != ws->binned_[k].first) {
      ws->cells_.push_back({ws->binned_[k].first, static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k)});
    }
    ws->points_.push_back(ws->binned_[k].second);
    ws->cells_.back().end = static_cast<std::uint32_t>(k + 1);
  }
  auto find_cell = [&](std::int64_t key) -> const OcclusionFieldWorkspace::Cell* {
    const auto it = std::lower_bound(ws->cells_.begin(), ws->cells_.end(), key,
                                     [](const OcclusionFieldWorkspace::Cell& c, std::int64_t k) { return c.key < k; });
    return it != ws->cells_.end() && it->key == key ? &*it : nullptr;
  };

  ws->used_ooi_.clear();  // for the min r̂ fallback
  SumOverPivots(params, p_ooi_C, &result, [&](Eigen::Index i, const Eigen::Vector3d& p_i) {
    ws->used_ooi_.push_back(i);
    // The cells a ball of radius R + h/2 reaches around samples of the
    // segment h apart: every point within R of the segment is within
    // R + h/2 of a sample.
    ws->cell_hits_.clear();
    const double length = p_i.norm();
    const double cells_along = length * inv_h;
    // (A margin over R + h/2 for the rounding of the sample points.)
    const double reach = 1.5 * h * (1.0 + 1e-9) + 1e-12;
    const int samples = cells_along <= kMaxSamples ? static_cast<int>(std::ceil(cells_along)) + 1 : 0;
    for (int s = 0; s < samples; ++s) {
      const Eigen::Vector3d c = p_i * (static_cast<double>(s) / (samples - 1));
      std::int64_t lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = ClampedCell(c[a] - reach, inv_h);
        hi[a] = ClampedCell(c[a] + reach, inv_h);
      }
      for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
          for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
            if (const auto* cell = find_cell(Key(x, y, z))) {
              ws->cell_hits_.push_back(static_cast<std::uint32_t>(cell - ws->cells_.data()));
            }
          }
        }
      }
    }
    std::sort(ws->cell_hits_.begin(), ws->cell_hits_.end());
    ws->cell_hits_.erase(std::unique(ws->cell_hits_.begin(), ws->cell_hits_.end()), ws->cell_hits_.end());
    if (samples == 0) {
      ws->candidates_ = ws->finite_;  // an absurdly long ray: every point, as the reference
    } else {
      ws->candidates_.assign(far.begin(), far.end());
    }
    for (const std::uint32_t c : ws->cell_hits_) {
      const auto& cell = ws->cells_[c];
      ws->candidates_.insert(ws->candidates_.end(), ws->points_.begin() + cell.begin, ws->points_.begin() + cell.end);
    }
    std::sort(ws->candidates_.begin(), ws->candidates_.end());  // the reference's order

    return SumPivotRotation(params, p_i, p_obstacle_C, ws->candidates_, &result);
  });
  // No candidate within d_0: the smallest r̂ may belong to a point outside
  // every capsule. Branch and bound over blocks of cells, nearest first.
  if (!(result.min_r_hat < params.d_0) && !ws->used_ooi_.empty()) {
    double best = result.min_r_hat;
    for (const Eigen::Index i : ws->used_ooi_) {  // the points beyond the grid's keys: each
      for (const std::uint32_t j : far) best = std::min(best, AlongRayRHat(params, p_ooi_C.col(i), p_obstacle_C.col(j)));
    }
    ws->coarse_binned_.clear();
    for (std::size_t c = 0; c < ws->cells_.size(); ++c) {
      std::int64_t xyz[3];
      Decode(ws->cells_[c].key, xyz);
      ws->coarse_binned_.emplace_back(Key(FloorDiv(xyz[0], kBlock), FloorDiv(xyz[1], kBlock), FloorDiv(xyz[2], kBlock)),
                                      static_cast<std::uint32_t>(c));
    }
    std::sort(ws->coarse_binned_.begin(), ws->coarse_binned_.end());
    ws->blocks_.clear();
    for (std::size_t k = 0; k < ws->coarse_binned_.size(); ++k) {
      if (ws->blocks_.empty() || k == 0 || ws->coarse_binned_[k - 1].first != ws->coarse_binned_[k].first) {
        std::int64_t xyz[3];
        Decode(ws->coarse_binned_[k].first, xyz);
        ws->blocks_.push_back({xyz[0], xyz[1], xyz[2], static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k)});
      }
      ws->blocks_.back().end = static_cast<std::uint32_t>(k + 1);
    }
    const double block_side = kBlock * h;
    for (const Eigen::Index i : ws->used_ooi_) {
      const Eigen::Vector3d p_i = p_ooi_C.col(i);
      const double p_sq = p_i.squaredNorm();
      ws->block_order_.clear();
      for (std::size_t b = 0; b < ws->blocks_.size(); ++b) {
        const auto& block = ws->blocks_[b];
        const Eigen::Vector3d corner(block.x * block_side, block.y * block_side, block.z * block_side);
        ws->block_order_.emplace_back(LowerBound(p_i, p_sq, corner, block_side), static_cast<std::uint32_t>(b));
      }
      std::sort(ws->block_order_.begin(), ws->block_order_.end());
      for (const auto& [bound, b] : ws->block_order_) {
        if (bound - params.d_c >= best) break;  // nor any block after it
        const auto& block = ws->blocks_[b];
        for (std::uint32_t k = block.begin; k < block.end; ++k) {
          const auto& cell = ws->cells_[ws->coarse_binned_[k].second];
          std::int64_t xyz[3];
          Decode(cell.key, xyz);
          const Eigen::Vector3d corner(xyz[0] * h, xyz[1] * h, xyz[2] * h);
          if (LowerBound(p_i, p_sq, corner, h) - params.d_c >= best) continue;
          for (std::uint32_t q = cell.begin; q < cell.end; ++q) {
            best = std::min(best, AlongRayRHat(params, p_i, p_obstacle_C.col(ws->points_[q])));
          }
        }
      }
    }
    result.min_r_hat = best;
  }
  return result;
}

}  // namespace unveil
