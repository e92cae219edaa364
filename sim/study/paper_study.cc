#include "sim/study/paper_study.h"

#include <fstream>
#include <memory>

#include "lib/common/parallel_for.h"
#include "lib/loop/servo_loop.h"
#include "sim/free_camera.h"

namespace unveil {

SceneResult RunScene(const StudyConfig& config, const SphereScene& scene,
                     const std::function<void(const StepRecord&)>& on_step) {
  SceneWorld world;
  for (const Eigen::Vector3d& center : scene.obstacle_centers_W) {
    world.AddSphere(center, config.obstacle_radius);
  }
  const ObstacleCloud cloud = MakeObstacleCloud(scene, config);
  UnveilTaskParams task_params = config.task;
  task_params.control_period = config.dt;
  UnveilTask task(task_params);
  FreeCamera camera(scene.X_WC0);
  PointVisibilitySensor sensor(scene, cloud, world, config.fov);

  const ServoLoopConfig loop = config.LoopConfig(scene.roi_center_W);

  SceneResult result;
  result.seed = scene.seed;
  const double num_points = static_cast<double>(scene.ooi_samples_W.size());
  bool first = true;
  const ServoLoopResult r = RunServoLoop(loop, &camera, &sensor, &task, [&](const StepRecord& step) {
    if (first) result.initial_visible = sensor.visible() / num_points;
    first = false;
    if (on_step) on_step(step);
  });
  FillFromLoop(r, &result);
  const Observation final_view = Observe(scene, cloud, world, config.fov, r.X_WC);
  result.final_visible = final_view.visible / num_points;
  result.success = final_view.visible == static_cast<int>(scene.ooi_samples_W.size());
  return result;
}

std::vector<SceneResult> RunStudy(const StudyConfig& config, const std::function<void(int, int)>& on_progress) {
  config.Validate();
  std::vector<SceneResult> results(static_cast<std::size_t>(config.scenes));
  ParallelFor(
      config.scenes, ResolvedThreads(config),
      [&](int i) {
        const SphereScene scene = GenerateSphereScene(config.seed + static_cast<std::uint64_t>(i), config.points);
        if (config.trajectory_dir.empty()) {
          results[static_cast<std::size_t>(i)] = RunScene(config, scene);
          return;
        }
        TrajectoryWriter writer(config.trajectory_dir, scene.seed, SelectFields(StepFields(), TrajectoryCsvColumns()));
        results[static_cast<std::size_t>(i)] =
            RunScene(config, scene, [&writer](const StepRecord& step) { writer.Write(step); });
      },
      on_progress);
  return results;
}

}  // namespace unveil
