#include "sim/study/closed_loop.h"

#include <cmath>
#include <memory>

#include "lib/common/check.h"
#include "sim/camera_sensor.h"
#include "sim/ur5e_robot.h"

namespace unveil {

void ClosedLoopConfig::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(control_rate) && control_rate >= 10.0 && control_rate <= 10000.0,
                      "--control-rate must be in [10, 10000] Hz, got " << control_rate);
  UNVEIL_THROW_UNLESS(std::isfinite(camera_rate) && camera_rate > 0.0 && camera_rate <= control_rate,
                      "--camera-rate must be in (0, control rate], got " << camera_rate);
  // A simulated run has no recording that ends: it needs a time limit.
  UNVEIL_THROW_UNLESS(std::isfinite(t_max), "--t-max must be finite, got " << t_max);
  LoopConfig().Validate();  // the time limit, settling, latency: checked where the loop owns them
  TaskParams().Validate();  // as run: the scene's ROI radius
  segmentation.Validate();
  faults.Validate();
  if (safety) safety->Validate();
}

UnveilTaskParams ClosedLoopConfig::TaskParams() const {
  UnveilTaskParams params = task;
  params.reaching.roi_radius = scene.roi_radius;
  params.control_period = 1.0 / control_rate;
  return params;
}

ServoLoopConfig ClosedLoopConfig::LoopConfig() const {
  ServoLoopConfig loop;
  loop.control_period = 1.0 / control_rate;
  loop.camera_rate = camera_rate;
  loop.t_max = t_max;
  loop.settle_threshold = settle_threshold;
  loop.settle_hold = settle_hold;
  loop.roi_center_W = scene.roi_center_W;
  loop.latency_min = latency_min;
  loop.latency_max = latency_max;
  loop.latency_seed = faults.seed;
  return loop;
}

ClosedLoopResult RunClosedLoop(const ClosedLoopConfig& config,
                               const std::function<void(const StepRecord&)>& on_step) {
  config.Validate();
  SimulatedUr5e arm(RobotOf(config.scene), config.scene.start_joints);
  if (config.account_collisions) {
    arm.MonitorCollisions(std::make_shared<const SceneCollision>(config.scene.geometry), config.scene.bodies);
  }
  CameraSensor camera(config.scene.geometry, config.scene.camera, config.segmentation, config.faults,
                      config.depth_cleaning);
  if (config.unveiled_ratio) camera.JudgeUnveiling(*config.unveiled_ratio);
  UnveilTask task(config.TaskParams());
  // The views a controller scores (lib/controller/registry.h), rendered from the scene.
  const UnveilTaskParams& params = task.params();
  const ControllerEntry& entry = *FindController(params.controller);
  const ViewNeeds needs = entry.views ? entry.views(params.own.at(params.controller)) : ViewNeeds();
  std::unique_ptr<RenderedViewScorer> views;
  std::unique_ptr<ManipulabilityViewScorer> with_arm;
  if (needs.source == ViewNeeds::Source::kTruth) {  // an oracle's score: the true mask
    views = std::make_unique<RenderedViewScorer>(config.scene.geometry, config.scene.camera);
  } else if (needs.source == ViewNeeds::Source::kSegmented) {  // what its cameras' segmentation finds
    views = std::make_unique<RenderedViewScorer>(config.scene.geometry, config.scene.camera, config.segmentation,
                                                 config.faults);
  }
  if (views) task.setViewScorer(views.get());
  if (views && needs.manipulability_weight > 0.0) {  // and the arm's manipulability
    with_arm = std::make_unique<ManipulabilityViewScorer>(views.get(), &arm, needs.manipulability_weight);
    task.setViewScorer(with_arm.get());
  }
  std::unique_ptr<MapSafetyFilter> safety;
  if (config.safety) {
    SafetyParams p = *config.safety;
    p.max_linear_speed = params.max_linear_speed;
    p.max_angular_speed = params.max_angular_speed;
    const RaycastCameraParams& c = config.scene.camera;
    p.blind_depth = c.min_depth;
    p.blind_half_fov_x = std::atan2(0.5 * c.width, c.intrinsics.fx);
    p.blind_half_fov_y = std::atan2(0.5 * c.height, c.intrinsics.fy);
    safety = std::make_unique<MapSafetyFilter>(arm.model(), Ur5eBodies(arm.model(), config.scene.bodies), p,
                                               config.scene.safety_planes);
  }
  ClosedLoopResult result;
  result.loop = RunServoLoop(config.LoopConfig(), &arm, &camera, &task, on_step, safety.get());
  result.body_names = MovingBodyNames(arm.bodies());
  result.first = camera.first();
  result.last = camera.last();
  return result;
}

}  // namespace unveil
