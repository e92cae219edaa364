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
/// recomputed every cycle and v_c2 is the controller's term
/// (lib/controller/controller.h: the paper's v_c2 for `paper`), recomputed on
/// each setPoints() and held between clouds (sample-and-hold, as in the
/// paper's experiment), plus its per-cycle part. u_c is saturated (v_c1 and
/// v_c2 each on its own, then their sum, each time by one factor that keeps
/// the direction), then low-pass filtered, and the filter output is
/// saturated again (a no-op in exact arithmetic: the filter output is a
/// convex combination of saturated twists). A controller's after-filter
/// term (unveil+'s roll hold) is added to the filter's output, then
/// saturated.
///
/// Safety rules: the output is always finite and within the limits. When the
/// ROI centre is non-finite, or either input is older than input_timeout (or
/// was never given), the task commands exactly zero, reports why in status(),
/// and resets its filter so that motion restarts smoothly.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <visp3/core/vpColVector.h>

#include "lib/controller/controller.h"
#include "lib/controller/occlusion_field.h"
#include "lib/controller/occlusion_field_fast.h"
#include "lib/controller/region_reaching.h"
#include "lib/controller/registry.h"
#include "lib/controller/servo_controller.h"
#include "lib/controller/types.h"
#include "lib/controller/view_scorer.h"

namespace unveil {

/// Everything the task is configured with. Validate() names a bad field.
struct UnveilTaskParams {
  /// The controller's name in the registry (lib/controller/registry.h).
  std::string controller{"paper"};
  /// Every controller's own parameters (each its registered defaults until
  /// set): `own.Of<UnveilPlusParams>("unveil+").memory = false`.
  ControllerParamSet own;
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
  double saturation_scale{1.0};    ///< smallest factor applied (1 = not saturated)
  double cloud_age{0.0};           ///< age of the held v_c2 (s)
  /// The controller's own diagnostics, named (Controller::Diagnostics()).
  std::vector<DiagnosticValue> own;
  /// The own value named `name`; std::out_of_range if the controller has none.
  double Own(const std::string& name) const;
};

/// The servo task: the shell every controller shares. v_c1 plus the
/// controller's own term (Controller, from the registry by
/// params.controller), the same input ageing, saturation, filter and
/// safety rules for all.
class UnveilTask final : public ServoController {
 public:
  /// Throws InputError for invalid parameters or an unknown controller.
  explicit UnveilTask(const UnveilTaskParams& params);

  const UnveilTaskParams& params() const { return params_; }

  /// Sets the ROI centre p_r in the camera frame; call every control cycle.
  void setRoiCenter(const Eigen::Vector3d& p_r_C) override;
  /// Sets the current classified cloud (camera frame, one point per column)
  /// and recomputes the controller's term, which is then held until the
  /// next call. The cloud is taken as seen from the latest pose given to
  /// setCameraPose(), or, when none was ever given, from the world origin
  /// (X_WC = identity): a controller that keeps what it saw in the world
  /// frame (unveil+'s memory) then keeps it in that frame, which holds for a
  /// camera that does not move. Where the cloud's pose is known, call
  /// setPointsAt().
  void setPoints(const Points3& p_ooi_C, const Points3& p_obstacle_C) override;
  /// The same, with the camera pose the cloud was taken from.
  void setPointsAt(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C, const Points3& p_obstacle_C) override;
  /// The camera pose now (unveil+ holds the roll from the first given).
  void setCameraPose(const Eigen::Isometry3d& X_WC) override;
  /// The views a controller that scores views (mts, nbv) scores (not owned;
  /// required by them, unused by the others).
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
  std::unique_ptr<Controller> controller_;
  double filter_alpha_{1.0};  // 1 − exp(a·T)
  long long timeout_cycles_{0};  // input_timeout in whole control periods

  Eigen::Vector3d p_r_C_{Eigen::Vector3d::Zero()};
  bool roi_valid_{false};
  long long roi_age_{0};  // control periods since the ROI came
  bool have_roi_{false};
  bool have_cloud_{false};
  bool cloud_valid_{true};
  long long cloud_age_{0};  // ... since the cloud came
  std::optional<Eigen::Isometry3d> X_WC_;  // the latest pose given

  Twist v_c1_{Twist::Zero()};
  Twist held_{Twist::Zero()};  // the controller's term computed with the last cloud
  Twist v_c2_{Twist::Zero()};  // the term this cycle: held_ + PerCycle() (+ AfterFilter())
  Twist u_c_{Twist::Zero()};
  Twist filtered_{Twist::Zero()};
  Twist output_{Twist::Zero()};
  UnveilDiagnostics diagnostics_;
  OcclusionFieldWorkspace occlusion_workspace_;  // the fast v_c2's storage, reused per cloud
  const ViewScorer* scorer_{nullptr};
};

/// Scales `twist` by one factor s ∈ (0, 1] so that ‖v‖ ≤ max_linear and
/// ‖ω‖ ≤ max_angular, keeping its direction; returns s through `scale`.
Twist SaturateTwist(const Twist& twist, double max_linear, double max_angular,
                    double* scale = nullptr);

}  // namespace unveil
