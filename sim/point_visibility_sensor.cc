#include "sim/point_visibility_sensor.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lib/common/check.h"
#include "lib/loop/step_record.h"

namespace unveil {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

bool FieldOfView::Contains(const Eigen::Vector3d& p_C) const {
  if (!(p_C.z() > 0.0)) return false;
  if (!limited) return true;
  return std::abs(p_C.x()) <= std::tan(0.5 * horizontal_deg * kDegToRad) * p_C.z() &&
         std::abs(p_C.y()) <= std::tan(0.5 * vertical_deg * kDegToRad) * p_C.z();
}

std::string FieldOfView::ToString() const {
  if (!limited) return "none";
  std::ostringstream out;
  out << horizontal_deg << "x" << vertical_deg;
  return out.str();
}

std::string ToString(ObstacleModel model) {
  return model == ObstacleModel::kCenters ? "centers" : "surface";
}

ObstacleModel ParseObstacleModel(const std::string& text) {
  if (text == "centers") return ObstacleModel::kCenters;
  if (text == "surface") return ObstacleModel::kSurface;
  UNVEIL_THROW_UNLESS(false, "--obstacle-points must be 'centers' or 'surface', got '"
                                 << text << "'");
  return ObstacleModel::kCenters;
}

ObstacleCloud MakeObstacleCloud(const SphereScene& scene, ObstacleModel model, double radius,
                                double surface_spacing) {
  ObstacleCloud cloud;
  const auto& centers = scene.obstacle_centers_W;
  if (model == ObstacleModel::kCenters) {
    cloud.points_W = centers;
    cloud.normals_W.assign(centers.size(), Eigen::Vector3d::Zero());
    cloud.sphere.assign(centers.size(), -1);
    return cloud;
  }
  const int count = static_cast<int>(std::ceil(4.0 * M_PI * radius * radius /
                                               (surface_spacing * surface_spacing)));
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t j = 0; j < centers.size(); ++j) {
    for (int i = 0; i < count; ++i) {  // Fibonacci lattice: near-uniform spacing
      const double z = 1.0 - (2.0 * i + 1.0) / count;
      const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double phi = golden_angle * i;
      const Eigen::Vector3d n(ring * std::cos(phi), ring * std::sin(phi), z);
      cloud.points_W.push_back(centers[j] + radius * n);
      cloud.normals_W.push_back(n);
      cloud.sphere.push_back(static_cast<int>(j));
    }
  }
  return cloud;
}

Observation Observe(const SphereScene& scene, const ObstacleCloud& cloud,
                    const SceneWorld& world, const FieldOfView& fov,
                    const Eigen::Isometry3d& X_WC) {
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  const Eigen::Vector3d p_WC = X_WC.translation();
  Observation observation;
  observation.p_ooi_C.resize(3, static_cast<Eigen::Index>(scene.ooi_samples_W.size()));
  for (const Eigen::Vector3d& p_W : scene.ooi_samples_W) {
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (!fov.Contains(p_C) || world.IsSegmentBlocked(p_WC, p_W)) continue;
    observation.p_ooi_C.col(observation.visible++) = p_C;
  }
  observation.p_ooi_C.conservativeResize(3, observation.visible);

  observation.p_obstacle_C.resize(3, static_cast<Eigen::Index>(cloud.points_W.size()));
  Eigen::Index kept = 0;
  for (std::size_t k = 0; k < cloud.points_W.size(); ++k) {
    const Eigen::Vector3d& p_W = cloud.points_W[k];
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (cloud.sphere[k] >= 0) {
      // A surface point is seen when it faces the camera, is in view, and no
      // other sphere is hit first on the ray to it. (For a front-facing
      // point the ray's first contact with its own sphere is the point
      // itself; Bullet's single-precision hit point is only compared by body,
      // since it drifts by millimetres at grazing incidence.)
      if (cloud.normals_W[k].dot(p_WC - p_W) <= 0.0 || !fov.Contains(p_C)) continue;
      const Eigen::Vector3d beyond = p_W + 0.01 * (p_W - p_WC).normalized();
      const std::optional<RayHit> hit = world.CastRay(p_WC, beyond);
      if (hit && hit->body != cloud.sphere[k]) continue;
    }
    observation.p_obstacle_C.col(kept++) = p_C;
  }
  observation.p_obstacle_C.conservativeResize(3, kept);
  return observation;
}

std::optional<ClassifiedCloud> PointVisibilitySensor::Observe(const Eigen::Isometry3d& X_WC, double t) {
  Observation o = unveil::Observe(scene_, cloud_, world_, fov_, X_WC);
  visible_ = o.visible;
  return ClassifiedCloud(t, X_WC, std::move(o.p_ooi_C), std::move(o.p_obstacle_C));
}

void PointVisibilitySensor::Record(StepRecord* record) const {
  record->visible = visible_;
  record->unveiled = visible_ == static_cast<int>(scene_.ooi_samples_W.size());  // the protocol's success
}

}  // namespace unveil
