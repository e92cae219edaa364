#include "lib/controller/map_view_scorer.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace unveil {

MapViewScorer::MapViewScorer(const VoxelMap& map, const MapViewParams& params) : map_(map), params_(params) {
  params_.columns = std::max(1, params_.columns);
  rows_ = std::max(1, static_cast<int>(std::lround(params_.columns * params_.tan_half_y /
                                                   std::max(params_.tan_half_x, 1e-9))));
}

MapViewGain MapViewScorer::Gain(const Eigen::Isometry3d& X_WC) const {
  const Eigen::Vector3d origin = X_WC.translation();
  const Eigen::Vector3d to_center = params_.center_W - origin;
  const double r2 = params_.radius * params_.radius;
  const double c2 = to_center.squaredNorm() - r2;
  std::vector<long long> unknown, ooi;
  for (int j = 0; j < rows_; ++j) {
    for (int i = 0; i < params_.columns; ++i) {
      const Eigen::Vector3d d_C((2.0 * (i + 0.5) / params_.columns - 1.0) * params_.tan_half_x,
                                (2.0 * (j + 0.5) / rows_ - 1.0) * params_.tan_half_y, 1.0);
      const Eigen::Vector3d d = X_WC.linear() * d_C.normalized();
      // Where the ray leaves the region: past it nothing counts.
      const double b = d.dot(to_center);
      const double discriminant = b * b - c2;
      if (discriminant < 0.0) continue;
      const double t_out = b + std::sqrt(discriminant);
      if (t_out <= 0.0) continue;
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
