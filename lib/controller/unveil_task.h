#pragma once
/// @file
/// The unveiling controller as a servo task, in the style of ViSP's vpServo:
/// configure it once, feed it each cycle, call computeControlLaw().
///
///   UnveilTask task(UnveilTaskParams::PaperSimulation());
///   // each cloud (e.g. 15 Hz):   task.setPoints(p_ooi_C, p_obstacle_C);
///   // each control cycle (e.g. 500 Hz):
///   task.setRoiCenter(p_r_C);
///   vpColVector V_C = task.computeControlLaw();  // [v; ω] in the camera frame
///
/// Per cycle: u_c = v_c1 + v_c2 (eq. (superimposition)), where v_c1 is
/// recomputed every cycle and v_c2 is recomputed on each setPoints() and held
/// between clouds (sample-and-hold, as in the paper's experiment). u_c is
/// saturated (v_c1 and v_c2 each on its own, then their sum, each time by one
/// factor that keeps the direction), then low-pass filtered, and the filter
/// output is saturated again (a no-op in exact arithmetic: the filter output
/// is a convex combination of saturated twists). unveil+'s roll hold is the
/// exception: it is added to the filter's output, then saturated
/// (UnveilPlusParams::roll).
///
/// Safety rules: the output is always finite and within the limits. When the
/// ROI centre is non-finite, or either input is older than input_timeout (or
/// was never given), the task commands exactly zero, reports why in status(),
/// and resets its filter so that motion restarts smoothly.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <visp3/core/vpColVector.h>

#include "lib/controller/occlusion_field.h"
#include "lib/controller/occlusion_field_fast.h"
#include "lib/controller/region_reaching.h"
#include "lib/controller/servo_controller.h"
#include "lib/controller/types.h"
#include "lib/controller/unveil_plus.h"
#include "lib/controller/view_scorer.h"

namespace unveil {

/// Which controller the task is (`--controller NAME`).
enum class ControllerKind {
  kReach,       ///< `reach`: v_c1 alone, the floor every method must beat
  kPaper,       ///< `paper`: v_c1 + v_c2, the paper's (the default)
  kUnveilPlus,  ///< `unveil+`: the paper's extended where it is blind (UnveilPlusParams)
  kMts,         ///< `mts`: v_c1 + a 3D-Move-to-See-style climb of the visible OOI (MtsParams)
  kNbv,         ///< `nbv`: v_c1 + moves to the best of sampled nearby views, repeated (NbvParams)
};

/// The `mts` baseline (after Lehnert et al., "3D Move to See", IROS 2019):
/// with each cloud, nine views on a 3x3 grid of `spacing` in the camera's
/// image plane around the real one are scored (ViewScorer: the OOI pixels
/// each would see); the gradient of the score is the least-squares plane's
/// slope, g = (Σ i·f_ij, Σ j·f_ij)/(6·spacing), and the camera translates
/// along it at `speed`, while v_c1 keeps it in the ROI and centred. Zero
/// when every view scores the same (nothing to climb: no OOI in any view).
struct MtsParams {
  double spacing{0.03};  ///< m between the grid's views
  double speed{0.1};     ///< m/s along the gradient
  /// Where the UR5e is simulated, each view's score also counts
  /// manipulability_weight·m(q_view)/m(q) (ManipulabilityViewScorer in
  /// sim/ur5e_robot.h): with no OOI pixel in any view, the camera climbs the
  /// arm's manipulability; 0: the OOI pixels alone.
  double manipulability_weight{1.0};  ///< score (OOI pixels) at the current manipulability
};
/// The `nbv` baseline, a local next-best-view planner (after the sampling-
/// based local NBV of Burusa et al. 2024): at a decision, `candidates`
/// camera poses on the sphere about the ROI centre through the camera, in
/// the cap of half-angle `cone` about the camera's direction from it, each
/// looking at the ROI centre with the least roll from the camera's, are
/// scored (ViewScorer) with the current pose; the best, if it beats the
/// current view by more than `min_improvement`, becomes the goal, which the
/// camera translates to, v = min(speed, gain·‖e‖)·e/‖e‖ (e = goal − camera
/// centre), while v_c1 keeps the ROI centred; within `reached` of the goal
/// the next cloud makes the next decision. Once no candidate improves, the
/// planner stops (it has converged).
struct NbvParams {
  int candidates{16};
  double cone{0.52};             ///< rad (30°)
  double speed{0.1};             ///< m/s
  double gain{2.0};              ///< 1/s
  double reached{0.005};         ///< m
  double min_improvement{1.0};   ///< score (OOI pixels)
};

/// Candidate camera poses of nbv (NbvParams): on the sphere about
/// `center_W` through X_WC's centre, in the cap of half-angle `cone` about
/// its direction from the centre (a Fibonacci spiral on the cap), each
/// looking at the centre with the camera's y axis as near X_WC's as can be.
std::vector<Eigen::Isometry3d> NbvCandidates(const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& center_W,
                                             int count, double cone);

/// "reach", "paper", "unveil+", "mts" or "nbv"; nothing for another word.
std::optional<ControllerKind> ParseControllerKind(const std::string& name);
const char* ControllerName(ControllerKind kind);

/// The parts of unveil+ (lib/controller/unveil_plus.h), each of which can be
/// turned off (the ablation). With every part idle (OOI points in view,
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
};

