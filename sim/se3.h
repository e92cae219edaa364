#pragma once
/// @file
/// Rigid-body poses and the exponential map, for the kinematic cameras of the
/// simulators. X_WC is the pose of frame C in the world W: p_W = X_WC · p_C.

#include <Eigen/Geometry>

#include "lib/controller/types.h"

namespace unveil {

/// The exponential map of se(3): the displacement X_AB of a frame that moves
/// with the constant body twist `V` = [v; ω] (expressed in its own frame)
/// for `dt` seconds. Closed form (no truncation).
Eigen::Isometry3d ExpSE3(const Twist& V, double dt);

/// Integrates a body twist over one step: X_WC ← X_WC · exp(V_C·dt), then
/// re-orthonormalises the rotation so that long runs do not drift off SO(3).
void IntegrateBodyTwist(const Twist& V_C, double dt, Eigen::Isometry3d* X_WC);

}  // namespace unveil
