// unveil-bench: the benchmarks whose case names stay fixed, so that results
// compare across commits. Report ratios between cases of one run
// (this machine is shared and noisy):
//   build/bin/unveil-bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
//   vc2/reference/vine_256x144, vc2/fast/vine_256x144 (stride 5),
//   vc2/reference/vine_1280x720, vc2/fast/vine_1280x720 (stride 1):
//     v_c2 of the two labelled clouds the simulated camera sees of the vine
//     scene, at its start pose (the stalk mostly hidden) and at a mid-run
//     pose of the experiment (t = 2 s, the stalk partly unveiled), as the
//     experiment's segmentation labels them: one iteration evaluates both.
//     Counters n, m, pairs n·m, active pairs: sums over the two clouds.
//   render/vine_256x144, render/vine_1280x720: the ray-cast camera (all its
//     threads) from the vine scene's start pose; render/plain_rayTest_256x144,
//     the baseline: the same rays, one thread, a plain loop of
//     btCollisionWorld::rayTest (Bullet's default convex cast, no shading).
//   render/plant_256x144, render/plant_1280x720: the Embree camera (all its
//     threads) on plant-capsicum's scene 1 with leaf grid 8 (a procedural
//     capsicum of 100k triangles and more, alpha-cut leaves) from its start
//     pose; render/plant_bullet_256x144: Bullet's ray test (the reference
//     engine, btBvhTriangleMeshShape) on the same; counter triangles.
//   render/vine_embree_256x144, render/vine_embree_1280x720: the vine scene
//     (primitives) through the Embree engine, beside render/vine_*.
//   loop/plant_1280x720_15hz, loop/plant_1280x720_30hz: the closed loop
//     (unveil+) on that plant scene with the camera at stride 1 and 15 or 30
//     frames a second, 2 s simulated; counter realtime (simulated seconds
//     per wall second: above 1 is faster than real time), decision_s (the
//     time in the controller's per-cloud decisions, v_c2 among them), and
//     per frame: n, m and the active pairs of v_c2.
//   perception/1280x720: segmentation and cloud conversion of the 1280x720
//     frame of the mid-run pose, as the camera sensor does it; its baseline
//     perception/cvtcolor_1280x720, OpenCV's BGR to HSV of the same frame.
//   loop/vine_256x144: control cycles of the experiment, each with a new
//     frame (render, segment, control, arm): the servo loop over 10 steps
//     with the camera at every step; counter time_per_cycle (s).
//   decision/paper_256x144, decision/mts_256x144, decision/nbv_256x144,
//     decision/nbv_oracle_256x144: one per-cloud decision of the controller
//     (setPointsAt) at the start pose, with its cloud at stride 5: paper's
//     v_c2; mts's nine views (rendered and segmented; the free camera's, no
//     manipulability term); nbv's cloud into its voxel map and its current
//     view and 16 candidates scored on it; nbv-oracle's current view and 16
//     candidates rendered from the scene (a new task each iteration, made
//     outside the timing, so that nbv decides every time).
//   safety/map_update_256x144, safety/map_update_1280x720: one cloud (the
//     start pose's, in the world) into the safety filter's voxel map (1 cm,
//     already holding it: the steady state of a servo that sees the same
//     scene); safety/map_update_octomap_256x144, the same cloud into an
//     OctoMap (1 cm, insertPointCloud with its ray casts), for comparison.
//     Counters: rays cast, voxel steps, voxels freed first by this cloud,
//     points left out (outside the map's box).
//   safety/filter: one filtered twist at the mid-run pose's joints, the map
//     holding the start and mid-run clouds (the default blind policy);
//     safety/filter_unseen, the same with the unseen policy (the start's
//     neighbourhood swept, then each iteration's own sweep at the mid-run
//     joints: the links' nearest unseen voxels); its baseline safety/arm_step,
//     the arm's own per-cycle work (ComputeJointVelocity) at the same joints.
//   collision/plant_clearance: one step of the collision accounting (every
//     moving body's signed clearance to each class, sim/scene_collision.h)
//     on the plant scene above, the arm where its closed loop put it after
//     2 s; its baseline collision/vine_clearance, the same on the vine
//     scene's primitives. Counter nearest_m, the smallest clearance.
#include <algorithm>
#include <limits>
#include <map>
#include <vector>

