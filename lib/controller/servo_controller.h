#pragma once
/// @file
/// The controller seam of the servo loop, shaped like ViSP's vpServo: set
/// the ROI centre every control cycle, set the classified points when a
/// cloud arrives, call computeControlLaw(), read the camera-frame twist and
/// the diagnostics. `paper` (UnveilTask: v_c1 + v_c2) is one implementation;
/// baselines and extensions are others, and the loop does not change.

#include <Eigen/Geometry>
#include <visp3/core/vpColVector.h>

#include "lib/controller/types.h"

namespace unveil {

struct UnveilDiagnostics;

class ServoController {
 public:
  virtual ~ServoController() = default;
  /// The ROI centre p_r in the camera frame (every cycle).
  virtual void setRoiCenter(const Eigen::Vector3d& p_r_C) = 0;
  /// The classified cloud (camera frame, one point per column), when one arrives.
  virtual void setPoints(const Points3& p_ooi_C, const Points3& p_obstacle_C) = 0;
  /// The same, with the camera pose (world frame) the cloud was taken from,
  /// for a controller that keeps what it saw (unveil+). The loops call this
  /// one; the default forgets the pose.
  virtual void setPointsAt(const Eigen::Isometry3d& /*X_WC*/, const Points3& p_ooi_C, const Points3& p_obstacle_C) {
    setPoints(p_ooi_C, p_obstacle_C);
  }
  /// The camera pose now (world frame), every cycle before
  /// computeControlLaw() when the loop knows it; the default ignores it.
  virtual void setCameraPose(const Eigen::Isometry3d& /*X_WC*/) {}
  /// Advances one control period; returns the camera-frame twist [v; ω].
  virtual vpColVector computeControlLaw() = 0;
  /// The last computeControlLaw()'s twist, finite and within the limits.
  virtual const Twist& twist() const = 0;
  /// Its two parts: reaching (v_c1) and the rest (the paper's v_c2; another
  /// controller's own term, or zero).
  virtual const Twist& v_c1() const = 0;
  virtual const Twist& v_c2() const = 0;
  virtual const UnveilDiagnostics& diagnostics() const = 0;
};

}  // namespace unveil
