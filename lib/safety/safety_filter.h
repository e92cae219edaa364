#pragma once
/// @file
/// The safety filter: the commanded camera twist changed as little as
/// possible so that every body of the arm (lib/robot/ur5e_bodies.h) keeps
/// clear of what the robot has seen (lib/safety/voxel_map.h) and its joints
/// of their limits. A velocity damper (Faverjon and Tournassoud; NEO,
/// Haviland and Corke 2021) per body: with d the body's distance to its
/// nearest obstacle voxel within the influence distance d_i,
///   ḋ ≥ −ξ (d − d_s) / (d_i − d_s),
/// ḋ = nᵀ v_c, v_c the velocity of the body's point nearest the voxel,
/// n the unit direction from the voxel to it; v_c = J_c(q) q̇ with
/// q̇ = M(q) V_C, the arm's damped least squares (lib/robot/ur5e.h,
/// JointVelocityMap). Likewise per pair of the arm's bodies that may
/// collide (ḋ = nᵀ(v_a − v_b)), per body and safety plane of the cell (a
/// table's top, known without being seen: ḋ = nᵀ v_c, n the plane's normal,
/// with the map's margin and influence) and per joint near a position
/// limit. The twist
/// V' minimises ‖V' − V_C‖² in the norm ‖v‖² + ρ²‖ω‖² (ρ: rotation_length)
/// under these constraints (lib/safety/projection_qp.h); an infeasible set
/// commands zero; the result is scaled, if need be, to the speed limits.
///
/// A voxel counts as an obstacle point at its centre, half a voxel nearer
/// (the distance to its face). The space the robot has not seen is free,
/// or (UnknownSpace::kBlindZoneOccupied) occupied where it lies in the
/// blind zone of the camera where it took the last cloud: inside its field
/// of view nearer than its minimum depth, where anything would have given
/// no depth. (The zone is the capture's, not the camera's now: a cloud
/// 30-70 ms late, the lens moved sideways since, would otherwise put the
/// unknown space beside the old rays at the lens: with the current pose
/// unveil+ succeeded on 90 % of the held-out vine-noisy scenes, with the
/// capture's on 100 %; docs/collisions.md.)
///
/// UnknownSpace::kUnseenOccupied adds, for the arm's links (the bodies on
/// frames 1-5: what the camera on the flange rarely sees), every voxel the
/// map holds as unseen: never observed by a cloud and never filled by the
/// arm's own bodies (VoxelMap::Sweep). The space within start_clearance of
/// every body at the first filtered step is taken as swept (the cell's
/// operator vouches for it), and each step sweeps the voxels each body
/// overlaps (centres within √3/2 of a voxel of it) once it has moved a
/// quarter voxel. The links then move only through space the camera has
/// seen free or the arm has filled. The bodies on the flange keep the
/// blind-zone rule: they move where the camera looks.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lib/loop/safety.h"
#include "lib/robot/ur5e_bodies.h"
#include "lib/safety/projection_qp.h"
#include "lib/safety/voxel_map.h"

namespace unveil {

enum class UnknownSpace { kFree, kBlindZoneOccupied, kUnseenOccupied };
/// "free", "blind", "unseen" (the flags' and files' spelling).
const char* ToString(UnknownSpace unknown);
std::optional<UnknownSpace> ParseUnknownSpace(const std::string& name);

struct SafetyParams {
  double margin{0.02};          ///< d_s: the clearance every body keeps (m)
  double influence{0.10};       ///< d_i: where a body's constraint starts (m)
  double approach_speed{0.5};   ///< ξ: the approach speed allowed at d_i (m/s)
  double rotation_length{0.1};  ///< ρ: weighs a change of ω against one of v (m)
  /// The unseen space: blind (the default: no collision run of unveil+ on
  /// the held-out vine and vine-dense scenes, against 7 and 9 with free;
  /// unseen has none on the plant families either, where blind has 4 and
  /// 12, but succeeds on 3 and 21 % of them against 14 and 33 %;
  /// docs/collisions.md).
  UnknownSpace unknown{UnknownSpace::kBlindZoneOccupied};
  double blind_depth{0.1};       ///< m: the camera's minimum depth
  double blind_half_fov_x{0.61};  ///< rad: half the field of view (a D435's colour: 70 x 43°)
  double blind_half_fov_y{0.375};
  double start_clearance{0.05};  ///< m: `unseen`: the space around the start's bodies taken as swept
  /// The arm against itself (the pairs of SelfCollisionPairs()): the same
  /// damper on the distance of each pair, with its own margin and reach.
  double self_margin{0.005};      ///< m
  double self_influence{0.05};    ///< m
  double joint_margin{0.05};      ///< rad kept from a position limit
  double joint_influence{0.3};    ///< rad: where a joint's constraint starts
  double joint_speed{1.0};        ///< rad/s allowed toward a limit at joint_influence
  double max_linear_speed{1.0};   ///< m/s: the limits the result is kept to
  double max_angular_speed{3.0};  ///< rad/s
  VoxelMapParams map;
  /// Throws InputError naming the field.
  void Validate() const;
};

class MapSafetyFilter final : public SafetyFilter {
 public:
  MapSafetyFilter(const Ur5eModel& model, std::vector<RobotBody> bodies, const SafetyParams& params,
                  std::vector<SafetyPlane> planes = {});

  void AddCloud(const ClassifiedCloud& cloud) override {
    map_.Insert(cloud);
    capture_X_WC_ = cloud.X_WC;
  }
  /// FilterAt(V_C, robot.joints()); a robot without joints gets V_C.
  Twist Filter(const Twist& V_C, const Robot& robot) override;
  void Record(StepRecord* record) const override;

  /// Sweeps the map at q (the `unseen` policy; nothing otherwise), then
  /// filters V_C there.
  Twist FilterAt(const Twist& V_C, const Joints& q);
  /// The program's constraints at q, on V (not scaled): the bodies' to the
  /// map, the self-collision pairs', the bodies' to the planes, then the
  /// joints'; `map_clearance` gets the smallest body distance to the map.
  std::vector<LinearConstraint> Constraints(const Joints& q, double* map_clearance = nullptr) const;

  const VoxelMap& map() const { return map_; }
  VoxelMap* mutable_map() { return &map_; }
  /// The `unseen` policy's sweep at q (FilterAt's first part).
  void Sweep(const Joints& q);
  const SafetyStep& last() const { return last_; }
  const SafetyParams& params() const { return params_; }

 private:
  Ur5eModel model_;
  std::vector<RobotBody> bodies_;
  std::vector<std::pair<int, int>> self_pairs_;
  std::vector<SafetyPlane> planes_;
  SafetyParams params_;
  VoxelMap map_;
  std::optional<Eigen::Isometry3d> capture_X_WC_;  // the last cloud's camera pose
  std::vector<PlacedBody> swept_;                  // `unseen`: where each body was last swept
  SafetyStep last_;
};

}  // namespace unveil