#include <octomap/OcTree.h>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "lib/controller/occlusion_field_fast.h"
#include "lib/controller/registry.h"
#include "lib/loop/servo_loop.h"
#include "lib/safety/safety_filter.h"
#include "sim/camera_sensor.h"
#include "sim/scene_collision.h"
#include "sim/study/closed_loop.h"
#include "sim/study/plant_scenes.h"
#include "sim/scene_world.h"
#include "sim/ur5e_robot.h"

namespace {

const unveil::ClosedLoopConfig& Experiment() {
  static const unveil::ClosedLoopConfig config = [] {
    unveil::ClosedLoopConfig c;
    c.scene = unveil::LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
    return c;
  }();
  return config;
}

unveil::RaycastCameraParams CameraAt(int stride) {
  unveil::RaycastCameraParams camera = Experiment().scene.camera;
  camera.stride = stride;
  return camera;
}

Eigen::Isometry3d StartPose() { return unveil::CameraPose(unveil::RobotOf(Experiment().scene), Experiment().scene.start_joints); }

// The experiment's camera pose at t = 2 s.
const Eigen::Isometry3d& MidRunPose() {
  static const Eigen::Isometry3d X_WC = [] {
    unveil::ClosedLoopConfig config = Experiment();
    config.t_max = 2.0;
    return unveil::RunClosedLoop(config).loop.X_WC;
  }();
  return X_WC;
}

struct Cloud {
  unveil::Points3 ooi, obstacles;
};

// The labelled clouds at the start and mid-run poses, rendered at `stride`.
const std::vector<Cloud>& VineClouds(int stride) {
  static std::map<int, std::vector<Cloud>> clouds;
  auto found = clouds.find(stride);
  if (found != clouds.end()) return found->second;
  unveil::RaycastCamera renderer(Experiment().scene.geometry, CameraAt(stride));
  std::vector<Cloud> both;
  for (const Eigen::Isometry3d& X_WC : {StartPose(), MidRunPose()}) {
    Cloud cloud;
    unveil::ObserveScene(&renderer, X_WC, Experiment().segmentation, 0.0, &cloud.ooi, &cloud.obstacles);
    both.push_back(std::move(cloud));
  }
  return clouds.emplace(stride, std::move(both)).first->second;
}

unveil::OcclusionFieldParams Params() { return unveil::UnveilTaskParams::PaperExperiment().occlusion; }

// v_c2 of each cloud by `evaluate`, the counters summed over them.
template <typename Evaluate>
void Vc2(benchmark::State& state, int stride, Evaluate&& evaluate) {
  const std::vector<Cloud>& clouds = VineClouds(stride);
  std::vector<unveil::OcclusionFieldResult> results(clouds.size());
  for (std::size_t k = 0; k < clouds.size(); ++k) results[k] = evaluate(k, clouds[k]);  // warm
  for (auto _ : state) {
    for (std::size_t k = 0; k < clouds.size(); ++k) {
      results[k] = evaluate(k, clouds[k]);
      benchmark::DoNotOptimize(results[k].v_c2);
    }
  }
  double n = 0, m = 0, pairs = 0, active = 0;
  for (const auto& r : results) {
    n += r.n;
    m += r.m;
    pairs += static_cast<double>(r.n) * r.m;
    active += r.active_pairs;
  }
  state.counters["n"] = n;
  state.counters["m"] = m;
  state.counters["pairs"] = pairs;
  state.counters["active_pairs"] = active;
}

void Vc2Reference(benchmark::State& state, int stride) {
  Vc2(state, stride, [](std::size_t, const Cloud& c) { return unveil::ComputeOcclusionField(Params(), c.ooi, c.obstacles); });
}

void Vc2Fast(benchmark::State& state, int stride) {
  unveil::OcclusionFieldWorkspace workspace;  // one, as a servo task's for its successive clouds
  Vc2(state, stride, [&](std::size_t, const Cloud& c) {
    return unveil::ComputeOcclusionFieldFast(Params(), c.ooi, c.obstacles, &workspace);
  });
}

void Render(benchmark::State& state, int stride, unveil::RayEngine engine = unveil::RayEngine::kAnalytic) {
  unveil::RaycastCameraParams params = CameraAt(stride);
  params.engine = engine;
  unveil::RaycastCamera camera(Experiment().scene.geometry, params);
  const Eigen::Isometry3d X_WC = StartPose();
  for (auto _ : state) benchmark::DoNotOptimize(camera.Render(X_WC).bgr.data);
  state.counters["threads"] = camera.threads();
}

// The baseline: the camera's rays through SceneWorld::CastRay on one world,
// Bullet's default (fast, inexact) convex ray test, nothing else.
void PlainRayTest(benchmark::State& state, int stride) {
  unveil::SceneWorld world;
  for (const auto& p : Experiment().scene.geometry.primitives) world.AddPrimitive(p);
  const unveil::RaycastCameraParams c = CameraAt(stride);
  const Eigen::Isometry3d X = StartPose();
  int hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (int r = 0; r < c.height; r += stride) {
      for (int col = 0; col < c.width; col += stride) {
        const Eigen::Vector3d d((col - c.intrinsics.cx) / c.intrinsics.fx, (r - c.intrinsics.cy) / c.intrinsics.fy, 1.0);
        hits += world.CastRay(X.translation(), X.translation() + c.max_depth * (X.linear() * d)).has_value();
      }
    }
    benchmark::DoNotOptimize(hits);
  }
  state.counters["hits"] = hits;
}

