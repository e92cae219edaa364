#include "sim/study/study_config.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "lib/common/check.h"

namespace unveil {

StudyConfig StudyConfig::ForProtocol(const std::string& protocol) {
  StudyConfig config;
  config.protocol = protocol;
  if (protocol == "paper") {
    // Read literally: the occluders are the controller's d_c spheres and the
    // camera sees everything in front of it.
    config.obstacle_radius = config.task.occlusion.d_c;
    config.fov.limited = false;
  } else if (protocol == "calibrated") {
    // Chosen so that the mean initial visibility over seeds 1..100 is close to
    // the paper's 48.09 % (docs/paper-study.md): a
    // RealSense-like field of view and larger occluders. The controller keeps
    // the paper's parameters and sees the occluders as a depth camera would,
    // as points on their visible surfaces: with the centres alone it cannot
    // sense them (R = d_c + d_0 puts every visible ray outside the zone).
    config.obstacle_radius = 0.4;
    config.obstacle_model = ObstacleModel::kSurface;
    config.fov.limited = true;
    config.fov.horizontal_deg = 70.0;
    config.fov.vertical_deg = 43.0;
  } else {
    UNVEIL_THROW_UNLESS(false, "--protocol must be 'paper' or 'calibrated' for the paper's study, got '"
                                   << protocol << "'");
  }
  return config;
}

void StudyConfig::Validate() const {
  UNVEIL_THROW_UNLESS(scenes >= 1, "--scenes must be >= 1, got " << scenes);
  UNVEIL_THROW_UNLESS(points >= 2, "--points must be >= 2, got " << points);
  UNVEIL_THROW_UNLESS(std::isfinite(obstacle_radius) && obstacle_radius > 0.0,
                      "--obstacle-radius must be > 0, got " << obstacle_radius);
  UNVEIL_THROW_UNLESS(std::isfinite(dt) && dt > 0.0 && dt <= 0.1,
                      "--dt must be in (0, 0.1] s, got " << dt);
  UNVEIL_THROW_UNLESS(std::isfinite(t_max), "--t-max must be finite, got " << t_max);
  LoopConfig(Eigen::Vector3d::Zero()).Validate();  // the time limit and settling: the loop's checks
  UNVEIL_THROW_UNLESS(std::isfinite(surface_spacing) && surface_spacing >= 0.01,
                      "--surface-spacing must be >= 0.01 m, got " << surface_spacing);
  UNVEIL_THROW_UNLESS(threads >= 0, "--threads must be >= 0, got " << threads);
  if (fov.limited) {
    UNVEIL_THROW_UNLESS(fov.horizontal_deg > 0.0 && fov.horizontal_deg < 180.0 &&
                            fov.vertical_deg > 0.0 && fov.vertical_deg < 180.0,
                        "--fov angles must be in (0, 180) degrees, got " << fov.ToString());
  }
  task.Validate();
}

ServoLoopConfig StudyConfig::LoopConfig(const Eigen::Vector3d& roi_center_W) const {
  ServoLoopConfig loop;
  loop.control_period = dt;
  loop.camera_rate = std::numeric_limits<double>::infinity();  // the points are handed over every step
  loop.t_max = t_max;
  loop.settle_threshold = settle_threshold;
  loop.settle_hold = settle_hold;
  loop.command_at_t_max = false;  // the protocol: observe at t_max, command nothing more
  loop.roi_center_W = roi_center_W;
  return loop;
}

int ResolvedThreads(const StudyConfig& config) {
  const int threads = config.threads > 0
                          ? config.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::min(threads, config.scenes);
}

ObstacleCloud MakeObstacleCloud(const SphereScene& scene, const StudyConfig& config) {
  return MakeObstacleCloud(scene, config.obstacle_model, config.obstacle_radius, config.surface_spacing);
}

}  // namespace unveil
