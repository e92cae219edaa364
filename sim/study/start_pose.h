#pragma once
/// @file
/// A run's start pose drawn around the ROI: the camera at a distance in
/// [distance_min, distance_max] from the ROI's centre, along a direction
/// within angle_max of `direction` (from the centre toward the camera; by
/// default toward the scene's own start camera), looking at the centre with
/// turned from the scene's start camera by the least rotation that aims it
/// there (the start's roll kept); the UR5e's joints for it by inverse
/// kinematics from the scene's start joints. A pose is drawn again (up to
/// `tries` times) while the arm cannot reach it, a body of the arm
/// (sim/scene_collision.h's ContactAt) touches the scene, a leaf included,
/// or the arm itself, the surface at the image's centre is nearer than 5 cm
/// (the camera inside the plant), the OOI is out of view, or it shows more
/// than visible_max of its unoccluded pixels: the start view has the target
/// partly or wholly hidden, as the study asks.

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "sim/scene_file.h"

namespace unveil {

struct StartPoseRange {
  double distance_min{0.45}, distance_max{0.70};  ///< m, camera to the ROI's centre
  double angle_max_deg{30.0};
  std::optional<Eigen::Vector3d> direction;  ///< world; unset: toward the scene's start camera
  double visible_max{0.9};  ///< the OOI's visible fraction at the start, at most
  int tries{40};
  void Validate() const;
};

/// What DrawStartPose() found.
struct DrawnStart {
  Joints q;
  double visible_fraction{0.0};  ///< the OOI pixels seen over those unoccluded, at the start
  int tries{0};                  ///< poses drawn
};

/// Run `seed`'s start. Throws InputError naming the scene when no pose of
/// `tries` meets the range (unreachable, in contact, or the OOI never
/// hidden enough).
DrawnStart DrawStartPose(const SceneDescription& scene, const StartPoseRange& range, std::uint64_t seed);

}  // namespace unveil
