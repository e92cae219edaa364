#pragma once
/// @file
/// The scene families of the study, each run through the closed loop
/// (camera, segmentation, servo task, UR5e) with the paper study's metrics:
/// the vine scene with its leaves placed at random (seeded), and the plant
/// families, a procedural plant per run (sim/study/plant_scenes.h).
///
/// Visible fraction: the OOI pixels the camera sees, over those it would see
/// from the same pose with every non-OOI primitive removed (an unoccluded
/// view). Success: the final visible fraction is at least success_ratio
/// (0.95): the OOI's visible area reaches 95 % of the unoccluded view's.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/study/closed_loop.h"
#include "sim/study/plant_scenes.h"
#include "sim/study/scene_result.h"
#include "sim/study/study_config.h"

namespace unveil {

struct VineStudyConfig {
  std::string scene_path;
  /// `vine`; `vine-dense`: the leaves 1.3x larger and three more between
  /// the start view and the stalk (DenseLeaves()), then jittered as the
  /// others; `vine-noisy`: the base scene seen as by a real RGB-D camera
  /// through a real segmentation, over LCM (NoisyPerception());
  /// `plant-capsicum`, `plant-vine`: a procedural plant of that species per
  /// run, in the scene's cell (PlantScene()); `scene`: the scene as it is
  /// (a user's own plant), the start drawn per run.
  std::string protocol{"vine"};
  bool dense() const { return protocol == "vine-dense"; }
  bool noisy() const { return protocol == "vine-noisy"; }
  std::optional<PlantSpecies> plant() const;
  bool own_scene() const { return protocol == "scene"; }
  /// The plant families and `scene` draw each run's start pose in `start`.
  bool draws_start() const { return plant().has_value() || own_scene(); }
  StartPoseRange start;
  int plant_leaf_grid{PlantParams().leaf_grid};  ///< the plant families' leaves' detail
  int scenes{10};
  std::uint64_t seed{kFirstSceneSeed};  ///< scene i uses seed + i
  double leaf_jitter{0.02};   ///< each leaf moves by U(−j, j)³ (m)
  double leaf_yaw_jitter{20.0};  ///< and turns about the vertical by U(−a, a) (deg)
  double success_ratio{0.95};
  ClosedLoopConfig loop;      ///< scene filled per run; t_max 8 s by default
  /// When set, each run's steps go to DIR/scene_<seed>.csv
  /// (ClosedLoopTrajectoryColumns() and the controller's own diagnostics).
  std::string trajectory_dir;
  VineStudyConfig() { loop.t_max = 8.0; }
  void Validate() const;
};

/// The base scene made dense for run `seed`: every disc leaf 1.3x larger,
/// and three copies of the first leaf across the line from the start camera
/// to the OOI, at 35 %, 55 % and 75 % of the way, each moved across it by
/// U(−3 cm, 3 cm)² and turned by U(−30°, 30°) about two axes.
SceneDescription DenseLeaves(const SceneDescription& base, std::uint64_t seed);

/// vine-noisy's perception for run `seed`, set in `loop`:
///  - depth noise of a RealSense D435 (Intel's RMS model σ = z²·s/(f·B),
///    subpixel s = 0.1, baseline B = 50 mm, f the camera's full-resolution
///    focal length: 0.20 mm at 0.3 m, 2.2 mm at 1 m for f = 910 px);
///  - flying pixels: half the pixels at a depth edge over 2 cm;
///  - segmentation errors: 10 % of the OOI pixels missed, a mean of one
///    false 2x2-pixel OOI blob per frame;
///  - clouds 30-70 ms late (uniform), as over LCM;
///  each drawn from `seed`. And the cloud's depth-edge filter at 3 % of the
///  depth (DepthCleaning::edge_ratio), as a pipeline for a real camera
///  would have it.
void NoisyPerception(std::uint64_t seed, ClosedLoopConfig* loop);

/// The scene of run `seed`: the base scene with its disc leaves jittered.
SceneDescription JitterLeaves(const SceneDescription& base, std::uint64_t seed,
                              double jitter, double yaw_jitter_deg);

SceneResult RunVineScene(const VineStudyConfig& config, const SceneDescription& base,
                         std::uint64_t seed);

/// Runs the scenes one after the other (each camera renders on every core).
std::vector<SceneResult> RunVineStudy(const VineStudyConfig& config, const SceneDescription& base,
                                      const std::function<void(int, int)>& on_progress = {});

}  // namespace unveil
