#include "lib/controller/map_view_scorer.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace unveil {

MapViewScorer::MapViewScorer(const VoxelMap& map, const MapViewParams& params) : map_(map), params_(params) {
  params_.rays = std::max(1, params_.rays);
}

MapViewGain MapViewScorer::Gain(const Eigen::Isometry3d& X_WC) const {
  const Eigen::Vector3d origin = X_WC.translation();
  const Eigen::Vector3d to_center = params_.center_W - origin;
  const double r2 = params_.radius * params_.radius;
  const double c2 = to_center.squaredNorm() - r2;
  // (A pose or a region off the map reveals nothing on it.)
  if (!(c2 > 0.0) || !map_.Inside(origin) || !map_.Inside(params_.center_W)) return MapViewGain();
  // The cone about the centre's direction a that holds the sphere: its
  // half width in the plane at unit distance, tan(asin(r/|c|)) = r/√(|c|² − r²).
  const Eigen::Vector3d a = to_center.normalized();
  const Eigen::Vector3d e1 = a.unitOrthogonal(), e2 = a.cross(e1);
  const double half = params_.radius / std::sqrt(c2);
  const Eigen::Matrix3d R_CW = X_WC.linear().transpose();
  const int n = params_.rays;
  std::vector<long long> unknown, ooi;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double s = n == 1 ? 0.0 : half * (2.0 * i / (n - 1) - 1.0);
      const double t = n == 1 ? 0.0 : half * (2.0 * j / (n - 1) - 1.0);
      const Eigen::Vector3d d = (a + s * e1 + t * e2).normalized();
      const Eigen::Vector3d d_C = R_CW * d;
      if (!(d_C.z() > 0.0) || std::abs(d_C.x()) > params_.tan_half_x * d_C.z() ||
          std::abs(d_C.y()) > params_.tan_half_y * d_C.z()) {
        continue;  // outside the view
      }
      // Where the ray leaves the region (past it nothing counts); a ray
      // that misses it is not cast.
      const double b = d.dot(to_center);
      const double discriminant = b * b - c2;
      if (discriminant < 0.0) continue;
      const double t_out = b + std::sqrt(discriminant);
      map_.Traverse(origin, origin + t_out * d, [&](long long index, VoxelState state) {
        const bool inside = (map_.Center(index) - params_.center_W).squaredNorm() <= r2;
        if (state == VoxelState::kOccupied) {
          if (inside && map_.OoiAt(index)) ooi.push_back(index);
          return false;
        }
        if (state == VoxelState::kUnknown && inside) unknown.push_back(index);
        return true;
      });
    }
  }
  const auto distinct = [](std::vector<long long>* v) {
    std::sort(v->begin(), v->end());
    return static_cast<int>(std::unique(v->begin(), v->end()) - v->begin());
  };
  MapViewGain gain;
  gain.unknown = distinct(&unknown);
  gain.ooi = distinct(&ooi);
  return gain;
}

}  // namespace unveil
