#pragma once
/// @file
/// The paper's simulation study: a free-flying camera driven by the unveiling
/// task in many random scenes, with the metrics of the paper's Fig. 4.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lib/controller/unveil_task.h"
#include "sim/paper_scenes.h"
#include "sim/scene_world.h"

namespace unveil {

/// A pinhole camera's field of view, a pyramid about +z of the camera.
struct FieldOfView {
  bool limited{false};          ///< false: everything in front (z > 0) is in view
  double horizontal_deg{70.0};  ///< full angle about the camera's y axis
  double vertical_deg{43.0};    ///< full angle about the camera's x axis
  /// True when `p_C` is in front of the camera and inside the pyramid.
  bool Contains(const Eigen::Vector3d& p_C) const;
  std::string ToString() const;  ///< "70x43" or "none"
};

/// Which obstacle points the controller is given.
enum class ObstacleModel {
  kCenters,  ///< the paper's reading: the m = 5 sphere centres p_o,j
  kSurface,  ///< what a depth camera returns: points on the spheres' visible
             ///< surfaces (front-facing, in view, not hidden by another sphere)
};
std::string ToString(ObstacleModel model);
/// "centers" or "surface"; throws InputError otherwise.
ObstacleModel ParseObstacleModel(const std::string& text);

/// Everything one study run is configured with.
struct StudyConfig {
  std::string protocol{"paper"};
  int scenes{100};
  std::uint64_t seed{1};  ///< scene i uses seed + i
  int points{100};        ///< OOI samples N
  double obstacle_radius{0.1};  ///< radius of the Bullet spheres that occlude
  FieldOfView fov;
  ObstacleModel obstacle_model{ObstacleModel::kCenters};
  /// Spacing of the surface points (m) for ObstacleModel::kSurface: each
  /// sphere carries ⌈4πR²/spacing²⌉ Fibonacci-lattice points.
  double surface_spacing{0.1};
  double dt{0.002};      ///< integration and control period (s)
  double t_max{10.0};    ///< time limit of a scene (s)
  /// The motion has settled once ‖V_C‖ (the filtered twist, m/s and rad/s
  /// in one 6-vector) stays below settle_threshold for settle_hold seconds;
  /// the duration is when that final quiet stretch began. 1e-2: at 1 cm/s
  /// the camera moves less than 1 mm between two 15 Hz frames. The barrier's
  /// push fades like (d_0 − r̂)³, so the twist decays slowly at the end and
  /// the duration depends on this threshold (README: sensitivity).
  double settle_threshold{1e-2};
  double settle_hold{0.5};
  int threads{0};  ///< 0: one per core
  std::string params_file;  ///< where `task` was read from, if a file (for the record)
  /// When set, each scene's time series goes to
  /// trajectory_dir/scene_<seed>.csv (one row per control step).
  std::string trajectory_dir;
  UnveilTaskParams task{UnveilTaskParams::PaperSimulation()};

  /// The literal protocol ("paper") or the one calibrated to the paper's
  /// 48 % initial visibility ("calibrated"). Throws InputError otherwise.
  static StudyConfig ForProtocol(const std::string& protocol);
  /// Throws InputError naming the first invalid field and its value.
  void Validate() const;
};

/// The outcome of one scene.
struct SceneResult {
  std::uint64_t seed{0};
  double initial_visible{0.0};  ///< fraction of OOI samples visible at t = 0
  double final_visible{0.0};    ///< ... at the end
  double duration{0.0};         ///< s; t_max when not settled
  bool settled{false};
  bool success{false};          ///< every OOI sample visible at the end
  double min_r_hat{0.0};        ///< smallest r̂ over the run (m), +∞ if none
  double final_distance_roi{0.0};  ///< ‖p_r‖ at the end (m)
  double final_theta{0.0};         ///< θ at the end (rad)
  double max_linear_speed{0.0};    ///< largest ‖v‖ commanded (m/s)
  double max_angular_speed{0.0};   ///< largest ‖ω‖ commanded (rad/s)
  int saturated_steps{0};          ///< control steps where a velocity limit acted
  int steps{0};                    ///< control steps run
};

/// Decides when a run's motion has settled: the twist norm below
/// `threshold` for `hold_steps` consecutive control steps (at least 1).
class SettleDetector {
 public:
  SettleDetector(double threshold, int hold_steps);
  /// Feeds step `step`'s twist norm; true once settled (and from then on).
  bool Update(int step, double twist_norm);
  bool settled() const { return settled_; }
  /// First step of the current quiet stretch, or −1.
  int quiet_since() const { return quiet_since_; }

