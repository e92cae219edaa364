// unveil-bench: the benchmarks whose case names stay fixed, so that results
// compare across commits (issue 10). For now the v_c2 cases:
//   vc2/reference/vine_256x144, vc2/fast/vine_256x144 (stride 5)
//   vc2/reference/vine_1280x720, vc2/fast/vine_1280x720 (stride 1)
// each on the labelled cloud the simulated camera sees of the vine scene at a
// mid-run pose of the experiment (t = 2 s, the stalk partly unveiled), as the
// experiment's segmentation labels it. Counters: points n and m, pairs n·m,
// active pairs. Report ratios of fast to reference from one run:
//   build/bin/unveil-bench --benchmark_repetitions=3
#include <map>

#include <benchmark/benchmark.h>

#include "lib/controller/occlusion_field_fast.h"
#include "sim/camera_sensor.h"
#include "sim/closed_loop.h"

namespace {

struct Cloud {
  unveil::Points3 ooi, obstacles;
};

// The cloud at the experiment's pose at t = 2 s, rendered at `stride`.
const Cloud& VineCloud(int stride) {
  static std::map<int, Cloud> clouds;
  auto found = clouds.find(stride);
  if (found != clouds.end()) return found->second;
  unveil::ClosedLoopConfig config;
  config.scene = unveil::LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  config.t_max = 2.0;
  const unveil::ClosedLoopResult run = unveil::RunClosedLoop(config);
  unveil::RaycastCameraParams camera = config.scene.camera;
  camera.stride = stride;
  unveil::RaycastCamera renderer(config.scene.primitives, camera);
  Cloud cloud;
  unveil::ObserveScene(&renderer, run.loop.X_WC, config.segmentation, 0.0, &cloud.ooi, &cloud.obstacles);
  return clouds.emplace(stride, std::move(cloud)).first->second;
}

unveil::OcclusionFieldParams Params() { return unveil::UnveilTaskParams::PaperExperiment().occlusion; }

void Counters(benchmark::State& state, const unveil::OcclusionFieldResult& r) {
  state.counters["n"] = r.n;
  state.counters["m"] = r.m;
  state.counters["pairs"] = static_cast<double>(r.n) * r.m;
  state.counters["active_pairs"] = r.active_pairs;
}

void Vc2Reference(benchmark::State& state, int stride) {
  const Cloud& c = VineCloud(stride);
  unveil::OcclusionFieldResult r;
  for (auto _ : state) {
    r = unveil::ComputeOcclusionField(Params(), c.ooi, c.obstacles);
    benchmark::DoNotOptimize(r.v_c2);
  }
  Counters(state, r);
}

void Vc2Fast(benchmark::State& state, int stride) {
  const Cloud& c = VineCloud(stride);
  unveil::OcclusionFieldWorkspace workspace;
  unveil::OcclusionFieldResult r = unveil::ComputeOcclusionFieldFast(Params(), c.ooi, c.obstacles, &workspace);  // warm
  for (auto _ : state) {
    r = unveil::ComputeOcclusionFieldFast(Params(), c.ooi, c.obstacles, &workspace);
    benchmark::DoNotOptimize(r.v_c2);
  }
  Counters(state, r);
}

}  // namespace

BENCHMARK_CAPTURE(Vc2Reference, vine_256x144, 5)->Name("vc2/reference/vine_256x144")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Vc2Fast, vine_256x144, 5)->Name("vc2/fast/vine_256x144")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Vc2Reference, vine_1280x720, 1)
    ->Name("vc2/reference/vine_1280x720")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(Vc2Fast, vine_1280x720, 1)->Name("vc2/fast/vine_1280x720")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
