#pragma once
/// @file
/// The sensor of the paper's simulation study: analytic visibility in a
/// sphere scene (sim/sphere_scenes.h). The controller is handed the classified points
/// directly (no image): the OOI samples the camera can see and the obstacle
/// points, in the camera frame.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lib/loop/sensor.h"
#include "sim/sphere_scenes.h"
#include "sim/scene_world.h"

namespace unveil {

/// A pinhole camera's field of view, a pyramid about +z of the camera.
struct FieldOfView {
  bool limited{false};          ///< false: everything in front (z > 0) is in view
  double horizontal_deg{70.0};  ///< full angle about the camera's y axis
  double vertical_deg{43.0};    ///< full angle about the camera's x axis
  /// True when `p_C` is in front of the camera and inside the pyramid.
  bool Contains(const Eigen::Vector3d& p_C) const;
  std::string ToString() const;  ///< "70x43" or "none"
};

/// Which obstacle points the controller is given.
enum class ObstacleModel {
  kCenters,  ///< the paper's reading: the m = 5 sphere centres p_o,j
  kSurface,  ///< what a depth camera returns: points on the spheres' visible
             ///< surfaces (front-facing, in view, not hidden by another sphere)
};
std::string ToString(ObstacleModel model);
/// "centers" or "surface"; throws InputError otherwise.
ObstacleModel ParseObstacleModel(const std::string& text);

/// The candidate obstacle points of a scene, in the world.
struct ObstacleCloud {
  std::vector<Eigen::Vector3d> points_W;
  std::vector<Eigen::Vector3d> normals_W;  ///< outward normals (surface model)
  std::vector<int> sphere;  ///< owning sphere, or −1 for a centre (always given)
};
/// kCenters: the sphere centres. kSurface: each sphere of `radius` carries
/// ⌈4πR²/spacing²⌉ Fibonacci-lattice points.
ObstacleCloud MakeObstacleCloud(const SphereScene& scene, ObstacleModel model, double radius,
                                double surface_spacing);

/// What the camera sees of a sphere scene from a pose: the visible OOI
/// samples and the obstacle points, both in the camera frame.
struct Observation {
  Points3 p_ooi_C;
  Points3 p_obstacle_C;
  int visible{0};
};

/// An OOI sample is visible when it is inside the field of view and the
/// segment from the camera to it is not blocked in `world`. The obstacle
/// points given to the controller (which models each as a sphere of radius
/// d_c) are every centre of `cloud`, and those of its surface points that
/// face the camera, are in view and are not hidden by another sphere.
Observation Observe(const SphereScene& scene, const ObstacleCloud& cloud,
                    const SceneWorld& world, const FieldOfView& fov,
                    const Eigen::Isometry3d& X_WC);

/// Observe() behind the sensor interface; the record gets `visible`, and
/// `unveiled` when every OOI sample is visible (the protocol's success).
class PointVisibilitySensor final : public Sensor {
 public:
  /// Keeps references: scene, cloud and world must outlive the sensor.
  PointVisibilitySensor(const SphereScene& scene, const ObstacleCloud& cloud, const SceneWorld& world,
                        const FieldOfView& fov)
      : scene_(scene), cloud_(cloud), world_(world), fov_(fov) {}
  std::optional<ClassifiedCloud> Observe(const Eigen::Isometry3d& X_WC, double t) override;
  void Record(StepRecord* record) const override;
  /// OOI samples visible in the last observation.
  int visible() const { return visible_; }

 private:
  const SphereScene& scene_;
  const ObstacleCloud& cloud_;
  const SceneWorld& world_;
  FieldOfView fov_;
  int visible_{0};
};

}  // namespace unveil
