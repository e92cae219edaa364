#include "lib/controller/region_reaching.h"

#include <algorithm>
#include <cmath>

namespace unveil {

RegionReachingResult ComputeRegionReaching(const RegionReachingParams& params,
                                           const Eigen::Vector3d& p_r_C) {
  RegionReachingResult result;
  const double norm = p_r_C.norm();
  result.f = p_r_C.squaredNorm() - params.roi_radius * params.roi_radius;

  // eq. (control_signal_rr), translational part.
  result.v_c1.head<3>() = params.k_p * std::max(0.0, result.f) * p_r_C;

  if (norm == 0.0) return result;  // camera at the ROI centre: θ := 0, k := 0.

  // eq. (ktheta): S(z) p_r = z × p_r = [−p_y, p_x, 0].
  const Eigen::Vector3d z_cross_p(-p_r_C.y(), p_r_C.x(), 0.0);
  const double s = z_cross_p.norm();
  result.theta = std::atan2(s, p_r_C.z());
  if (s > 1e-12 * norm) {
    result.axis = z_cross_p / s;
  } else if (p_r_C.z() < 0.0) {
    result.axis = Eigen::Vector3d::UnitX();  // θ = π: choose the camera's x.
  }  // else θ = 0 and k := 0.

  // eq. (control_signal_rr), rotational part.
  result.v_c1.tail<3>() = params.k_o * result.theta * result.axis;
  return result;
}

double AngleToRoi(const Eigen::Vector3d& p_r_C) {
  if (p_r_C.norm() == 0.0) return 0.0;
  const Eigen::Vector3d z_cross_p(-p_r_C.y(), p_r_C.x(), 0.0);  // as in ComputeRegionReaching
  return std::atan2(z_cross_p.norm(), p_r_C.z());
}

}  // namespace unveil
