#pragma once
/// @file
/// Small shared types of the controller. Frame notation (Drake's monogram):
/// `p_C` is a point expressed in the camera frame C, `V_C` a body twist
/// [v; ω] of the camera expressed in C. At the ViSP boundary, ViSP's `cMo` is
/// our `X_CO` and a `vpColVector` of 6 is a twist `V_C` = [v; ω].

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace unveil {

/// A twist [v; ω]: linear velocity (m/s) then angular velocity (rad/s).
using Twist = Eigen::Matrix<double, 6, 1>;

/// A set of 3-D points, one per column.
using Points3 = Eigen::Matrix3Xd;

/// The six joint positions (rad) or velocities (rad/s) of a 6-axis arm.
using Joints = Eigen::Matrix<double, 6, 1>;

}  // namespace unveil
