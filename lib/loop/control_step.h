#pragma once
/// @file
/// The one control step of the servo, which the in-process loop
/// (RunServoLoop) and the servo as an LCM node (ServoNode) both call: a
/// cloud, when one arrives, goes to the controller with the pose it was
/// taken from; each cycle the ROI centre in the camera frame, p_r = X_CW
/// p_r,W, and the camera pose go to the controller, its law is computed, the
/// step's record gets the controller's part, and the settle detector is fed
/// (a step that commands zero for a reason is never quiet).

#include <Eigen/Geometry>

#include "lib/controller/servo_controller.h"
#include "lib/loop/sensor.h"
#include "lib/loop/settle_detector.h"
#include "lib/loop/step_record.h"

namespace unveil {

/// The servo's defaults, written once: the control period of the paper's
/// experiment (500 Hz), the camera's rate, and the settling rule.
inline constexpr double kControlPeriod = 0.002;    ///< s
inline constexpr double kCameraRate = 15.0;        ///< Hz
inline constexpr double kSettleThreshold = 2e-3;   ///< ‖V_C‖ (m/s and rad/s in one 6-vector)
inline constexpr double kSettleHold = 1.0;         ///< s

class ControlStep {
 public:
  /// `roi_center_W`: the ROI centre in the world; settled once ‖V_C‖ has
  /// stayed below `settle_threshold` for `settle_hold` s of control periods.
  ControlStep(const Eigen::Vector3d& roi_center_W, double settle_threshold, double settle_hold,
              double control_period);

  /// A cloud arrived: its points go to the controller with its pose.
  static void TakeCloud(const ClassifiedCloud& cloud, ServoController* controller);
  /// Control step `step` at camera pose X_WC: the controller's command
  /// (controller->twist()), its part of `record` (and dist_roi; nullptr:
  /// no record), and, with `judge`, the settle detector fed. Returns true
  /// while settled.
  bool Command(long long step, const Eigen::Isometry3d& X_WC, ServoController* controller, StepRecord* record,
               bool judge = true);

  const SettleDetector& settle() const { return settle_; }
  /// p_r of the last Command() (camera frame).
  const Eigen::Vector3d& p_r_C() const { return p_r_C_; }

 private:
  Eigen::Vector3d roi_center_W_;
  SettleDetector settle_;
  Eigen::Vector3d p_r_C_{Eigen::Vector3d::Zero()};
};

}  // namespace unveil
