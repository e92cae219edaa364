#pragma once
/// @file
/// ROI reaching & centering, the paper's v_c1: eqs. (control_signal_rr) and
/// (ktheta).
///
///   v_c1 = [ k_p max(0, f(p_r)) p_r ;  k_o θ k ],   f(x) = xᵀx − r²,
///   θ = acos(zᵀ p_r / ‖p_r‖),   k = S(z) p_r / ‖S(z) p_r‖,   z = [0 0 1]ᵀ.
///
/// p_r is the ROI centre in the camera frame. Translating along +p_r moves
/// the camera towards the centre; rotating about k = z × p_r turns the
/// optical axis z towards p_r.

#include <Eigen/Core>

#include "lib/controller/types.h"

namespace unveil {

/// Gains and ROI radius of v_c1.
struct RegionReachingParams {
  double k_p{5.0};          ///< translation gain k_p (1/(m² s))
  double k_o{200.0};        ///< orientation gain k_o (1/s)
  double roi_radius{3.262}; ///< ROI radius r (m)
};

/// v_c1 and the quantities it is made of, for monitoring.
struct RegionReachingResult {
  Twist v_c1{Twist::Zero()};
  double theta{0.0};                        ///< angle between z and p_r (rad)
  double f{0.0};                            ///< f(p_r) = ‖p_r‖² − r² (m²)
  Eigen::Vector3d axis{Eigen::Vector3d::Zero()};  ///< k (unit, or 0: see below)
};

/// Evaluates v_c1 for a finite ROI centre `p_r_C` (camera frame).
///
/// Degenerate cases (the paper's k is undefined when p_r is on the optical
/// axis):
/// - p_r = 0 (camera at the ROI centre): θ := 0, k := 0, so ω = 0 (and f < 0).
/// - p_r on the +z axis (θ = 0): k := 0; ω = k_o θ k is 0 either way, and
///   θ k is continuous there, so nothing jumps.
/// - p_r on the −z axis (θ = π, ROI straight behind): every axis ⟂ z is a
///   minimal rotation; we choose k := +x of the camera.
/// "On the axis" means ‖S(z) p_r‖ ≤ 1e-12 ‖p_r‖.
/// θ uses atan2(‖S(z)p_r‖, zᵀp_r), equal to the paper's acos but accurate
/// near 0 and π.
RegionReachingResult ComputeRegionReaching(const RegionReachingParams& params,
                                           const Eigen::Vector3d& p_r_C);

/// θ of ComputeRegionReaching() alone (0 at p_r = 0): the angle between the
/// optical axis and the ROI centre, for monitors and final metrics.
double AngleToRoi(const Eigen::Vector3d& p_r_C);

}  // namespace unveil
