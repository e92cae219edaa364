#include "sim/study/vine_study.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>

#include "lib/common/check.h"
#include "lib/loop/step_record.h"
#include "sim/sphere_scenes.h"
#include "sim/raycast_camera.h"
#include "sim/scene_file.h"
#include "lib/robot/ur5e.h"

namespace unveil {

std::optional<PlantSpecies> VineStudyConfig::plant() const {
  if (protocol.rfind("plant-", 0) != 0) return std::nullopt;
  return ParsePlantSpecies(protocol.substr(6));
}

void VineStudyConfig::Validate() const {
  UNVEIL_THROW_UNLESS(protocol == "vine" || dense() || noisy() || draws_start(),
                      "--protocol must be 'vine', 'vine-dense', 'vine-noisy', 'plant-capsicum', 'plant-vine' or "
                      "'scene', got '" << protocol << "'");
  PlantParams plant_params;
  plant_params.leaf_grid = plant_leaf_grid;
  plant_params.Validate();
  start.Validate();
  UNVEIL_THROW_UNLESS(scenes >= 1, "--scenes must be >= 1, got " << scenes);
  UNVEIL_THROW_UNLESS(leaf_jitter >= 0.0 && leaf_jitter <= 0.2,
                      "--leaf-jitter must be in [0, 0.2] m, got " << leaf_jitter);
  UNVEIL_THROW_UNLESS(success_ratio > 0.0 && success_ratio <= 1.0,
                      "success ratio must be in (0, 1], got " << success_ratio);
  loop.Validate();
}

SceneDescription JitterLeaves(const SceneDescription& base, std::uint64_t seed, double jitter,
                              double yaw_jitter_deg) {
  SceneDescription scene = base;
  SceneRandom random(seed);
  for (Primitive& p : scene.geometry.primitives) {
    if (p.shape != PrimitiveShape::kDisc) continue;
    Eigen::Vector3d shift;
    for (int a = 0; a < 3; ++a) shift[a] = random.Uniform(-jitter, jitter);
    const double yaw = random.Uniform(-yaw_jitter_deg, yaw_jitter_deg) * M_PI / 180.0;
    p.X_WP.translation() += shift;
    p.X_WP.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * p.X_WP.linear();
  }
  return scene;
}

SceneDescription DenseLeaves(const SceneDescription& base, std::uint64_t seed) {
  SceneDescription scene = base;
  const Primitive* leaf = nullptr;
  Eigen::Vector3d ooi_W = Eigen::Vector3d::Zero();
  for (Primitive& p : scene.geometry.primitives) {
    if (p.shape == PrimitiveShape::kDisc) p.size.head<2>() *= 1.3;
    if (p.ooi) ooi_W = p.X_WP.translation();
  }
  for (const Primitive& p : scene.geometry.primitives) {
    if (p.shape == PrimitiveShape::kDisc) {
      leaf = &p;
      break;
    }
  }
  UNVEIL_THROW_UNLESS(leaf != nullptr, scene.path << ": vine-dense needs a disc leaf in the scene to copy");
  const Primitive model = *leaf;
  const Eigen::Vector3d camera_W = CameraPose(RobotOf(scene), scene.start_joints).translation();
  const Eigen::Vector3d along = ooi_W - camera_W;
  const Eigen::Vector3d side = along.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = along.cross(side).normalized();  // (side, up, along): right-handed
  SceneRandom random(seed ^ 0x9E3779B97F4A7C15ULL);  // not the jitter's stream
  int k = 0;
  for (const double fraction : {0.35, 0.55, 0.75}) {
    Primitive p = model;
    p.name = "dense_leaf_" + std::to_string(k++);
    // One draw per statement (an expression's operands go in an order the
    // compiler picks): upward, then across, the order of the docs' figures.
    const double upward = random.Uniform(-0.03, 0.03);
    const double across = random.Uniform(-0.03, 0.03);
    const Eigen::Vector3d centre = camera_W + fraction * along + across * side + upward * up;
    const double a = random.Uniform(-30.0, 30.0) * M_PI / 180.0, b = random.Uniform(-30.0, 30.0) * M_PI / 180.0;
    // Facing the camera (the disc's normal along the view), then turned.
    Eigen::Matrix3d facing;
    facing << side, up, along.normalized();
    p.X_WP.setIdentity();
    p.X_WP.linear() = (Eigen::AngleAxisd(a, side) * Eigen::AngleAxisd(b, up)).toRotationMatrix() * facing;
    p.X_WP.translation() = centre;
    scene.geometry.primitives.push_back(p);
  }
  return scene;
}

void NoisyPerception(std::uint64_t seed, ClosedLoopConfig* loop) {
  RaycastCameraParams& camera = loop->scene.camera;
  camera.depth_noise = PerceptionFaults::D435DepthNoise(camera.intrinsics.fx);
  camera.seed = static_cast<unsigned>(seed);
  loop->faults.flying_fraction = 0.5;
  loop->faults.edge_jump = 0.02;
  loop->faults.miss_fraction = 0.1;
  loop->faults.false_blobs = 1.0;
  loop->faults.false_blob_size = 2;
  loop->faults.seed = seed;
  loop->latency_min = 0.030;
  loop->latency_max = 0.070;
  // The pipeline as for a real camera: the depth edges dropped, where its
  // flying pixels are (the clean protocols keep them: they have none).
  loop->depth_cleaning.edge_ratio = 0.03;
}

namespace {

double Fraction(int seen, int unoccluded) {
  return unoccluded > 0 ? std::min(1.0, static_cast<double>(seen) / unoccluded) : 0.0;
}

}  // namespace

SceneResult RunVineScene(const VineStudyConfig& config, const SceneDescription& base, std::uint64_t seed) {
  ClosedLoopConfig loop = config.loop;
  if (const auto species = config.plant()) {
    loop.scene = PlantScene(base, {*species, config.plant_leaf_grid, config.start}, seed);
  } else if (config.own_scene()) {
    loop.scene = base;
    loop.scene.start_joints = DrawStartPose(base, config.start, seed).q;
  } else {
    loop.scene = JitterLeaves(config.dense() ? DenseLeaves(base, seed) : base, seed, config.leaf_jitter,
                              config.leaf_yaw_jitter);
  }
  if (config.noisy()) NoisyPerception(seed, &loop);
  loop.unveiled_ratio = config.success_ratio;
  SceneResult result;
  result.seed = seed;
  ClosedLoopResult r;
  if (config.trajectory_dir.empty()) {
    r = RunClosedLoop(loop);
  } else {
    TrajectoryWriter writer(config.trajectory_dir, seed,
                            StepFieldsWithOwn(ClosedLoopTrajectoryColumns(), loop.task.controller));
    r = RunClosedLoop(loop, [&writer](const StepRecord& step) { writer.Write(step); });
  }
  const int unoccluded_first = r.first.unoccluded_ooi_px.value_or(0);
  const int unoccluded_last = r.last.unoccluded_ooi_px.value_or(0);
  const int seen_first = r.first.visible_ooi_px;
  const int seen_last = r.last.visible_ooi_px;
  result.initial_visible = Fraction(seen_first, unoccluded_first);
  result.final_visible = Fraction(seen_last, unoccluded_last);
  result.success = unoccluded_last > 0 && seen_last >= config.success_ratio * unoccluded_last;
  FillFromLoop(r.loop, &result, r.body_names);
  return result;
}

std::vector<SceneResult> RunVineStudy(const VineStudyConfig& config, const SceneDescription& base,
                                      const std::function<void(int, int)>& on_progress) {
  config.Validate();
  std::vector<SceneResult> results;
  for (int i = 0; i < config.scenes; ++i) {
    results.push_back(RunVineScene(config, base, config.seed + static_cast<std::uint64_t>(i)));
    if (on_progress) on_progress(i + 1, config.scenes);
  }
  return results;
}

}  // namespace unveil
