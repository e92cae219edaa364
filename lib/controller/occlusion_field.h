#pragma once
/// @file
/// OOI active perception, the paper's v_c2: eqs. (nearest) to (v_c2).
///
/// For each visible OOI point p_i (the pivot) and obstacle point p_o,j, all in
/// the camera frame, the point p̂_ij of the ray 0 → p_i nearest to p_o,j gets
/// a repulsive velocity u_ij from a barrier potential V(r̂_ij) around a
/// sphere of radius d_c at p_o,j; u_ij induces an angular velocity ω_ij of
/// the ray about p_i, and
///
///   v_c2 = k Σ_i [S(p_i); I] ω_i,   ω_i = Σ_j ω_ij,
///
/// a camera rotation about each pivot: p_i stays fixed in the camera frame
/// while the ray swings away from the obstacles.
///
/// The potential is read as V = ½·[ln(d_0² / (d_0² − (d_0 − r̂)²))]², the
/// reading under which u_ij = −∂V/∂p̂ is exactly the printed eq. (u_ij). The
/// paper's typos: "u_ij ≠ 0 iff r̂ ≥ d_0" means "= 0", and its d_o is d_0.

#include <vector>

#include <Eigen/Core>

#include "lib/controller/types.h"

namespace unveil {

/// Parameters of v_c2 and of its degenerate-case rules.
struct OcclusionFieldParams {
  double d_c{0.1};  ///< obstacle sphere radius d_c (m)
  double d_0{0.3};  ///< influence distance d_0 from the sphere surface (m)
  double k{0.04};   ///< gain k of eq. (v_c2)
  /// Rule for r̂ → 0 and r̂ ≤ 0 (the ray at or inside an obstacle sphere,
  /// where the barrier is infinite): u_ij is evaluated at
  /// max(r̂, r_hat_floor_ratio·d_0), so it is bounded by its value at the
  /// floor, the strongest push, and still directed away from p_o,j. (Without
  /// the floor, 0 < r̂ < 3e-17 rounds d_0 − r̂ to d_0 and gives inf.) Pairs
  /// with r̂ ≤ 0 are counted in OcclusionFieldResult::inside_pairs.
  double r_hat_floor_ratio{1e-3};
  /// Rule for p̂ at the pivot: ω_ij = S(p̂ − p_i) u / ‖p̂ − p_i‖² grows as
  /// 1/‖p̂ − p_i‖ and is undefined at p_i. The squared lever is taken as at
  /// least (pivot_lever_ratio·‖p_i‖)², which bounds ‖ω_ij‖ by
  /// ‖u‖/(pivot_lever_ratio·‖p_i‖) and is continuous, with ω_ij → 0 as the
  /// lever → 0 (the paper's third case, p̂ = p_i, has ω_ij = 0).
  double pivot_lever_ratio{1e-3};
  /// How v_c2 is evaluated: the plain O(n·m) sum (the reference), or the
  /// grid-indexed one (occlusion_field_fast.h), equal to it bit for bit and
  /// the default.
  bool reference{false};
  /// Threads of the fast evaluation for a large cloud (the caller's and, if
  /// 2 or more, one helper); the result does not depend on it.
  int threads{2};
};

/// Which branch of eq. (nearest) a ray/obstacle pair is in.
enum class NearestCase {
  kBehindCamera,  ///< projection ≤ 0: p̂ = 0, ω_ij = 0
  kAlongRay,      ///< projection in (0, ‖p_i‖): p̂ is the foot of the normal
  kBeyondPivot,   ///< projection ≥ ‖p_i‖: p̂ = p_i, ω_ij = 0
};

/// One (i, j) pair, every intermediate quantity of eqs. (nearest)–(omega_pivot).
struct RayObstaclePair {
  NearestCase nearest_case{NearestCase::kBehindCamera};
  Eigen::Vector3d p_hat{Eigen::Vector3d::Zero()};  ///< eq. (nearest)
  double r_hat{0.0};  ///< ‖p̂ − p_o‖ − d_c (m), unclamped
  bool inside{false};  ///< r̂ ≤ 0: the ray is inside the d_c sphere
  Eigen::Vector3d u{Eigen::Vector3d::Zero()};      ///< eq. (u_ij)
  Eigen::Vector3d omega{Eigen::Vector3d::Zero()};  ///< eq. (omega_pivot)
};

/// The barrier potential V(r̂) of eq. (art_potential); +∞ for r̂ ≤ 0.
double BarrierPotential(double d_0, double r_hat);

/// The magnitude factor of eq. (u_ij): u = BarrierGain(d_0, r̂)·(d_0 − r̂)·n̂,
/// with n̂ the unit normal from p_o to p̂. Zero for r̂ ≥ d_0; needs r̂ > 0.
double BarrierGain(double d_0, double r_hat);

/// Evaluates one pair for a pivot `p_i_C` with ‖p_i‖ > 0 and an obstacle
/// point `p_o_C`, both finite.
RayObstaclePair ComputeRayObstaclePair(const OcclusionFieldParams& params,
                                       const Eigen::Vector3d& p_i_C,
                                       const Eigen::Vector3d& p_o_C);

/// v_c2 and its diagnostics.
struct OcclusionFieldResult {
  Twist v_c2{Twist::Zero()};
  int n{0};  ///< OOI points used (finite, not at the camera centre)
  int m{0};  ///< obstacle points used (finite)
  int skipped_ooi{0};       ///< OOI points dropped: NaN/inf or at the camera centre
  int skipped_obstacle{0};  ///< obstacle points dropped: NaN/inf
  int active_pairs{0};  ///< pairs with ω_ij ≠ 0 (along the ray and r̂ < d_0)
  int inside_pairs{0};  ///< active pairs with r̂ ≤ 0 (ray inside a d_c sphere)
  /// Smallest r̂ over the pairs along the ray (kAlongRay), +∞ if none.
  double min_r_hat{0.0};
  /// ‖ω_i‖ for each used OOI point, in input order of the used points.
  std::vector<double> omega_norm;
};

/// ω_i of pivot `p_i_C` (eq. (omega_i)) over the obstacle columns `columns`,
/// in their order, adding each along-ray pair's r̂ to result->min_r_hat and
/// each acting pair to the counts: the one sum of both evaluations (the
/// reference passes every finite column; the fast one its candidates, in
/// the same ascending order, hence the same result).
template <typename Columns>
Eigen::Vector3d SumPivotRotation(const OcclusionFieldParams& params, const Eigen::Vector3d& p_i_C,
                                 const Points3& p_obstacle_C, const Columns& columns,
                                 OcclusionFieldResult* result) {
  Eigen::Vector3d omega_i = Eigen::Vector3d::Zero();
  for (const auto j : columns) {
    const RayObstaclePair pair = ComputeRayObstaclePair(params, p_i_C, p_obstacle_C.col(j));
    if (pair.nearest_case != NearestCase::kAlongRay) continue;
    if (pair.r_hat < result->min_r_hat) result->min_r_hat = pair.r_hat;
    if (!pair.omega.isZero(0.0)) {
      ++result->active_pairs;
      if (pair.inside) ++result->inside_pairs;
      omega_i += pair.omega;
    }
  }
  return omega_i;
}

/// Whether OOI point p_i has a ray: finite and not at the camera centre.
inline bool UsablePivot(const Eigen::Vector3d& p_i_C) { return p_i_C.allFinite() && p_i_C.squaredNorm() != 0.0; }

/// eq. (v_c2), v_c2 = k Σ_i [S(p_i); I] ω_i, over the usable OOI points (a
/// non-finite one or one at the camera centre is skipped and counted), with
/// ω_i = omega_of(i, p_i): the one loop over the pivots of both evaluations.
template <typename PivotRotation>
void SumOverPivots(const OcclusionFieldParams& params, const Points3& p_ooi_C, OcclusionFieldResult* result,
                   PivotRotation&& omega_of) {
  Eigen::Vector3d v_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_sum = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < p_ooi_C.cols(); ++i) {
    const Eigen::Vector3d p_i = p_ooi_C.col(i);
    if (!UsablePivot(p_i)) {
      ++result->skipped_ooi;
      continue;
    }
    ++result->n;
    const Eigen::Vector3d omega_i = omega_of(i, p_i);  // eq. (omega_i)
    result->omega_norm.push_back(omega_i.norm());
    v_sum += p_i.cross(omega_i);  // [S(p_i); I] ω_i
    omega_sum += omega_i;
  }
  result->v_c2.template head<3>() = params.k * v_sum;
  result->v_c2.template tail<3>() = params.k * omega_sum;
}

/// Evaluates v_c2, eqs. (nearest) to (v_c2). `p_ooi_C` are the visible OOI
/// points p_i and `p_obstacle_C` the other points p_o,j, one per column, in
/// the camera frame. Non-finite points and OOI points at the camera centre
/// (‖p_i‖ = 0: no ray) are skipped and counted; v_c2 = 0 when n = 0.
/// This is the plain O(n·m) evaluation.
OcclusionFieldResult ComputeOcclusionField(const OcclusionFieldParams& params,
                                           const Points3& p_ooi_C,
                                           const Points3& p_obstacle_C);

}  // namespace unveil
