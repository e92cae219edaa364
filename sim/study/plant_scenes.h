#pragma once
/// @file
/// The plant protocols' scenes (plant-capsicum, plant-vine): a procedural
/// plant (sim/plant_generator.h) for each run, seeded by the run, in the
/// base scene's cell (its robot, camera and ROI radius; its own geometry
/// dropped), the plant's OOI at the base scene's ROI centre, and the start
/// pose drawn around it with the target partly or wholly hidden
/// (sim/study/start_pose.h).

#include <cstdint>

#include "sim/plant_generator.h"
#include "sim/scene_file.h"
#include "sim/study/start_pose.h"

namespace unveil {

struct PlantSceneOptions {
  PlantSpecies species{PlantSpecies::kCapsicum};
  int leaf_grid{PlantParams().leaf_grid};
  StartPoseRange start;
};

/// Run `seed`'s scene. A capsicum plant is turned about the vertical by a
/// seeded yaw; a vine keeps its cane along the world's y, across the base
/// scene's view, as a vine row stands before the robot.
SceneDescription PlantScene(const SceneDescription& base, const PlantSceneOptions& options, std::uint64_t seed);

}  // namespace unveil
