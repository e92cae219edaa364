// The servo's latency: from the publication of a camera cloud (and the robot
// state of that instant) to the twist that answers it, at the paper's
// 256x144 resolution (the vine scene's start frame), over an in-process bus
// (memq) and over the real transport (udpm on this host, its own port: the
// servo node handles its bus on its own thread, as in unveil-servo, and the
// 392 KB cloud goes through LCM's fragmentation and the kernel).
// Baseline, measured in the same run: UnveilTask::setPoints on the same
// points alone (the v_c2 computation, which dominates). BM_CloudToTwist_Filtered:
// the same with the safety filter (unveil-servo's default).
//   build/bin/unveil-lcm-benchmark
// Goal: under 10 ms. The counters give each channel's message size.

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <string>
#include <cstdint>
#include <thread>

#include <benchmark/benchmark.h>
#include <lcm/lcm-cpp.hpp>

#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"
#include "lib/robot/robot_cell.h"
#include "lib/servo/servo_node.h"
#include "sim/study/closed_loop.h"

namespace {

struct Fixture {
  unveil::SceneDescription scene;
  unveil::StampedCloud cloud;
  unveil::RobotState state;
  Fixture() {
    scene = unveil::LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
    unveil::RaycastCamera camera(scene.geometry, scene.camera);
    const Eigen::Isometry3d X = unveil::CameraPose(unveil::RobotOf(scene), scene.start_joints);
    const unveil::ObservedFrame o = unveil::ObserveScene(&camera, X, unveil::ClosedLoopConfig().segmentation, 0.0,
                                                         &cloud.points.ooi_C, &cloud.points.obstacle_C);
    cloud.X_WC = X;
    cloud.intrinsics = o.frame.intrinsics;
    cloud.width = o.frame.bgr.cols;
    cloud.height = o.frame.bgr.rows;
    state.q = scene.start_joints;
    state.X_WC = X;
  }
};

const Fixture& Data() {
  static const Fixture fixture;
  return fixture;
}

void BM_Baseline_SetPoints(benchmark::State& s) {
  unveil::UnveilTask task(unveil::UnveilTaskParams::PaperExperiment());
  for (auto _ : s) task.setPoints(Data().cloud.points.ooi_C, Data().cloud.points.obstacle_C);
}
BENCHMARK(BM_Baseline_SetPoints)->Unit(benchmark::kMillisecond);

struct TwistInbox {
  long long got{0};
  std::int64_t last_utime{-1};
  void Handle(const lcm::ReceiveBuffer*, const std::string&, const unveil::twist_t* m) {
    ++got;
    last_utime = m->utime;
  }
};

// `filtered`: with the safety filter, unveil-servo's default (its map
// updated with each cloud, the twist filtered at the state's joints).
void CloudToTwist(benchmark::State& s, bool filtered) {
  lcm::LCM bus("memq://");
  unveil::ServoNodeConfig config;
  config.roi_center_W = Data().scene.roi_center_W;
  if (filtered) {
    config.safety = unveil::SafetyParams();
    config.cell = unveil::LoadRobotCellFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  }
  unveil::ServoNode servo(&bus, config);
  TwistInbox inbox;
  bus.subscribe(unveil::kTwistChannel, &TwistInbox::Handle, &inbox);
  const unveil::labelled_cloud_t cloud = unveil::ToCloudMessage(Data().cloud);
  unveil::robot_state_t state = unveil::ToRobotStateMessage(Data().state);
  for (auto _ : s) {
    const long long before = inbox.got;
    bus.publish(unveil::kCloudChannel, &cloud);  // encode, queue
    bus.publish(unveil::kRobotStateChannel, &state);
    while (inbox.got == before) bus.handle();  // decode, v_c2, v_c1, twist, decode
    ++state.utime;
  }
  s.counters["cloud_bytes"] = cloud.getEncodedSize();
  s.counters["state_bytes"] = state.getEncodedSize();
  s.counters["twist_bytes"] = unveil::ToTwistMessage(unveil::Twist::Zero(), 0).getEncodedSize();
  s.counters["status_bytes"] = unveil::ToStatusMessage(unveil::ServoStatus()).getEncodedSize();
  s.counters["points"] = cloud.num_points;
  if (filtered) s.counters["filter_changed"] = static_cast<double>(servo.counters().safety_changed);
  if (filtered && servo.counters().cell_mismatches > 0) s.SkipWithError("the state is off the cell's kinematics");
}
BENCHMARK_CAPTURE(CloudToTwist, unfiltered, false)->Name("BM_CloudToTwist")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(CloudToTwist, filtered, true)->Name("BM_CloudToTwist_Filtered")->Unit(benchmark::kMillisecond);

void BM_CloudToTwist_Udpm(benchmark::State& s) {
  // A port of this process's own (UNVEIL_LCM_URL overrides it), so that no
  // other run's traffic on this host mixes with the measured messages.
  const char* given = std::getenv("UNVEIL_LCM_URL");
  const std::string url = given ? std::string(given)
                                : "udpm://239.255.76.67:" + std::to_string(10000 + getpid() % 22768) +
                                      "?ttl=0&recv_buf_size=4194304";
  lcm::LCM servo_bus(url), camera_bus(url);
  if (!servo_bus.good() || !camera_bus.good()) {
    s.SkipWithError("udpm does not open here (no multicast route? see docs/lcm.md)");
    return;
  }
  unveil::ServoNodeConfig config;
  config.roi_center_W = Data().scene.roi_center_W;
  unveil::ServoNode servo(&servo_bus, config);
  std::atomic<bool> stop{false};
  std::thread servo_thread([&]() {
    while (!stop) servo.Spin(10);
  });
  TwistInbox inbox;
  camera_bus.subscribe(unveil::kTwistChannel, &TwistInbox::Handle, &inbox);
  const unveil::labelled_cloud_t cloud = unveil::ToCloudMessage(Data().cloud);
  unveil::robot_state_t state = unveil::ToRobotStateMessage(Data().state);
  long long lost = 0;
  for (auto _ : s) {
    camera_bus.publish(unveil::kCloudChannel, &cloud);
    camera_bus.publish(unveil::kRobotStateChannel, &state);
    // The twist that answers this state (a late one from an earlier, lost
    // round does not count); a second without it: lost, counted.
    while (inbox.last_utime != state.utime) {
      if (camera_bus.handleTimeout(1000) <= 0) {
        ++lost;
        break;
      }
    }
    ++state.utime;
  }
  stop = true;
  servo_thread.join();
  s.counters["lost"] = static_cast<double>(lost);
}
BENCHMARK(BM_CloudToTwist_Udpm)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