// plant-capsicum's scene 1 with leaves of grid 8 (over 100k triangles).
const unveil::SceneDescription& PlantBenchScene() {
  static const unveil::SceneDescription scene = [] {
    unveil::PlantSceneOptions options;
    options.leaf_grid = 8;
    return unveil::PlantScene(Experiment().scene, options, 1);
  }();
  return scene;
}

void RenderPlant(benchmark::State& state, int stride, unveil::RayEngine engine) {
  const unveil::SceneDescription& scene = PlantBenchScene();
  unveil::RaycastCameraParams params = scene.camera;
  params.stride = stride;
  params.engine = engine;
  unveil::RaycastCamera camera(scene.geometry, params);
  const Eigen::Isometry3d X_WC = unveil::CameraPose(unveil::RobotOf(scene), scene.start_joints);
  for (auto _ : state) benchmark::DoNotOptimize(camera.Render(X_WC).bgr.data);
  state.counters["threads"] = camera.threads();
  state.counters["triangles"] = static_cast<double>(scene.geometry.triangles());
}

void LoopPlant(benchmark::State& state, double camera_rate) {
  unveil::ClosedLoopConfig config = Experiment();
  config.scene = PlantBenchScene();
  config.scene.camera.stride = 1;
  config.camera_rate = camera_rate;
  config.t_max = 2.0;
  config.settle_hold = 1e9;  // (never settles: the whole 2 s each time)
  config.task.controller = "unveil+";
  double simulated = 0.0, decision_s = 0.0;
  double frames = 0.0, n = 0.0, m = 0.0, pairs = 0.0;  // per-frame sums
  for (auto _ : state) {
    const unveil::ServoLoopResult loop = unveil::RunClosedLoop(config, [&](const unveil::StepRecord& r) {
      if (!r.new_frame) return;
      frames += 1.0;
      n += r.diagnostics.n;
      m += r.diagnostics.m;
      pairs += r.diagnostics.active_pairs;
    }).loop;
    simulated += static_cast<double>(loop.steps) / config.control_rate;
    decision_s += loop.frame_time_s;
  }
  state.counters["realtime"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["decision_s"] = benchmark::Counter(decision_s, benchmark::Counter::kAvgIterations);
  state.counters["n"] = n / frames;
  state.counters["m"] = m / frames;
  state.counters["active_pairs"] = pairs / frames;
}

void Perception(benchmark::State& state) {
  unveil::RaycastCamera camera(Experiment().scene.geometry, CameraAt(1));
  const unveil::RenderedFrame frame = camera.Render(MidRunPose());
  unveil::Points3 ooi, obstacles;
  for (auto _ : state) {
    unveil::PerceiveFrame(frame, Experiment().segmentation, unveil::CameraCloudOptions(camera.params()), &ooi,
                          &obstacles);
    benchmark::DoNotOptimize(ooi.data());
  }
  state.counters["n"] = static_cast<double>(ooi.cols());
  state.counters["m"] = static_cast<double>(obstacles.cols());
}

// The baseline of perception/1280x720: OpenCV's BGR to HSV conversion of the
// same frame (the first step of the segmentation).
void CvtColor(benchmark::State& state) {
  unveil::RaycastCamera camera(Experiment().scene.geometry, CameraAt(1));
  const unveil::RenderedFrame frame = camera.Render(MidRunPose());
  cv::Mat hsv;
  for (auto _ : state) {
    cv::cvtColor(frame.bgr, hsv, cv::COLOR_BGR2HSV);
    benchmark::DoNotOptimize(hsv.data);
  }
}

void Loop(benchmark::State& state) {
  const unveil::ClosedLoopConfig& config = Experiment();
  unveil::CameraSensor camera(config.scene.geometry, config.scene.camera, config.segmentation);
  unveil::ServoLoopConfig loop = config.LoopConfig();
  loop.camera_rate = std::numeric_limits<double>::infinity();  // a new frame at every step
  constexpr int kCycles = 10;
  loop.t_max = (kCycles - 1) * loop.control_period;
  long long steps = 0;
  for (auto _ : state) {
    unveil::SimulatedUr5e arm(unveil::RobotOf(config.scene), config.scene.start_joints);
    unveil::UnveilTask task(config.TaskParams());
    steps += unveil::RunServoLoop(loop, &arm, &camera, &task).steps + 1;
  }
  state.counters["time_per_cycle"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["n"] = camera.last().n_ooi;
  state.counters["m"] = camera.last().n_obstacle;
}

void Decision(benchmark::State& state, const std::string& kind) {
  const unveil::ClosedLoopConfig& config = Experiment();
  const Cloud& cloud = VineClouds(5).front();
  // As the closed loop scores them: nbv by the true mask, mts by segmenting its views.
  const unveil::RenderedViewScorer truth(config.scene.geometry, config.scene.camera);
  const unveil::RenderedViewScorer segmented(config.scene.geometry, config.scene.camera, config.segmentation,
                                             config.faults);
  const unveil::ViewScorer& views = kind == "mts" ? segmented : truth;
  unveil::UnveilTaskParams params = config.TaskParams();
  unveil::ApplyControllerSpec(kind, &params.controller, &params.own);
  const Eigen::Isometry3d X_WC = StartPose();
  for (auto _ : state) {
    state.PauseTiming();  // (nbv's map is made with the task: not the decision's)
    unveil::UnveilTask task(params);
    state.ResumeTiming();
    task.setViewScorer(&views);
    task.setRoiCenter(X_WC.inverse() * config.scene.roi_center_W);
    task.setCameraPose(X_WC);
    task.setPointsAt(X_WC, cloud.ooi, cloud.obstacles);
    benchmark::DoNotOptimize(task.v_c2().data());
  }
}

// The experiment's joints at t = 2 s.
const unveil::Joints& MidRunJoints() {
  static const unveil::Joints q = [] {
    unveil::ClosedLoopConfig config = Experiment();
    config.t_max = 2.0;
    unveil::Joints last = config.scene.start_joints;
    unveil::RunClosedLoop(config, [&](const unveil::StepRecord& s) { last = s.arm->q; });
    return last;
  }();
  return q;
}

unveil::ClassifiedCloud StartCloud(int stride) {
  const Cloud& cloud = VineClouds(stride).front();
  return unveil::ClassifiedCloud(0.0, StartPose(), cloud.ooi, cloud.obstacles);
}

void MapUpdate(benchmark::State& state, int stride) {
  const unveil::ClassifiedCloud cloud = StartCloud(stride);
  unveil::VoxelMap map;
  map.Insert(cloud);
  for (auto _ : state) map.Insert(cloud);
  state.counters["points"] = static_cast<double>(cloud.ooi_C.cols() + cloud.obstacle_C.cols());
  state.counters["occupied"] = static_cast<double>(map.occupied());
  state.counters["rays"] = static_cast<double>(map.last_rays().rays);
  state.counters["steps"] = static_cast<double>(map.last_rays().steps);
  state.counters["freed"] = static_cast<double>(map.last_rays().freed);
  state.counters["outside"] = static_cast<double>(map.last_rays().outside);
}

void MapUpdateOctomap(benchmark::State& state, int stride) {
  const unveil::ClassifiedCloud cloud = StartCloud(stride);
  octomap::Pointcloud points;
  for (const unveil::Points3* part : {&cloud.ooi_C, &cloud.obstacle_C}) {
    for (Eigen::Index k = 0; k < part->cols(); ++k) {
      const Eigen::Vector3d p = cloud.X_WC * part->col(k);
      points.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    }
  }
  const Eigen::Vector3d o = cloud.X_WC.translation();
  const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
  octomap::OcTree tree(unveil::VoxelMapParams().voxel_size);
  tree.insertPointCloud(points, origin, unveil::VoxelMapParams().max_range);
  for (auto _ : state) tree.insertPointCloud(points, origin, unveil::VoxelMapParams().max_range);
  state.counters["points"] = static_cast<double>(points.size());
}

unveil::MapSafetyFilter MakeMidRunFilter(unveil::UnknownSpace unknown) {
  const unveil::Ur5eModel model = unveil::RobotOf(Experiment().scene);
  unveil::SafetyParams params;
  params.unknown = unknown;
  unveil::MapSafetyFilter f(model, unveil::Ur5eBodies(model, Experiment().scene.bodies), params);
  f.Sweep(Experiment().scene.start_joints);  // (unseen: the start's neighbourhood)
  f.AddCloud(StartCloud(5));
  const Cloud& mid = VineClouds(5).back();
  f.AddCloud(unveil::ClassifiedCloud(0.0, MidRunPose(), mid.ooi, mid.obstacles));
  return f;
}

unveil::MapSafetyFilter& MidRunFilter(unveil::UnknownSpace unknown) {
  static unveil::MapSafetyFilter blind = MakeMidRunFilter(unveil::UnknownSpace::kBlindZoneOccupied);
  static unveil::MapSafetyFilter unseen = MakeMidRunFilter(unveil::UnknownSpace::kUnseenOccupied);
  return unknown == unveil::UnknownSpace::kUnseenOccupied ? unseen : blind;
}

unveil::Twist TowardTheRoi() {
  unveil::Twist V = unveil::Twist::Zero();
  V.head<3>() = 0.1 * (MidRunPose().inverse() * Experiment().scene.roi_center_W).normalized();
  V[5] = 0.2;
  return V;
}

void SafetyFilterStep(benchmark::State& state, unveil::UnknownSpace unknown) {
  unveil::MapSafetyFilter& filter = MidRunFilter(unknown);
  const unveil::Twist V = TowardTheRoi();
  for (auto _ : state) benchmark::DoNotOptimize(filter.FilterAt(V, MidRunJoints()).data());
  state.counters["constraints"] = filter.last().constraints;
  state.counters["map_clearance"] = filter.last().map_clearance;
}

void ArmStep(benchmark::State& state) {
  const unveil::Ur5eModel model = unveil::RobotOf(Experiment().scene);
  const unveil::Twist V = TowardTheRoi();
  for (auto _ : state) benchmark::DoNotOptimize(unveil::ComputeJointVelocity(model, MidRunJoints(), V).qdot.data());
}

// The collision accounting of one step: every moving body's clearance to
// each class of the scene, with the arm where a run put it after 2 s. The
// vine scene's primitives are the baseline for the plant's meshes.
void Clearance(benchmark::State& state, bool plant) {
  unveil::ClosedLoopConfig config = Experiment();
  if (plant) config.scene = PlantBenchScene();
  config.t_max = 2.0;
  unveil::Joints q = config.scene.start_joints;
  unveil::RunClosedLoop(config, [&](const unveil::StepRecord& s) { q = s.arm->q; });
  const unveil::Ur5eModel model = unveil::RobotOf(config.scene);
  const unveil::SceneCollision scene(config.scene.geometry);
  const std::vector<unveil::RobotBody> bodies = unveil::Ur5eBodies(model, config.scene.bodies);
  const std::vector<unveil::PlacedBody> placed = unveil::PlaceBodies(model, bodies, q);
  double nearest = std::numeric_limits<double>::infinity();
  for (auto _ : state) {
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (bodies[b].fixed()) continue;
      const auto clearance = scene.Clearance(placed[b]);
      nearest = std::min(nearest, *std::min_element(clearance.begin(), clearance.end()));
    }
  }
  state.counters["nearest_m"] = nearest;
}

}  // namespace

