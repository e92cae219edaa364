// The ray-cast camera on the vine scene from its start pose, against a
// baseline measured in the same run: a single-threaded plain loop of
// btCollisionWorld::rayTest (default convex cast, no shading) over the same
// rays of the same scene.
//   build/bin/unveil-camera-benchmark
// Goal: 256x144 at >= 30 frames per second (the camera runs at 15).

#include <benchmark/benchmark.h>
#include <btBulletCollisionCommon.h>

#include "sim/raycast_camera.h"
#include "sim/scene_file.h"
#include "sim/scene_world.h"

namespace {

const unveil::SceneDescription& Scene() {
  static const unveil::SceneDescription scene = unveil::LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  return scene;
}

Eigen::Isometry3d StartPose() {
  return unveil::CameraPose(unveil::RobotOf(Scene()), Scene().start_joints);
}

unveil::RaycastCameraParams Params(int stride, int threads) {
  unveil::RaycastCameraParams p = Scene().camera;
  p.stride = stride;
  p.threads = threads;
  return p;
}

// The baseline: the same rays through SceneWorld::CastRay on one world,
// Bullet's default (fast, inexact) convex ray test, nothing else.
void BM_Baseline_PlainRayTest(benchmark::State& state) {
  const int stride = static_cast<int>(state.range(0));
  unveil::SceneWorld world;
  for (const auto& p : Scene().primitives) world.AddPrimitive(p);
  const unveil::RaycastCameraParams c = Params(stride, 1);
  const Eigen::Isometry3d X = StartPose();
  for (auto _ : state) {
    int hits = 0;
    for (int r = 0; r < c.height; r += stride) {
      for (int col = 0; col < c.width; col += stride) {
        const Eigen::Vector3d d((col - c.intrinsics.cx) / c.intrinsics.fx, (r - c.intrinsics.cy) / c.intrinsics.fy, 1.0);
        hits += world.CastRay(X.translation(), X.translation() + c.max_depth * (X.linear() * d)).has_value();
      }
    }
    benchmark::DoNotOptimize(hits);
  }
}
BENCHMARK(BM_Baseline_PlainRayTest)->Arg(5)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RenderFrame(benchmark::State& state) {
  unveil::RaycastCamera camera(Scene().primitives,
                               Params(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  const Eigen::Isometry3d X = StartPose();
  for (auto _ : state) benchmark::DoNotOptimize(camera.Render(X).bgr.data);
}
BENCHMARK(BM_RenderFrame)
    ->Args({5, 1})->Args({5, 2})->Args({1, 2})
    ->ArgNames({"stride", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
