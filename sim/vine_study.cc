#include "sim/vine_study.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>

#include "lib/common/check.h"
#include "sim/paper_scenes.h"
#include "sim/raycast_camera.h"

namespace unveil {

void VineStudyConfig::Validate() const {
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
  for (Primitive& p : scene.primitives) {
    if (p.shape != PrimitiveShape::kDisc) continue;
    Eigen::Vector3d shift;
    for (int a = 0; a < 3; ++a) shift[a] = random.Uniform(-jitter, jitter);
    const double yaw = random.Uniform(-yaw_jitter_deg, yaw_jitter_deg) * M_PI / 180.0;
    p.X_WP.translation() += shift;
    p.X_WP.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * p.X_WP.linear();
  }
  return scene;
}

namespace {

// OOI pixels from `X_WC` with nothing but the OOI in the scene.
int UnoccludedOoiPixels(const SceneDescription& scene, const Eigen::Isometry3d& X_WC) {
  std::vector<Primitive> ooi;
  for (const auto& p : scene.primitives) {
    if (p.ooi) ooi.push_back(p);
  }
  RaycastCameraParams params = scene.camera;
  params.depth_noise = params.color_noise = 0.0;
  RaycastCamera camera(ooi, params);
  return cv::countNonZero(camera.Render(X_WC).ooi_mask);
}

double Fraction(int seen, int unoccluded) {
  return unoccluded > 0 ? std::min(1.0, static_cast<double>(seen) / unoccluded) : 0.0;
}

}  // namespace

SceneResult RunVineScene(const VineStudyConfig& config, const SceneDescription& base, std::uint64_t seed) {
  ClosedLoopConfig loop = config.loop;
  loop.scene = JitterLeaves(base, seed, config.leaf_jitter, config.leaf_yaw_jitter);
  SceneResult result;
  result.seed = seed;
  const ClosedLoopResult r = RunClosedLoop(loop);
  const int unoccluded_first = UnoccludedOoiPixels(loop.scene, r.first.X_WC);
  const int unoccluded_last = UnoccludedOoiPixels(loop.scene, r.last.X_WC);
  const int seen_first = r.first.visible_ooi_px;
  const int seen_last = r.last.visible_ooi_px;
  result.initial_visible = Fraction(seen_first, unoccluded_first);
  result.final_visible = Fraction(seen_last, unoccluded_last);
  result.success = unoccluded_last > 0 && seen_last >= config.success_ratio * unoccluded_last;
  FillFromLoop(r.loop, &result);
  return result;
}

std::vector<SceneResult> RunVineStudy(const VineStudyConfig& config,
                                      const std::function<void(int, int)>& on_progress) {
  config.Validate();
  const SceneDescription base = LoadSceneFile(config.scene_path);
  std::vector<SceneResult> results;
  for (int i = 0; i < config.scenes; ++i) {
    results.push_back(RunVineScene(config, base, config.seed + static_cast<std::uint64_t>(i)));
    if (on_progress) on_progress(i + 1, config.scenes);
  }
  return results;
}

}  // namespace unveil
