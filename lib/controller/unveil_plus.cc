#include "lib/controller/unveil_plus.h"

#include <cmath>
#include <limits>

namespace unveil {

std::int64_t OoiMemory::Key(const Eigen::Vector3d& p) const {
  // 21 bits per axis: ±2^20 voxels (±5 km at 5 mm), clamped beyond.
  std::int64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(p[a] / voxel_);
    const double c = std::max(-1048575.0, std::min(1048575.0, f));
    key = key << 21 | ((static_cast<std::int64_t>(c) + 1048576) & 0x1FFFFF);
  }
  return key;
}

Points3 OoiMemory::Hidden(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C) const {
  // The visible points by voxel, in the world frame.
  std::unordered_map<std::int64_t, std::vector<Eigen::Vector3d>> seen;
  for (Eigen::Index i = 0; i < p_ooi_C.cols(); ++i) {
    if (!p_ooi_C.col(i).allFinite()) continue;
    const Eigen::Vector3d p_W = X_WC * Eigen::Vector3d(p_ooi_C.col(i));
    seen[Key(p_W)].push_back(p_W);
  }
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  std::vector<Eigen::Vector3d> hidden;
  for (const auto& [key, voxel] : points_) {
    if (voxel.sightings < sightings_) continue;
    const Eigen::Vector3d& p_W = voxel.p_W;
    bool visible = false;
    for (int dx = -1; dx <= 1 && !visible; ++dx) {
      for (int dy = -1; dy <= 1 && !visible; ++dy) {
        for (int dz = -1; dz <= 1 && !visible; ++dz) {
          const auto found = seen.find(Key(p_W + voxel_ * Eigen::Vector3d(dx, dy, dz)));
          if (found == seen.end()) continue;
          for (const Eigen::Vector3d& q : found->second) visible = visible || (q - p_W).norm() <= voxel_;
        }
      }
    }
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (!visible && p_C.z() > 0.0) hidden.push_back(p_C);
  }
  Points3 out(3, static_cast<Eigen::Index>(hidden.size()));
  for (std::size_t k = 0; k < hidden.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = hidden[k];
  return out;
}

void OoiMemory::Add(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C) {
  ++clouds_;
  for (Eigen::Index i = 0; i < p_ooi_C.cols(); ++i) {
    if (!p_ooi_C.col(i).allFinite()) continue;
    const Eigen::Vector3d p_W = X_WC * Eigen::Vector3d(p_ooi_C.col(i));
    const std::int64_t key = Key(p_W);
    auto found = points_.find(key);
    if (found == points_.end()) {
      if (static_cast<int>(points_.size()) >= max_points_) continue;
      found = points_.emplace(key, Voxel{p_W, 0, 0}).first;
    }
    Voxel& voxel = found->second;
    voxel.p_W = p_W;
    if (voxel.last_cloud == clouds_) continue;  // once per cloud
    voxel.last_cloud = clouds_;
    if (++voxel.sightings == sightings_) ++remembered_;
  }
}

Points3 TrimRays(const Points3& pivots_C, double trim) {
  Points3 trimmed = pivots_C;
  for (Eigen::Index i = 0; i < trimmed.cols(); ++i) {
    const double r = trimmed.col(i).norm();
    if (std::isfinite(r) && r > 2.0 * trim) trimmed.col(i) *= 1.0 - trim / r;
  }
  return trimmed;
}

Twist RollHoldTwist(const Eigen::Matrix3d& R_WC, const Eigen::Vector3d& down_W, double k, double tolerance,
                    double* roll) {
  const Eigen::Vector3d d = R_WC.transpose() * down_W;
  Twist twist = Twist::Zero();
  *roll = 0.0;
  if (std::hypot(d.x(), d.y()) < std::sin(10.0 * M_PI / 180.0) * d.norm()) return twist;
  *roll = std::atan2(d.x(), d.y());
  const double excess = std::max(0.0, std::abs(*roll) - tolerance);
  twist[5] = -k * std::copysign(excess, *roll);
  return twist;
}

Twist ScanTwist(const Eigen::Vector3d& p_r_C, double t, double speed, double period) {
  Twist twist = Twist::Zero();
  if (!(p_r_C.squaredNorm() > 0.0)) return twist;
  const double phi = 2.0 * M_PI * t / period;
  const double growth = std::min(2.0, 1.0 + t / period);
  const Eigen::Vector3d omega = speed * growth * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
  twist.head<3>() = p_r_C.cross(omega);  // S(p_r) ω: p_r stays put in the camera frame
  twist.tail<3>() = omega;
  return twist;
}

Eigen::Vector3d NearestObstaclePoint(const Points3& p_obstacle_C) {
  double nearest = std::numeric_limits<double>::infinity();
  Eigen::Index at = -1;
  for (Eigen::Index j = 0; j < p_obstacle_C.cols(); ++j) {
    const double r = p_obstacle_C.col(j).norm();
    if (std::isfinite(r) && r > 0.0 && r < nearest) {
      nearest = r;
      at = j;
    }
  }
  return at < 0 ? Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity())
                : Eigen::Vector3d(p_obstacle_C.col(at));
}

Twist MarginTwist(const Eigen::Vector3d& nearest_C, double distance, double k) {
  Twist twist = Twist::Zero();
  const double r = nearest_C.norm();
  if (!(r < distance)) return twist;
  twist.head<3>() = -k * (1.0 - r / distance) * (nearest_C / r);
  return twist;
}

}  // namespace unveil
