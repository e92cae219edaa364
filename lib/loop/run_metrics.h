#pragma once
/// @file
/// The figures of a whole servo run, the same for every loop: accumulated
/// step by step from the one record (smallest r̂, saturated steps, largest
/// commanded speeds), and those of the final pose (distance to the ROI
/// centre and θ).

#include <optional>

#include <Eigen/Geometry>

#include "lib/loop/contact.h"

namespace unveil {

struct StepRecord;

struct RunMetrics {
  long long steps{0};          ///< control steps accumulated
  double min_r_hat;            ///< smallest r̂ over the run (m), +∞ if none
  long long saturated_steps{0};   ///< steps where a velocity limit acted
  double max_linear_speed{0.0};   ///< largest ‖v‖ commanded (m/s)
  double max_angular_speed{0.0};  ///< largest ‖ω‖ commanded (rad/s)
  double path_length{0.0};        ///< distance the camera centre travelled (m)
  /// Largest roll of the camera about its optical axis from its first pose
  /// (rad; the angle of the first pose's image "down" in the image, 0 while
  /// the optical axis is within 10° of it).
  double max_roll_change{0.0};
  double nearest_obstacle;  ///< nearest obstacle point any cloud showed (m), +∞ if none
  /// The first time a step's record said `unveiled` (s); none if never, or
  /// if the sensor does not know.
  std::optional<double> time_to_unveil;
  /// Steps where the arm held a joint at its position limit; none without an arm.
  std::optional<long long> joint_limit_steps;
  /// The collision accounting, where the robot gives it (StepRecord::contact).
  std::optional<CollisionMetrics> collisions;
  /// With a safety filter: the steps where it changed the controller's
  /// twist, and where it found no safe twist (and commanded zero).
  std::optional<long long> safety_changed_steps, safety_infeasible_steps;
  RunMetrics();
  void Add(const StepRecord& step);

 private:
  bool have_first_{false};
  Eigen::Vector3d first_down_W_{Eigen::Vector3d::UnitY()};
  Eigen::Vector3d last_position_{Eigen::Vector3d::Zero()};
};

/// Where the camera ended with respect to the ROI.
struct FinalPose {
  double dist_roi{0.0};  ///< ‖p_r‖ (m)
  double theta{0.0};     ///< angle between the optical axis and p_r (rad)
};
FinalPose ComputeFinalPose(const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& roi_center_W);

}  // namespace unveil
