#pragma once
/// @file
/// The one per-step record of a servo run, whichever loop produced it (the
/// simulation study, the vine experiment, the file replay, the LCM nodes),
/// and its field table: every per-step CSV of unveil is a selection of these
/// columns, written by the one field-table writer (lib/common/field_table.h).
/// A field a run does not have (the joints of a free camera, the input file
/// of a live run) is missing, and written as such.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lib/common/field_table.h"
#include "lib/controller/servo_controller.h"
#include "lib/controller/types.h"
#include "lib/controller/unveil_task.h"
#include "lib/loop/contact.h"
#include "lib/loop/safety.h"

namespace unveil {

/// What the arm made of one twist command (where there is an arm).
struct ArmStep {
  Joints q{Joints::Zero()};  ///< joint positions at the step, before it moves (rad)
  double sigma_min{0.0};     ///< smallest singular value of the camera Jacobian
  double joint_speed_scale{1.0};  ///< factor applied for the joint speed limit (1 = none)
  bool at_position_limit{false};  ///< a joint was held at its limit
};

struct StepRecord {
  long long step{0};
  double t{0.0};  ///< s
  /// The camera in the world at the step (a replay's camera does not move:
  /// the identity).
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};
  double dist_roi{0.0};  ///< ‖p_r‖ (m)
  bool new_frame{false};  ///< a cloud arrived at this step
  /// The next step takes a new frame: the last cycle on this step's cloud.
  bool frame_period_ends{false};
  // The controller: what it commanded and why.
  Twist twist{Twist::Zero()};
  Twist v_c1{Twist::Zero()}, v_c2{Twist::Zero()};
  UnveilDiagnostics diagnostics;
  // The robot, when it has joints.
  std::optional<ArmStep> arm;
  /// A simulated robot's clearances to the scene and to itself (before the
  /// step's motion).
  std::optional<ContactStep> contact;
  /// The safety filter's step, when there is one (its twist is the one
  /// commanded; `twist` above is the controller's).
  std::optional<SafetyStep> safety;
  // The sensor's own figures, where it has them.
  std::optional<int> visible;           ///< paper study: OOI samples visible
  std::optional<int> visible_ooi_px;    ///< camera: ground-truth OOI pixels of the last frame
  std::optional<int> segmented_ooi_px;  ///< camera: OOI pixels the segmentation found
  std::optional<int> unoccluded_ooi_px;  ///< camera: OOI pixels of the same view with nothing in front
  /// A simulated sensor, which knows the ground truth: the protocol's
  /// success criterion holds for the last view (the OOI is unveiled).
  std::optional<bool> unveiled;
  // Recorded input (replay).
  std::optional<int> frame;  ///< position of the input in name order
  std::optional<std::string> file;
};

/// The controller's part of the record: its twist, v_c1, v_c2 and diagnostics.
void RecordController(const ServoController& controller, StepRecord* record);

/// Every column a per-step CSV may have: t (s), step, the camera pose (px,
/// py, pz in m; qw, qx, qy, qz), q1..q6 (rad), n_ooi, n_obstacle,
/// active_pairs, min_r_hat (m), theta (rad), f (m²), dist_roi (m), the twist
/// vx, vy, vz (m/s), wx, wy, wz (rad/s) and its parts v_c1_* (reaching) and
/// v_c2_* (the controller's own term: the paper's v_c2 for paper and
/// unveil+, mts's climb, nbv's motion to its goal, zero for reach),
/// saturation_scale, cloud_age (s), status, new_frame, visible,
/// visible_ooi_px, segmented_ooi_px, unoccluded_ooi_px, unveiled, sigma_min, joint_speed_scale,
/// at_position_limit, clearance_leaf, clearance_rigid, clearance_fruit,
/// clearance_ooi, clearance_env, clearance_self (m: the smallest signed
/// clearance of the robot's bodies, lib/loop/contact.h; missing without the
/// accounting), the safety filter's commanded twist safe_vx .. safe_wz,
/// safety_constraints, safety_active, safety_map_clearance (m),
/// safety_changed, safety_feasible (missing without a filter), frame, file.
const FieldTable<StepRecord>& StepFields();

/// The columns of each per-step output.
/// run.csv of an experiment (in one process or over LCM).
std::vector<std::string> RunCsvColumns();
/// A study scene's trajectory (unveil-study --trajectories): the paper's
/// protocols.
std::vector<std::string> TrajectoryCsvColumns();
/// A closed-loop study scene's trajectory (unveil-study --trajectories on
/// the vine and plant protocols): run.csv's columns, then the twist's two
/// terms before saturation (v_c1_*, v_c2_*), the saturation's factor, and
/// the frame's unoccluded OOI pixels and the 95 % rule's verdict.
std::vector<std::string> ClosedLoopTrajectoryColumns();
/// A replay's CSV, one row per cloud.
std::vector<std::string> ReplayCsvColumns();

/// The columns of `columns` from StepFields(), then one per own diagnostic
/// of `controller` (Controller::Diagnostics(): its names and units, from a
/// controller made with its registered defaults; a record without the value
/// leaves the cell missing). Throws std::logic_error for an own name that is
/// also a column (a programming error).
FieldTable<StepRecord> StepFieldsWithOwn(const std::vector<std::string>& columns, const std::string& controller);

}  // namespace unveil
