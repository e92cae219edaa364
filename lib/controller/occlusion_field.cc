#include "lib/controller/occlusion_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace unveil {
namespace {

Eigen::Vector3d Skew(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return a.cross(b);  // S(a) b
}

}  // namespace

double BarrierPotential(double d_0, double r_hat) {
  if (r_hat >= d_0) return 0.0;
  if (r_hat <= 0.0) return std::numeric_limits<double>::infinity();
  const double g = d_0 * d_0 - (d_0 - r_hat) * (d_0 - r_hat);
  const double log_term = std::log(d_0 * d_0 / g);
  return 0.5 * log_term * log_term;  // eq. (art_potential)
}

double BarrierGain(double d_0, double r_hat) {
  if (r_hat >= d_0) return 0.0;
  const double g = d_0 * d_0 - (d_0 - r_hat) * (d_0 - r_hat);
  return 2.0 / g * std::log(d_0 * d_0 / g);  // eq. (u_ij), scalar factor
}

RayObstaclePair ComputeRayObstaclePair(const OcclusionFieldParams& params,
                                       const Eigen::Vector3d& p_i_C,
                                       const Eigen::Vector3d& p_o_C) {
  RayObstaclePair pair;
  const double ray_length = p_i_C.norm();
  const Eigen::Vector3d ray_dir = p_i_C / ray_length;
  const double projection = ray_dir.dot(p_o_C);

  // eq. (nearest).
  if (projection <= 0.0) {
    pair.nearest_case = NearestCase::kBehindCamera;
    pair.p_hat.setZero();
  } else if (projection < ray_length) {
    pair.nearest_case = NearestCase::kAlongRay;
    pair.p_hat = projection * ray_dir;
  } else {
    pair.nearest_case = NearestCase::kBeyondPivot;
    pair.p_hat = p_i_C;
  }
  const Eigen::Vector3d normal = pair.p_hat - p_o_C;
  const double normal_length = normal.norm();
  pair.r_hat = normal_length - params.d_c;

  // eq. (omega_pivot): only the middle case of eq. (nearest) rotates the ray.
  if (pair.nearest_case != NearestCase::kAlongRay) return pair;
  if (pair.r_hat >= params.d_0) return pair;  // outside the influence zone
  const Eigen::Vector3d lever = pair.p_hat - p_i_C;
  // The lever's floor near the pivot (see OcclusionFieldParams).
  const double lever_floor = params.pivot_lever_ratio * ray_length;
  const double lever_sq = std::max(lever.squaredNorm(), lever_floor * lever_floor);
  pair.inside = pair.r_hat <= 0.0;
  // The barrier's floor near and inside the sphere (see OcclusionFieldParams).
  const double r_hat_eval = std::max(pair.r_hat, params.r_hat_floor_ratio * params.d_0);
  // At ‖p̂ − p_o‖ = 0 (the ray through the obstacle point) the normal has no
  // direction; it is a zero-measure set, and we let that pair push nothing.
  if (normal_length == 0.0) return pair;
  // eq. (e_ij) and eq. (u_ij).
  const Eigen::Vector3d e = (params.d_0 - r_hat_eval) * (normal / normal_length);
  pair.u = BarrierGain(params.d_0, r_hat_eval) * e;
  pair.omega = Skew(lever, pair.u) / lever_sq;
  return pair;
}

OcclusionFieldResult ComputeOcclusionField(const OcclusionFieldParams& params,
                                           const Points3& p_ooi_C,
                                           const Points3& p_obstacle_C) {
  OcclusionFieldResult result;
  result.min_r_hat = std::numeric_limits<double>::infinity();

  // Keep only finite obstacle points (skipped and counted).
  std::vector<Eigen::Index> obstacles;
  obstacles.reserve(p_obstacle_C.cols());
  for (Eigen::Index j = 0; j < p_obstacle_C.cols(); ++j) {
    if (p_obstacle_C.col(j).allFinite()) {
      obstacles.push_back(j);
    } else {
      ++result.skipped_obstacle;
    }
  }
  result.m = static_cast<int>(obstacles.size());

  SumOverPivots(params, p_ooi_C, &result, [&](Eigen::Index, const Eigen::Vector3d& p_i) {
    return SumPivotRotation(params, p_i, p_obstacle_C, obstacles, &result);
  });
  return result;
}

}  // namespace unveil
