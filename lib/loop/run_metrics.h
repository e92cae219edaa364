#pragma once
/// @file
/// The figures of a whole servo run, the same for every loop: accumulated
/// step by step from the one record (smallest r̂, saturated steps, largest
/// commanded speeds), and those of the final pose (distance to the ROI
/// centre and θ).

#include <Eigen/Geometry>

namespace unveil {

struct StepRecord;

struct RunMetrics {
  long long steps{0};          ///< control steps accumulated
  double min_r_hat;            ///< smallest r̂ over the run (m), +∞ if none
  long long saturated_steps{0};   ///< steps where a velocity limit acted
  double max_linear_speed{0.0};   ///< largest ‖v‖ commanded (m/s)
  double max_angular_speed{0.0};  ///< largest ‖ω‖ commanded (rad/s)
  RunMetrics();
  void Add(const StepRecord& step);
};

/// Where the camera ended with respect to the ROI.
struct FinalPose {
  double dist_roi{0.0};  ///< ‖p_r‖ (m)
  double theta{0.0};     ///< angle between the optical axis and p_r (rad)
};
FinalPose ComputeFinalPose(const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& roi_center_W);

}  // namespace unveil
