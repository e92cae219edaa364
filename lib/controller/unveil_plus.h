#pragma once
/// @file
/// The parts of `unveil+`, the paper's controller extended where it is blind
/// (UnveilTask with ControllerKind::kUnveilPlus; README "unveil+"):
///   (a) OoiMemory: the OOI points seen, held in the world frame through the
///       known camera motion, so that one hidden later still acts as a pivot;
///   (b) ScanTwist(): nothing of the OOI seen yet, the camera spirals out
///       round the ROI centre, keeping it in the image centre;
///   (c) RollHoldTwist(): a rotation about the optical axis back to the
///       start roll, which changes no ray from the camera centre and so
///       cannot undo what v_c2 unveils;
///   (d) MarginTwist(): a push away from an obstacle point nearer to the
///       camera than a margin;
///   (e) TrimRays(): each ray ends a little before its OOI point, so that
///       obstacle points on the OOI's own rim (its missed pixels, flying
///       pixels) do not act as occluders of it.

#include <cstdint>
#include <unordered_map>

#include <Eigen/Geometry>

#include "lib/controller/types.h"

namespace unveil {

/// The OOI points seen so far, one per cubic voxel (the last position seen
/// in it), in the world frame. A voxel is remembered once it has been seen
/// in `sightings` clouds (1: at once): a segmentation's false OOI blob,
/// which is not there frame after frame, is not.
class OoiMemory {
 public:
  OoiMemory(double voxel, int max_points, int sightings = 1)
      : voxel_(voxel), max_points_(max_points), sightings_(sightings) {}
  void Clear() {
    points_.clear();
    remembered_ = 0;
    clouds_ = 0;
  }
  /// The voxels remembered (seen in `sightings` clouds).
  int size() const { return remembered_; }

  /// The remembered points that the cloud taken from X_WC does not show:
  /// no visible OOI point (p_ooi_C, its camera frame) within one voxel of
  /// them. In that camera frame, those in front of the camera only.
  Points3 Hidden(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C) const;
  /// Counts a sighting of the voxel of each of the cloud's visible OOI
  /// points (finite ones; one per voxel and cloud), for at most max_points
  /// voxels.
  void Add(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C);

 private:
  struct Voxel {
    Eigen::Vector3d p_W;
    int sightings{0};
    std::uint64_t last_cloud{0};
  };
  std::int64_t Key(const Eigen::Vector3d& p) const;
  double voxel_;
  int max_points_;
  int sightings_;
  int remembered_{0};
  std::uint64_t clouds_{0};
  std::unordered_map<std::int64_t, Voxel> points_;
};

/// unveil+'s (e): each pivot moved `trim` towards the camera centre,
/// p·(1 − trim/‖p‖) (one nearer than 2·trim is kept as it is), so that its
/// ray ends before the OOI's own rim.
Points3 TrimRays(const Points3& pivots_C, double trim);

/// The camera-frame twist [0; ω_z e_z] that turns the camera about its
/// optical axis back towards the roll at which `down_W` (the camera's y axis
/// at the reference) points down the image: ω_z = −k·sign(φ)·max(0, |φ| −
/// tolerance), with φ the angle of down_W in the image plane from the
/// camera's y axis (atan2(d_x, d_y), d = R_WCᵀ·down_W). Zero when the
/// optical axis is within 10° of down_W (no roll to speak of). φ is returned
/// through `roll` (0 then).
Twist RollHoldTwist(const Eigen::Matrix3d& R_WC, const Eigen::Vector3d& down_W, double k, double tolerance,
                    double* roll);

/// The scan at `t` s into it: [S(p_r)·ω; ω], ω = s(t)·(cos φ, sin φ, 0) in
/// the camera frame with φ = 2π·t/period and s(t) = speed·min(2, 1 + t/period):
/// a rotation about the ROI centre p_r_C (fixed in the camera frame), whose
/// axis turns in the image plane, so that the camera circles the ROI centre
/// on ever wider loops. Zero for p_r_C = 0.
Twist ScanTwist(const Eigen::Vector3d& p_r_C, double t, double speed, double period);

/// The (finite, non-zero) obstacle point nearest the camera centre; +∞ in
/// every coordinate if none.
Eigen::Vector3d NearestObstaclePoint(const Points3& p_obstacle_C);

/// The camera-frame translation away from `nearest_C`, the obstacle point
/// nearest to the camera centre, when it is nearer than `distance`:
/// v = −k·(1 − ‖p‖/distance)·p/‖p‖.
Twist MarginTwist(const Eigen::Vector3d& nearest_C, double distance, double k);

}  // namespace unveil
