#pragma once
/// @file
/// The exact fast v_c2: the same result as ComputeOcclusionField() (the plain
/// O(n·m) reference), bit for bit, at a cost that follows the pairs that can
/// act rather than n·m.
///
/// A pair (i, j) acts only when the obstacle point lies within R = d_c + d_0
/// of the segment from the camera to p_i (eq. (nearest), middle case, with
/// r̂ < d_0). First, only the obstacle points within ρ = 4R of the box of
/// the rays' segments are binned (one test per point; the non-finite ones,
/// skipped and counted as by the reference, fail it), by a counting sort, in
/// a dense grid of cubic cells over that box (side at least 2R, at most
/// about one cell per point), their coordinates copied in cell order. For
/// each ray, the cells its capsule of radius R can reach (slab by slab
/// across the ray's dominant axis, one contiguous range per row of cells)
/// give the candidates; each along-ray candidate's r̂ is computed with the
/// reference's arithmetic, and those below d_0 are evaluated by the
/// reference's own pair function and summed in ascending column, as the
/// reference sums them: ω_i, v_c2, the pair counts and the per-pivot norms
/// are identical.
///
/// min_r_hat is the smallest r̂ over every along-ray pair: exact from the
/// candidates when it is below d_0 (no point outside the capsules can be
/// nearer). Otherwise each ray visits the binned points within
/// min(ρ, best r̂ so far + d_c) of it; the best is exact if best + d_c ≤ ρ
/// (every point not binned is farther than ρ from every segment). Else every
/// finite point is binned, in a grid over their box, and each ray's capsule
/// grows from 2R until it holds the best or the whole grid.
///
/// A cloud of 2^16 obstacle points or more is shared, point halves then ray
/// halves, with one persistent helper thread (OcclusionFieldParams::threads
/// ≥ 2); the result is the same on one thread. Once warm (the storage grown
/// to the largest cloud so far, the thread started) nothing is allocated
/// per cloud beyond the result's per-pivot norms.
///
/// Not thread-safe: one workspace per caller.

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "lib/controller/occlusion_field.h"

namespace unveil {

class HelperThread;

/// The storage of ComputeOcclusionFieldFast(), kept between clouds, and its
/// helper thread (started on the first cloud large enough to share).
class OcclusionFieldWorkspace {
 public:
  OcclusionFieldWorkspace();
  ~OcclusionFieldWorkspace();
  OcclusionFieldWorkspace(OcclusionFieldWorkspace&&) noexcept;
  OcclusionFieldWorkspace& operator=(OcclusionFieldWorkspace&&) noexcept;

  // The grid: cell c holds points_[cell_start_[c], cell_start_[c + 1]).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> binned_[2];  // per half: (column, cell) binned
  std::vector<std::uint32_t> cell_start_;       // cells + 1
  std::vector<std::uint32_t> offsets_[2];       // per half: its next slot in each cell
  std::vector<std::uint32_t> points_;           // obstacle columns, cell by cell, ascending in each
  std::vector<double> xyz_;                     // their coordinates, 3 per point, in the same order
  struct Ray {
    Eigen::Index column;
    Eigen::Vector3d omega_i;
    int active_pairs, inside_pairs;
    double min_r_hat;
  };
  std::vector<Ray> rays_;  // the usable OOI points
  struct Acting {
    std::uint32_t column;
    bool inside;
    Eigen::Vector3d omega;
  };
  std::vector<Acting> acting_[2];  // per half: one ray's acting pairs
  std::unique_ptr<HelperThread> helper_;
};

/// v_c2 as ComputeOcclusionField() gives it, bit for bit.
OcclusionFieldResult ComputeOcclusionFieldFast(const OcclusionFieldParams& params, const Points3& p_ooi_C,
                                               const Points3& p_obstacle_C, OcclusionFieldWorkspace* workspace);

}  // namespace unveil
