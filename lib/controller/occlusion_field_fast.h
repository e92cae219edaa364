#pragma once
/// @file
/// The exact fast v_c2: the same result as ComputeOcclusionField() (the plain
/// O(n·m) reference), bit for bit, at a cost that follows the pairs that can
/// act rather than n·m.
///
/// A pair (i, j) acts only when the obstacle point lies within R = d_c + d_0
/// of the segment from the camera to p_i (eq. (nearest), middle case, with
/// r̂ < d_0). The obstacle points are binned once per cloud in a grid of cubic
/// cells of side R; for each ray only the points in the cells its capsule of
/// radius R can reach are evaluated, by the reference's own pair function,
/// and summed in the reference's order (ascending j, skipping the pairs that
/// give zero, as the reference does): ω_i, v_c2, the pair counts and the
/// per-pivot norms are identical. min_r_hat is the smallest r̂ over every
/// along-ray pair: exact from the candidates when it is below d_0 (no point
/// outside the capsules can be nearer); otherwise (no ray within d_0 of any
/// obstacle) by a branch-and-bound search with the reference's arithmetic
/// for r̂: blocks of 8³ cells, nearest first by a lower bound of their
/// distance to the ray, skipped (and their cells) once the bound cannot
/// beat the best r̂ so far.
///
/// Not thread-safe: one workspace per caller; its storage is reused from one
/// cloud to the next.

#include <cstdint>
#include <vector>

#include "lib/controller/occlusion_field.h"

namespace unveil {

/// The storage of ComputeOcclusionFieldFast(), kept between clouds.
class OcclusionFieldWorkspace {
 public:
  struct Cell {
    std::int64_t key;
    std::uint32_t begin, end;  // into points_
  };
  std::vector<std::pair<std::int64_t, std::uint32_t>> binned_;  // (cell key, obstacle column)
  std::vector<Cell> cells_;                                       // sorted by key
  std::vector<std::uint32_t> points_;                             // obstacle columns, cell by cell
  std::vector<std::uint32_t> cell_hits_, candidates_;             // per ray
  std::vector<std::uint32_t> far_, finite_;  // points beyond the grid's keys; every finite point
  std::vector<Eigen::Index> used_ooi_;
  // The min r̂ search beyond the capsules: cells grouped in coarse blocks.
  std::vector<std::pair<std::int64_t, std::uint32_t>> coarse_binned_;  // (block key, cell)
  struct Block {
    std::int64_t x, y, z;  // block coordinates
    std::uint32_t begin, end;  // into coarse_binned_
  };
  std::vector<Block> blocks_;
  std::vector<std::pair<double, std::uint32_t>> block_order_;  // (lower bound, block) per ray
};

OcclusionFieldResult ComputeOcclusionFieldFast(const OcclusionFieldParams& params, const Points3& p_ooi_C,
                                               const Points3& p_obstacle_C, OcclusionFieldWorkspace* workspace);

}  // namespace unveil