BENCHMARK_CAPTURE(MapUpdate, map_update_256x144, 5)->Name("safety/map_update_256x144")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(MapUpdate, map_update_1280x720, 1)->Name("safety/map_update_1280x720")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(MapUpdateOctomap, map_update_octomap_256x144, 5)
    ->Name("safety/map_update_octomap_256x144")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(SafetyFilterStep, blind, unveil::UnknownSpace::kBlindZoneOccupied)
    ->Name("safety/filter")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SafetyFilterStep, unseen, unveil::UnknownSpace::kUnseenOccupied)
    ->Name("safety/filter_unseen")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(ArmStep)->Name("safety/arm_step")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Clearance, vine, false)->Name("collision/vine_clearance")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Clearance, plant, true)->Name("collision/plant_clearance")->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(Decision, paper_256x144, "paper")
    ->Name("decision/paper_256x144")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Decision, mts_256x144, "mts")
    ->Name("decision/mts_256x144")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Decision, nbv_256x144, "nbv")
    ->Name("decision/nbv_256x144")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Decision, nbv_oracle_256x144, "nbv-oracle")
    ->Name("decision/nbv_oracle_256x144")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Vc2Reference, vine_256x144, 5)->Name("vc2/reference/vine_256x144")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Vc2Fast, vine_256x144, 5)->Name("vc2/fast/vine_256x144")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Vc2Reference, vine_1280x720, 1)
    ->Name("vc2/reference/vine_1280x720")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(Vc2Fast, vine_1280x720, 1)->Name("vc2/fast/vine_1280x720")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Render, vine_256x144, 5)->Name("render/vine_256x144")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(Render, vine_1280x720, 1)->Name("render/vine_1280x720")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(PlainRayTest, plain_rayTest_256x144, 5)
    ->Name("render/plain_rayTest_256x144")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RenderPlant, plant_256x144, 5, unveil::RayEngine::kEmbree)
    ->Name("render/plant_256x144")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(RenderPlant, plant_1280x720, 1, unveil::RayEngine::kEmbree)
    ->Name("render/plant_1280x720")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(RenderPlant, plant_bullet_256x144, 5, unveil::RayEngine::kBullet)
    ->Name("render/plant_bullet_256x144")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Render, vine_embree_256x144, 5, unveil::RayEngine::kEmbree)
    ->Name("render/vine_embree_256x144")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Render, vine_embree_1280x720, 1, unveil::RayEngine::kEmbree)
    ->Name("render/vine_embree_1280x720")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(LoopPlant, plant_1280x720_15hz, 15.0)
    ->Name("loop/plant_1280x720_15hz")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(LoopPlant, plant_1280x720_30hz, 30.0)
    ->Name("loop/plant_1280x720_30hz")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(Perception)->Name("perception/1280x720")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(CvtColor)->Name("perception/cvtcolor_1280x720")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(Loop)->Name("loop/vine_256x144")->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