/// Everything the task is configured with. Validate() names a bad field.
struct UnveilTaskParams {
  ControllerKind controller{ControllerKind::kPaper};
  UnveilPlusParams plus;          ///< used by unveil+ only
  MtsParams mts;                  ///< used by mts only
  NbvParams nbv;                  ///< used by nbv only
  RegionReachingParams reaching;  ///< k_p, k_o, r
  OcclusionFieldParams occlusion; ///< d_c, d_0, k and the degenerate-case rules
  double max_linear_speed{1.0};   ///< ‖v‖ limit (m/s)
  double max_angular_speed{3.0};  ///< ‖ω‖ limit (rad/s)
  /// Pole a < 0 (1/s) of the first-order low-pass filter ẏ = a·(y − u),
  /// discretised exactly for a held input: y += (1 − e^{a·T})·(u − y).
  /// −∞ means no filter (y = u).
  double filter_pole{-10.0};
  double control_period{0.002};  ///< time one computeControlLaw() advances (s)
  double input_timeout{0.25};    ///< older inputs are stale (s)

  /// The paper's simulation study: d_c = 0.1, d_0 = 0.3, k = 0.04, k_p = 5,
  /// k_o = 200, r = 3.262, pole −10; limits 10 m/s and 100 rad/s.
  static UnveilTaskParams PaperSimulation();
  /// The paper's UR5e experiment: d_c = 1e-3, d_0 = 0.01, k = 0.05,
  /// k_p = k_o = 5, r = 0.5, pole −2.5, 2 ms cycle; limits 1 m/s, 3 rad/s.
  static UnveilTaskParams PaperExperiment();

  /// Throws InputError naming the first invalid field and its value.
  void Validate() const;
};

/// Why the last computeControlLaw() commanded what it did.
enum class TaskStatus {
  kOk,             ///< normal operation
  kNoRoi,          ///< no ROI centre given yet, or it is stale
  kInvalidRoi,     ///< the last ROI centre was NaN or infinite
  kNoCloud,        ///< no classified cloud given yet, or it is stale
  kInvalidCloud,   ///< the last cloud gave a non-finite v_c2 (never seen; guarded)
};
std::string ToString(TaskStatus status);

/// What a monitor wants to see each cycle.
struct UnveilDiagnostics {
  TaskStatus status{TaskStatus::kNoRoi};
  double theta{0.0};   ///< θ (rad)
  double f{0.0};       ///< f(p_r) (m²)
  int n{0};            ///< OOI points used by the held v_c2
  int m{0};            ///< obstacle points used by the held v_c2
  int skipped_ooi{0};
  int skipped_obstacle{0};
  int active_pairs{0};
  int inside_pairs{0};
  double min_r_hat{0.0};  ///< +∞ when no ray passes an obstacle
  double nearest_obstacle{std::numeric_limits<double>::infinity()};  ///< ‖p_o‖ of the nearest obstacle point (m)
  std::vector<double> omega_norm;  ///< each pivot's ‖ω_i‖
  // unveil+ only:
  int remembered{0};      ///< OOI points remembered (a)
  int hidden_pivots{0};   ///< of them, hidden in the last cloud and used as pivots
  bool searching{false};  ///< the scan (b) is on; nbv: moving to a goal
  double roll{0.0};       ///< roll from the reference (rad) (c)
  double saturation_scale{1.0};    ///< smallest factor applied (1 = not saturated)
  double cloud_age{0.0};           ///< age of the held v_c2 (s)
};

