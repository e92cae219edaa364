#pragma once
/// @file
/// The simulated camera's flags, shared by the programs that run it
/// (unveil-experiment in one process, unveil-sim over LCM): the perception
/// file and a real camera's depth artefacts.

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "sim/camera_sensor.h"
#include "sim/scene_file.h"

namespace unveil {

struct CameraFlags {
  std::optional<std::string> segmentation;     ///< --segmentation FILE
  std::optional<std::string> depth_artefacts;  ///< --depth-artefacts none|d435
};

inline void AddCameraFlags(CLI::App& app, CameraFlags* flags) {
  app.add_option("--segmentation", flags->segmentation,
                 "the perception file: segmentation and depth cleaning (YAML; default those of "
                 "data/params/red_segmentation_sim.yaml)");
  app.add_option("--depth-artefacts", flags->depth_artefacts,
                 "d435: add a RealSense D435's depth artefacts to the renders (flying pixels, stereo shadow, "
                 "dropouts, z² noise); clean them with the perception file's depth_edge_ratio and speckle_max_area "
                 "(--segmentation, e.g. data/params/red_segmentation_sim_d435.yaml); none (the default)");
}

/// Applies the flags to a simulated run's camera (the scene's), its
/// segmentation, depth cleaning and faults; throws InputError naming the flag.
inline void ApplyCameraFlags(const CameraFlags& flags, SceneDescription* scene, SegmentationParams* segmentation,
                             DepthCleaning* cleaning, PerceptionFaults* faults) {
  if (flags.segmentation) *segmentation = LoadSegmentationParams(*flags.segmentation, *segmentation, cleaning);
  if (flags.depth_artefacts) ApplyDepthArtefacts(*flags.depth_artefacts, &scene->camera, faults);
}

}  // namespace unveil
