#pragma once
/// @file
/// Eye-in-hand calibration: the camera's mount on the flange, X_EC, from
/// pairs of the flange's pose in the arm's base, X_BE (the robot's
/// forward kinematics), and a fixed target's pose in the camera, X_CT (a
/// detected AprilTag or chessboard). Each pair gives the target in the
/// base as X_BT = X_BE X_EC X_CT; the target does not move, so the right
/// mount makes every pair give the same X_BT. ViSP's
/// vpHandEyeCalibration solves AX = XB (Tsai and Lenz's rotation, then a
/// least-squares translation, refined by virtual visual servoing); at the
/// ViSP boundary its rMe is X_BE, cMo is X_CT and eMc is X_EC.
///
/// The residuals judge a mount, the solved one or one read from a file:
/// how far each pair's X_BT lies from their mean (its translation and
/// rotation), so that a mount that is off by a few millimetres or a
/// fraction of a degree shows as a spread of X_BT of about that size.

#include <vector>

#include <Eigen/Geometry>

namespace unveil {

struct HandEyePair {
  Eigen::Isometry3d X_BE;  ///< the flange in the arm's base
  Eigen::Isometry3d X_CT;  ///< the target in the camera
};

/// How consistently a mount places the target (m, rad).
struct HandEyeResiduals {
  Eigen::Isometry3d X_BT{Eigen::Isometry3d::Identity()};  ///< the target in the base: the pairs' mean
  double translation_rms{0.0};  ///< of ‖t_BT,i − t_BT‖
  double translation_max{0.0};
  double rotation_rms{0.0};     ///< of the angle of R_BTᵀ R_BT,i
  double rotation_max{0.0};
  std::vector<double> translation, rotation;  ///< each pair's, in order
};

/// The residuals of mount X_EC over `pairs` (at least one).
HandEyeResiduals MountResiduals(const std::vector<HandEyePair>& pairs, const Eigen::Isometry3d& X_EC);

struct HandEyeResult {
  Eigen::Isometry3d X_EC{Eigen::Isometry3d::Identity()};
  HandEyeResiduals residuals;
};

/// The mount from at least 3 pairs whose flange motions turn about at least
/// two distinct axes; throws InputError naming what is missing otherwise
/// (too few pairs, or motions that do not determine the mount).
HandEyeResult CalibrateHandEye(const std::vector<HandEyePair>& pairs);

}  // namespace unveil