/// The servo task: v_c1 plus the controller's second term, which is
/// nothing (`reach`), v_c2 (`paper`), or v_c2 over the visible and the
/// remembered hidden OOI points (or the search's virtual pivot), plus the
/// roll hold and the margin (`unveil+`); the same saturation, filter and
/// safety rules for all.
class UnveilTask final : public ServoController {
 public:
  explicit UnveilTask(const UnveilTaskParams& params);

  const UnveilTaskParams& params() const { return params_; }

  /// Sets the ROI centre p_r in the camera frame; call every control cycle.
  void setRoiCenter(const Eigen::Vector3d& p_r_C) override;
  /// Sets the current classified cloud (camera frame, one point per column)
  /// and recomputes v_c2, which is then held until the next call.
  void setPoints(const Points3& p_ooi_C, const Points3& p_obstacle_C) override;
  /// unveil+ keeps the cloud's OOI points in the world frame through X_WC.
  void setPointsAt(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C, const Points3& p_obstacle_C) override;
  /// unveil+ holds the roll from the first pose given.
  void setCameraPose(const Eigen::Isometry3d& X_WC) override;
  /// The views `mts` and `nbv` score (not owned; required by them, unused by the others).
  void setViewScorer(const ViewScorer* scorer) { scorer_ = scorer; }

  /// Advances one control period and returns the camera-frame twist [v; ω].
  vpColVector computeControlLaw() override;

  /// The same twist as an Eigen vector (the last computeControlLaw()).
  const Twist& twist() const override { return output_; }
  const Twist& v_c1() const override { return v_c1_; }
  const Twist& v_c2() const override { return v_c2_; }
  /// u_c = v_c1 + v_c2 before saturation and filtering.
  const Twist& u_c() const { return u_c_; }
  const UnveilDiagnostics& diagnostics() const override { return diagnostics_; }
  TaskStatus status() const { return diagnostics_.status; }

  /// Forgets every input and the filter state.
  void reset();

 private:
  Twist Saturate(const Twist& twist, double* scale) const;
  void CommandZero(TaskStatus why);

  UnveilTaskParams params_;
  double filter_alpha_{1.0};  // 1 − exp(a·T)

  Eigen::Vector3d p_r_C_{Eigen::Vector3d::Zero()};
  bool roi_valid_{false};
  double roi_age_{0.0};
  bool have_roi_{false};
  bool have_cloud_{false};
  bool cloud_valid_{true};
  double cloud_age_{0.0};

  Twist v_c1_{Twist::Zero()};
  Twist held_{Twist::Zero()};  // the second term computed with the last cloud
  Twist v_c2_{Twist::Zero()};  // the second term this cycle: held_ (+ unveil+'s roll hold)
  Twist u_c_{Twist::Zero()};
  Twist filtered_{Twist::Zero()};
  Twist output_{Twist::Zero()};
  UnveilDiagnostics diagnostics_;
  OcclusionFieldWorkspace occlusion_workspace_;  // the fast v_c2's storage, reused per cloud
  // unveil+:
  OoiMemory memory_;
  bool have_pose_{false}, have_roll_reference_{false};
  bool seen_{false};         // an OOI point was in the last cloud, or is remembered
  double search_time_{0.0};  // s of scan so far
  Eigen::Isometry3d X_WC_{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d down_W_{Eigen::Vector3d::UnitY()};  // the camera's y axis at the reference
  const ViewScorer* scorer_{nullptr};  // mts, nbv
  // nbv:
  std::optional<Eigen::Vector3d> goal_W_;  // where the camera goes
  bool converged_{false};                  // no candidate improved
};

/// Scales `twist` by one factor s ∈ (0, 1] so that ‖v‖ ≤ max_linear and
/// ‖ω‖ ≤ max_angular, keeping its direction; returns s through `scale`.
Twist SaturateTwist(const Twist& twist, double max_linear, double max_angular,
                    double* scale = nullptr);

}  // namespace unveil
