#pragma once
/// @file
/// The configuration of the paper's simulation study: its two protocols
/// (the literal one and the one calibrated to the paper's 48 % initial
/// visibility) and every parameter of a study run.

#include <cstdint>
#include <string>

#include "lib/controller/unveil_task.h"
#include "lib/loop/servo_loop.h"
#include "sim/point_visibility_sensor.h"

namespace unveil {

/// The seed of a study's first scene unless given (every protocol's).
inline constexpr std::uint64_t kFirstSceneSeed = 1;

/// Everything one study run is configured with.
struct StudyConfig {
  std::string protocol{"paper"};
  int scenes{100};
  std::uint64_t seed{kFirstSceneSeed};  ///< scene i uses seed + i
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
  /// the duration depends on this threshold (docs/paper-study.md).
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
  /// The servo loop of a scene whose ROI is centred at `roi_center_W`: the
  /// points every step, nothing commanded at t_max.
  ServoLoopConfig LoopConfig(const Eigen::Vector3d& roi_center_W) const;
};

/// The number of worker threads a study uses (config.threads, or one per
/// core, and never more than the scenes).
int ResolvedThreads(const StudyConfig& config);

/// The study's obstacle points of `scene` (MakeObstacleCloud with the
/// configured model, radius and spacing).
ObstacleCloud MakeObstacleCloud(const SphereScene& scene, const StudyConfig& config);

}  // namespace unveil