 private:
  double threshold_;
  int hold_steps_;
  int quiet_since_{-1};
  bool settled_{false};
};

/// The candidate obstacle points of a scene, in the world.
struct ObstacleCloud {
  std::vector<Eigen::Vector3d> points_W;
  std::vector<Eigen::Vector3d> normals_W;  ///< outward normals (surface model)
  std::vector<int> sphere;  ///< owning sphere, or −1 for a centre (always given)
};
ObstacleCloud MakeObstacleCloud(const PaperScene& scene, const StudyConfig& config);

/// What the camera sees of a paper scene from a pose: the visible OOI
/// samples and the obstacle points, both in the camera frame.
struct Observation {
  Points3 p_ooi_C;
  Points3 p_obstacle_C;
  int visible{0};
};

/// An OOI sample is visible when it is inside the field of view and the
/// segment from the camera to it is not blocked in `world`. The obstacle
/// points given to the controller (which models each as a sphere of radius
/// d_c) are every centre of `cloud`, and those of its surface points that
/// face the camera, are in view and are not hidden by another sphere.
Observation Observe(const PaperScene& scene, const ObstacleCloud& cloud,
                    const SceneWorld& world, const FieldOfView& fov,
                    const Eigen::Isometry3d& X_WC);

/// One time step of the run, for callers that record trajectories.
struct StudyStep {
  double t;
  const Eigen::Isometry3d& X_WC;
  const Observation& observation;
  const UnveilTask& task;
};

/// Adds one control step to a scene's running figures: smallest r̂,
/// saturated steps, largest commanded speeds.
void AccumulateStep(const UnveilTask& task, SceneResult* result);

/// Runs one scene to settling or t_max. `on_step` (optional) sees each step.
SceneResult RunScene(const StudyConfig& config, const PaperScene& scene,
                     const std::function<void(const StudyStep&)>& on_step = {});

struct StudySummary {
  int scenes{0};
  double success_rate{0.0};
  double initial_visible_mean{0.0};
  double final_visible_mean{0.0};
  /// Over all scenes, an unsettled one counting as t_max (a lower bound).
  double duration_mean_s{0.0};
  double duration_median_s{0.0};
  double duration_max_s{0.0};
  double duration_mean_settled_s{0.0};  ///< over settled scenes only
  int unsettled{0};
  double min_r_hat{0.0};        ///< smallest r̂ over every scene
  int scenes_r_hat_nonpositive{0};  ///< scenes where a ray entered a d_c sphere
  int scenes_saturated{0};          ///< scenes where a velocity limit acted at least once
  double saturated_step_fraction{0.0};  ///< of all control steps, those saturated
  double wall_time_s{0.0};
};

StudySummary Summarize(const std::vector<SceneResult>& results, double wall_time_s);

/// The number of worker threads a study uses (config.threads, or one per
/// core, and never more than the scenes).
int ResolvedThreads(const StudyConfig& config);

/// Runs config.scenes scenes on config.threads threads (each with its own
/// Bullet world); results are in scene order whatever the scheduling.
/// `on_progress(done, total)` is called from the workers, serialised.
std::vector<SceneResult> RunStudy(const StudyConfig& config,
                                  const std::function<void(int, int)>& on_progress = {});

/// Returns an on_step callback for RunScene() that writes one CSV row per
/// step to `out`: t, camera pose (position, quaternion w x y z), visible,
/// n, m, active_pairs, min_r_hat, theta, f and the twist.
std::function<void(const StudyStep&)> TrajectoryWriter(std::ostream* out);

/// DIR/scenes.csv: one row per scene.
void WriteScenesCsv(const std::string& path, const std::vector<SceneResult>& results);
/// DIR/summary.json: the summary and every parameter used.
void WriteSummaryJson(const std::string& path, const StudyConfig& config,
                      const StudySummary& summary);
/// The same with the "parameters" object's members given as JSON text
/// (each line indented by 4 spaces, no trailing comma).
void WriteSummaryJson(const std::string& path, const StudySummary& summary,
                      const std::string& parameters_json);
/// `text` as a JSON string literal (quoted, escaped).
std::string JsonString(const std::string& text);
/// The task's parameters as such JSON members.
std::string TaskParametersJson(const UnveilTaskParams& params);

}  // namespace unveil
