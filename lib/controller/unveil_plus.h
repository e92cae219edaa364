#pragma once
/// @file
/// `unveil+`, the paper's controller extended where it is blind
/// (docs/controllers.md), and its parts:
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
#include <vector>

#include <Eigen/Geometry>

#include "lib/common/yaml_fields.h"
#include "lib/controller/types.h"

namespace unveil {

struct ControllerEntry;

/// The parts of unveil+, each of which can be turned off (the ablation:
/// `--controller unveil+-PART`). With every part idle (OOI points in view,
/// none remembered hidden, the roll at its reference, no obstacle within the
/// margin) unveil+ gives the paper's twist.
struct UnveilPlusParams {
  /// (a) OOI points seen earlier stay pivots while hidden, held in the
  /// world frame (one per voxel of memory_voxel; a remembered point is seen
  /// again when a visible one lies within a voxel of it).
  bool memory{true};
  double memory_voxel{0.005};  ///< m
  /// A voxel is remembered once seen in this many clouds (a false OOI blob
  /// of the segmentation, there for one frame, is not).
  int memory_sightings{3};
  /// (b) Nothing of the OOI seen yet (no visible or remembered point): a
  /// scan about the ROI centre p_r, [S(p_r)·ω; ω] (p_r stays fixed in the
  /// image, so v_c1's centring is undisturbed), with ω in the image plane
  /// turning once per search_period and growing from search_speed by that
  /// much per period, up to twice it: the camera spirals out round the ROI
  /// centre until an OOI point appears.
  bool search{true};
  double search_speed{0.6};   ///< rad/s, at the start of the scan
  double search_period{3.0};  ///< s
  /// (c) The camera's roll held within roll_tolerance of its first pose's
  /// by ω_z = −k_roll·sign(φ)·max(0, |φ| − roll_tolerance) (a tolerance, so
  /// that a small roll does not keep the camera from settling), which
  /// replaces the ω_z of the other terms of v_c2 (a roll moves no ray from
  /// the camera centre: the unveiling does not need it) and is added after
  /// the saturation of the parts and the filter (neither a barrier spike's
  /// scaling nor the filter's lag holds it back).
  bool roll{true};
  double k_roll{4.0};             ///< 1/s
  double roll_tolerance{0.035};   ///< rad (2°)
  /// (d) Away from the obstacle point nearest the camera when nearer than
  /// margin_distance: v = −k_margin·(1 − ‖p‖/margin_distance)·p/‖p‖.
  bool margin{true};
  double margin_distance{0.2};  ///< m
  double k_margin{0.5};         ///< m/s
  /// (e) Each pivot's ray ends trim_distance before its OOI point
  /// (TrimRays()): obstacle points within about that of an OOI point, such
  /// as its own pixels the segmentation missed (labelled obstacle) or
  /// flying pixels at its rim, no longer act as its occluders; a leaf
  /// farther in front still does.
  bool trim{true};
  double trim_distance{0.02};  ///< m

  /// The task file's fields (plus_memory, plus_memory_voxel, ...).
  std::vector<YamlField> Fields();
  /// Throws InputError naming the first invalid field.
  void Validate() const;
};

/// unveil+'s registry entry (lib/controller/registry.h).
ControllerEntry UnveilPlusEntry();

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

/// The camera's roll φ from the reference at which `down_W` (the camera's
/// y axis then) points down the image: the angle of down_W in the image
/// plane from the camera's y axis, atan2(d_x, d_y) with d = R_WCᵀ·down_W;
/// 0 when the optical axis is within 10° of down_W (no roll to speak of).
double RollAngle(const Eigen::Matrix3d& R_WC, const Eigen::Vector3d& down_W);

/// The camera-frame twist [0; ω_z e_z] that turns the camera about its
/// optical axis back towards the roll at which `down_W` (the camera's y axis
/// at the reference) points down the image: ω_z = −k·sign(φ)·max(0, |φ| −
/// tolerance), φ = RollAngle(), returned through `roll`.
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
