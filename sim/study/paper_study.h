#pragma once
/// @file
/// The paper's simulation study: a free-flying camera driven by the
/// unveiling task in many random scenes (the servo loop with FreeCamera,
/// PointVisibilitySensor and UnveilTask), with the metrics of the paper's
/// Fig. 4.

#include <functional>
#include <vector>

#include "lib/loop/step_record.h"
#include "sim/sphere_scenes.h"
#include "sim/study/scene_result.h"
#include "sim/study/study_config.h"

namespace unveil {

/// Runs one scene to settling or t_max; the visible fractions are those of
/// the first and of a final observation. `on_step` (optional) sees each step.
SceneResult RunScene(const StudyConfig& config, const SphereScene& scene,
                     const std::function<void(const StepRecord&)>& on_step = {});

/// Runs config.scenes scenes on config.threads threads (each with its own
/// Bullet world); results are in scene order whatever the scheduling.
/// `on_progress(done, total)` is called from the workers, serialised. With
/// config.trajectory_dir, each scene's steps go to scene_<seed>.csv there.
std::vector<SceneResult> RunStudy(const StudyConfig& config,
                                  const std::function<void(int, int)>& on_progress = {});

}  // namespace unveil
