#pragma once
/// @file
/// The sensor seam of the servo loop: what is seen from camera pose X_WC at
/// time t, as a classified cloud (OOI points and obstacle points in the
/// camera frame). Implementations: the paper study's analytic visibility
/// (sim/point_visibility_sensor), the ray-cast camera with red segmentation
/// (sim/camera_sensor), recorded frames (lib/replay/recorded_frames); clouds
/// over LCM reach the servo node as messages.

#include <optional>
#include <utility>

#include <Eigen/Geometry>

#include "lib/controller/types.h"

namespace unveil {

struct StepRecord;

/// A classified cloud with where and when it was taken.
struct ClassifiedCloud {
  ClassifiedCloud() = default;
  ClassifiedCloud(double t_in, const Eigen::Isometry3d& X_WC_in, Points3 ooi, Points3 obstacle)
      : t(t_in), X_WC(X_WC_in), ooi_C(std::move(ooi)), obstacle_C(std::move(obstacle)) {}
  double t{0.0};  ///< capture time (s)
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};
  Points3 ooi_C{3, 0};
  Points3 obstacle_C{3, 0};
};

class Sensor {
 public:
  virtual ~Sensor() = default;
  /// The cloud seen from X_WC at time t; nullopt when a recording has no
  /// more input (the run ends there). A live sensor always returns a cloud.
  virtual std::optional<ClassifiedCloud> Observe(const Eigen::Isometry3d& X_WC, double t) = 0;
  /// Adds the sensor's own figures of its last cloud to the record.
  virtual void Record(StepRecord* /*record*/) const {}
};

}  // namespace unveil
