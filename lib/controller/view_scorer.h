#pragma once
/// @file
/// What a candidate camera pose would show of the OOI: the score that the
/// `mts` baseline climbs and `nbv` maximises. In simulation a render of the
/// scene from that pose (RenderedViewScorer, sim/camera_sensor.h); on a real
/// robot it would come from the cameras of an array around the real one (3D
/// Move to See) or from an occupancy map.

#include <Eigen/Geometry>

namespace unveil {

class ViewScorer {
 public:
  virtual ~ViewScorer() = default;
  /// The OOI pixels seen from camera pose X_WC (world frame).
  virtual double Score(const Eigen::Isometry3d& X_WC) const = 0;
};

}  // namespace unveil
