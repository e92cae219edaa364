#include <algorithm>
#include <chrono>
#include <map>
#include <thread>
#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "test/temp_path.h"
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "lib/lcm/channels.h"
#include "lib/lcm/log_event.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"
#include "lib/replay/lcm_log_replay.h"
#include "lib/robot/robot_cell.h"
#include "lib/safety/safety_filter.h"
#include "lib/servo/servo_node.h"
#include "sim/lcm/sim_node.h"
#include "sim/lcm/sim_process.h"
#include "test/bad_messages.h"

namespace unveil {
namespace {

// The simulator and the servo as LCM nodes on one in-process bus, in lock
// step: the servo cannot tell the simulator from a robot; everything goes
// through the messages.
class LcmLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(bus_.good());
    sim_config_.scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
    servo_config_.roi_center_W = sim_config_.scene.roi_center_W;
    servo_config_.task.reaching.roi_radius = sim_config_.scene.roi_radius;
    sim_ = std::make_unique<SimNode>(&bus_, sim_config_);
    servo_ = std::make_unique<ServoNode>(&bus_, servo_config_);
  }
  void Drain() { DrainBus(&bus_); }
  void Run(int steps) {
    for (int i = 0; i < steps; ++i) sim_->LockStep(&bus_);
  }
  lcm::LCM bus_{"memq://"};
  SimNodeConfig sim_config_;
  ServoNodeConfig servo_config_;
  std::unique_ptr<SimNode> sim_;
  std::unique_ptr<ServoNode> servo_;
};

TEST_F(LcmLoop, UnveilsThroughMessages) {
  Run(3000);  // 6 s
  const int first = sim_->first_frame().n_ooi, last = sim_->last_frame().n_ooi;
  std::printf("through LCM: stalk points %d -> %d, distance %.3f m, servo state %d\n", first, last,
              (sim_->X_WC().inverse() * sim_config_.scene.roi_center_W).norm(),
              static_cast<int>(servo_->status().state));
  EXPECT_LE(first, 12);  // mostly hidden (9 of the unoccluded stalk's ~50 pixels)
  EXPECT_GE(last, 4 * std::max(1, first));
  EXPECT_LE((sim_->X_WC().inverse() * sim_config_.scene.roi_center_W).norm(), sim_config_.scene.roi_radius + 0.01);
  EXPECT_EQ(servo_->counters().states, 3000);
  EXPECT_EQ(servo_->counters().twists, 3000);
  EXPECT_EQ(sim_->counters().twists, 3000);
  EXPECT_EQ(servo_->counters().clouds, sim_->counters().frames);
  EXPECT_EQ(sim_->counters().stopped_steps, 0);  // the first command arrives before the first step
}

// unveil-sim's process counts what the arm touches, as every closed loop
// does: over the first second of the vine run nothing is hit, and the
// nearest the moving bodies come to the table is the shoulder's underside,
// 162.5 − 75 = 87.5 mm above the base plane whatever the joints.
TEST_F(LcmLoop, TheSimulatorsProcessCountsCollisions) {
  SimProcessOptions options;
  options.t_max = 1.0;
  options.speed = 100.0;
  const SimProcessResult r = RunSimProcess(&bus_, sim_.get(), sim_config_, options, [] { return false; });
  ASSERT_TRUE(r.collisions);
  EXPECT_EQ(r.collisions->collision_steps, 0);
  EXPECT_EQ(r.collisions->leaf_contact_steps, 0);
  EXPECT_NEAR(r.collisions->clearance[static_cast<std::size_t>(ObjectClass::kEnv)], 0.0875, 1e-4);
  EXPECT_GT(r.collisions->clearance[static_cast<std::size_t>(ObjectClass::kLeaf)], 0.1);
  ASSERT_TRUE(r.joint_limit_steps);
  EXPECT_EQ(*r.joint_limit_steps, 0);

  SimNodeConfig unaccounted = sim_config_;
  unaccounted.account_collisions = false;
  servo_.reset();
  sim_ = std::make_unique<SimNode>(&bus_, unaccounted);
  servo_ = std::make_unique<ServoNode>(&bus_, servo_config_);
  EXPECT_FALSE(RunSimProcess(&bus_, sim_.get(), unaccounted, options, [] { return false; }).collisions);
}

// The servo publishes what it runs with at start and every second; its
// "settled" is the loop's settle detector (the twist under the threshold
// for settle_hold), and the status says since when the twist is quiet.
TEST_F(LcmLoop, ParametersPublishedAndSettledSinceTheQuietStretch) {
  struct Watcher {
    std::vector<servo_params_t> params;
    std::vector<servo_status_t> statuses;
    void Params(const lcm::ReceiveBuffer*, const std::string&, const servo_params_t* m) { params.push_back(*m); }
    void Status(const lcm::ReceiveBuffer*, const std::string&, const servo_status_t* m) { statuses.push_back(*m); }
  } watcher;
  lcm::Subscription* a = bus_.subscribe(kServoParamsChannel, &Watcher::Params, &watcher);
  lcm::Subscription* b = bus_.subscribe(kServoStatusChannel, &Watcher::Status, &watcher);
  servo_.reset();
  servo_ = std::make_unique<ServoNode>(&bus_, servo_config_);  // its first parameters go to the watcher
  int steps = 0;
  while (servo_->status().state != ServoState::kSettled && steps < 10000) {
    Run(1);
    ++steps;
  }
  bus_.unsubscribe(a);
  bus_.unsubscribe(b);
  ASSERT_EQ(servo_->status().state, ServoState::kSettled) << "not settled in 20 s";
  // At start, then at utime 1 s, 2 s, ... of the robot states handled.
  const long long seconds = (steps - 1) / 500;
  EXPECT_EQ(static_cast<long long>(watcher.params.size()), 1 + seconds);
  EXPECT_EQ(watcher.params.front().utime, 0);
  std::string why;
  const auto params = FromParamsMessage(watcher.params.back(), &why);
  ASSERT_TRUE(params.has_value()) << why;
  const nlohmann::json json = nlohmann::json::parse(params->parameters_json);
  EXPECT_EQ(params->controller, "paper");
  EXPECT_EQ(json.at("d_0").get<double>(), servo_config_.task.occlusion.d_0);
  EXPECT_EQ(json.at("roi_radius").get<double>(), servo_config_.task.reaching.roi_radius);
  EXPECT_EQ(json.at("settle_threshold").get<double>(), servo_config_.settle_threshold);
  EXPECT_EQ(json.at("settle_hold").get<double>(), servo_config_.settle_hold);
  // The first settled status: 500 quiet cycles (1 s at 2 ms), counted from the stretch's first state.
  const servo_status_t& settled = watcher.statuses.back();
  ASSERT_EQ(settled.state, int{servo_status_t::STATE_SETTLED});  // (a copy: lcm-gen constants have no definition)
  ASSERT_GE(settled.quiet_since_utime, 0);
  EXPECT_EQ(settled.utime - settled.quiet_since_utime, 499 * 2000);
  std::printf("settled at %.3f s, quiet since %.3f s; %zu parameter messages\n", settled.utime * 1e-6,
              settled.quiet_since_utime * 1e-6, watcher.params.size());
}

// The status goes out at its rate (50 Hz) and at once when the servo's state
// or reason changes, so a monitor never misses a transition.
TEST_F(LcmLoop, StatusAtItsRateAndAtOnceOnAChange) {
  struct Watcher {
    std::vector<servo_status_t> got;
    void Handle(const lcm::ReceiveBuffer*, const std::string&, const servo_status_t* m) { got.push_back(*m); }
  } watcher;
  lcm::Subscription* sub = bus_.subscribe(kServoStatusChannel, &Watcher::Handle, &watcher);
  int changes = 0, missed = 0;
  ServoStatus previous;
  for (int i = 0; i < 1000; ++i) {  // 2 s
    Run(1);
    const ServoStatus& now = servo_->status();
    if (i > 0 && (now.state != previous.state || now.diagnostics.status != previous.diagnostics.status)) {
      ++changes;
      if (watcher.got.empty() || watcher.got.back().utime != now.utime) ++missed;
    }
    previous = now;
  }
  bus_.unsubscribe(sub);
  std::printf("%zu statuses in 2 s, %d changes of state\n", watcher.got.size(), changes);
  EXPECT_GT(changes, 0);  // waiting -> reaching at least
  EXPECT_EQ(missed, 0);
  EXPECT_GE(static_cast<int>(watcher.got.size()), 100);  // 50 Hz for 2 s
  EXPECT_LE(static_cast<int>(watcher.got.size()), 100 + changes + 1);
  EXPECT_EQ(static_cast<long long>(watcher.got.size()), servo_->counters().statuses);
}

// The servo dies mid-run: the arm stops within the command timeout (100 ms)
// and the simulator goes on; a new servo takes over and the arm moves again.
TEST_F(LcmLoop, ServoLossStopsTheArmAndANewServoTakesOver) {
  Run(200);
  ASSERT_FALSE(sim_->stopped());
  servo_.reset();  // as kill -9: no more commands
  int steps_to_stop = 0;
  while (!sim_->stopped() && steps_to_stop < 1000) {
    Run(1);
    ++steps_to_stop;
  }
  EXPECT_LE(steps_to_stop / sim_config_.control_rate, sim_config_.command_timeout + 0.004);
  const Joints held = sim_->q();
  Run(100);
  EXPECT_TRUE(sim_->stopped());
  EXPECT_EQ(sim_->q(), held);  // the arm does not move without commands
  servo_ = std::make_unique<ServoNode>(&bus_, servo_config_);
  Run(100);
  EXPECT_FALSE(sim_->stopped());
  EXPECT_NE(sim_->q(), held);
}

// Garbage on every channel: wrong fingerprints, truncated messages, NaN
// fields. Each is counted and ignored; nothing crashes, and the loop goes on.
TEST_F(LcmLoop, BadMessagesAreCountedAndIgnored) {
  Run(10);
  PublishBadMessages(&bus_, sim_config_.scene.start_joints);
  Drain();
  EXPECT_EQ(servo_->counters().bad_clouds, kBadMessagesPerChannel);
  EXPECT_EQ(servo_->counters().bad_states, kBadMessagesPerChannel);
  EXPECT_EQ(sim_->counters().bad_twists, kBadMessagesPerChannel);
  EXPECT_NE(sim_->counters().last_error.find("not finite"), std::string::npos);
  EXPECT_EQ(servo_->counters().states, 10);  // none of them was taken for a state
  Run(10);
  EXPECT_FALSE(sim_->stopped());
  EXPECT_TRUE(sim_->q().allFinite());
  EXPECT_TRUE(servo_->task().twist().allFinite());
}

// A cloud whose exposure utime is not after the last one's (reordered on the
// bus, sent twice) is refused, counted and said: the servo keeps the newer
// view. A robot clock that goes back (a restarted robot) starts the order again.
TEST_F(LcmLoop, CloudsWhoseTimestampsGoBackAreRefused) {
  Run(100);
  const long long clouds = servo_->counters().clouds;
  ASSERT_GT(clouds, 2);
  // A cloud from the past, with an obstacle on the ray of its one OOI point:
  // taken, it would give a v_c2 of its own.
  StampedCloud old;
  old.utime = 1;  // before every cloud of the run but its first
  old.X_WC = sim_->X_WC();
  old.points.ooi_C = Eigen::Vector3d(0.0, 0.0, 0.5);
  old.points.obstacle_C = Eigen::Vector3d(0.003, 0.0, 0.25);
  const std::vector<char> bytes = Encode(ToCloudMessage(old));
  const Twist v_c2 = servo_->task().v_c2();
  bus_.publish(kCloudChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
  bus_.publish(kCloudChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
  Drain();
  EXPECT_EQ(servo_->counters().out_of_order_clouds, 2);
  EXPECT_EQ(servo_->counters().clouds, clouds);
  EXPECT_EQ(servo_->task().v_c2(), v_c2);
  EXPECT_NE(servo_->counters().last_error.find("is not after the last cloud's"), std::string::npos)
      << servo_->counters().last_error;

  // The robot restarts: its clock begins again, and so do the clouds'.
  RobotState restarted;
  restarted.utime = 1000;
  restarted.q = sim_->q();
  restarted.X_WC = sim_->X_WC();
  const std::vector<char> state = Encode(ToRobotStateMessage(restarted));
  bus_.publish(kRobotStateChannel, state.data(), static_cast<unsigned>(state.size()));
  Drain();
  EXPECT_EQ(servo_->counters().clock_resets, 1);
  bus_.publish(kCloudChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
  Drain();
  EXPECT_EQ(servo_->counters().clouds, clouds + 1);
  EXPECT_NE(servo_->task().v_c2(), v_c2);  // the same cloud is taken now
  EXPECT_TRUE(servo_->task().v_c2().allFinite());
}

// A twist computed for a robot state older than the command timeout (a
// servo that stalled and works through its backlog), or stamped later than
// the robot's clock, is not executed: counted and said.
TEST_F(LcmLoop, StaleTwistsAreNotExecuted) {
  Run(200);
  const long long twists = sim_->counters().twists;
  Twist V;
  V << 0.5, 0, 0, 0, 0, 0;
  for (const std::int64_t utime : {sim_->utime() - 150000, sim_->utime() + 150000}) {
    const twist_t old = ToTwistMessage(V, utime);
    bus_.publish(kTwistChannel, &old);
    Drain();
  }
  EXPECT_EQ(sim_->counters().stale_twists, 2);
  EXPECT_EQ(sim_->counters().twists, twists);
  EXPECT_NE(sim_->counters().last_error.find("stale, not executed"), std::string::npos) << sim_->counters().last_error;
  const twist_t fresh = ToTwistMessage(V, sim_->utime());  // the current state's: executed
  bus_.publish(kTwistChannel, &fresh);
  Drain();
  EXPECT_EQ(sim_->counters().twists, twists + 1);
}

// Clouds lost (30 %) and late (200 ms) on the way: the servo keeps its
// limits, commands zero while its cloud is stale, and still unveils.
TEST_F(LcmLoop, LostAndLateCloudsAreSurvived) {
  sim_config_.cloud_loss = 0.3;
  sim_config_.cloud_delay = 0.2;
  servo_.reset();
  sim_ = std::make_unique<SimNode>(&bus_, sim_config_);
  servo_ = std::make_unique<ServoNode>(&bus_, servo_config_);
  double max_v = 0.0, max_w = 0.0;
  int stale = 0;
  for (int i = 0; i < 4000; ++i) {
    Run(1);
    const ServoStatus& s = servo_->status();
    max_v = std::max(max_v, servo_->task().twist().head<3>().norm());
    max_w = std::max(max_w, servo_->task().twist().tail<3>().norm());
    stale += s.diagnostics.status == TaskStatus::kNoCloud ? 1 : 0;
  }
  std::printf("lost %lld of %lld clouds, %d stale cycles, stalk points %d -> %d\n", sim_->counters().clouds_lost,
              sim_->counters().frames, stale, sim_->first_frame().n_ooi, sim_->last_frame().n_ooi);
  EXPECT_GT(sim_->counters().clouds_lost, sim_->counters().frames / 5);
  EXPECT_LE(max_v, servo_config_.task.max_linear_speed + 1e-12);
  EXPECT_LE(max_w, servo_config_.task.max_angular_speed + 1e-12);
  EXPECT_GT(stale, 0);  // the first 200 ms at least: no cloud yet
  // Unveiled despite the losses: measured 9 -> 33 (the clean run of
  // UnveilsThroughMessages reaches 4x and more).
  EXPECT_GE(sim_->last_frame().n_ooi, 3 * std::max(1, sim_->first_frame().n_ooi));
}

// With the camera on a worker thread (unveil-sim's mode), a frame arrives
// after its exposure step, stamped with that step's time and camera pose; the
// states go on meanwhile; a frame due while one is rendering is skipped.
// The simulator node's camera is the in-process experiment's (CameraSensor):
// a D435's depth artefacts (unveil-sim --depth-artefacts d435) reach the
// servo over LCM exactly as the camera makes them in process, and change
// the cloud.
TEST_F(LcmLoop, TheNodesCameraIsTheExperimentsWithItsFaults) {
  struct Watcher {
    std::vector<StampedCloud> clouds;
    void Cloud(const lcm::ReceiveBuffer* b, const std::string&) {
      labelled_cloud_t m;
      ASSERT_GE(m.decode(b->data, 0, static_cast<int>(b->data_size)), 0);
      clouds.push_back(*FromCloudMessage(m, nullptr));
    }
  };
  auto first_cloud = [this](const SimNodeConfig& config) {
    Watcher watcher;
    lcm::Subscription* s = bus_.subscribe(kCloudChannel, &Watcher::Cloud, &watcher);
    servo_.reset();
    sim_ = std::make_unique<SimNode>(&bus_, config);
    Run(1);
    bus_.unsubscribe(s);
    EXPECT_EQ(watcher.clouds.size(), 1u);
    return watcher.clouds.empty() ? StampedCloud() : watcher.clouds.front();
  };
  const StampedCloud clean = first_cloud(sim_config_);
  SimNodeConfig d435 = sim_config_;
  ApplyDepthArtefacts("d435", &d435.scene.camera, &d435.faults);
  const StampedCloud faulty = first_cloud(d435);
  CameraSensor camera(d435.scene.geometry, d435.scene.camera, d435.segmentation, d435.faults, d435.depth_cleaning);
  const ClassifiedCloud in_process = *camera.Observe(faulty.X_WC, 0.0);
  // (The message carries float coordinates.)
  ASSERT_EQ(faulty.points.obstacle_C.cols(), in_process.obstacle_C.cols());
  ASSERT_EQ(faulty.points.ooi_C.cols(), in_process.ooi_C.cols());
  EXPECT_TRUE(faulty.points.obstacle_C.isApprox(in_process.obstacle_C.cast<float>().cast<double>(), 1e-7));
  EXPECT_TRUE(faulty.points.ooi_C.isApprox(in_process.ooi_C.cast<float>().cast<double>(), 1e-7));
  EXPECT_NE(faulty.points.obstacle_C.cols(), clean.points.obstacle_C.cols());  // the artefacts are in it
  std::printf("first cloud: %ld obstacle points clean, %ld with a D435's depth artefacts\n",
              static_cast<long>(clean.points.obstacle_C.cols()), static_cast<long>(faulty.points.obstacle_C.cols()));
}

TEST_F(LcmLoop, AsyncCameraStampsFramesWithTheirExposure) {
  sim_config_.async_camera = true;
  servo_.reset();
  sim_ = std::make_unique<SimNode>(&bus_, sim_config_);
  servo_ = std::make_unique<ServoNode>(&bus_, servo_config_);
  struct Watcher {
    std::map<std::int64_t, Eigen::Isometry3d> states;  // utime -> X_WC
    int clouds{0}, mismatched{0}, before_their_state{0};
    std::int64_t max_lag{0};  // utime of the latest state minus the cloud's, at its arrival
    void State(const lcm::ReceiveBuffer* b, const std::string&) {
      robot_state_t m;
      ASSERT_GE(m.decode(b->data, 0, static_cast<int>(b->data_size)), 0);
      states[m.utime] = FromRobotStateMessage(m, nullptr)->X_WC;
    }
    void Cloud(const lcm::ReceiveBuffer* b, const std::string&) {
      labelled_cloud_t m;
      ASSERT_GE(m.decode(b->data, 0, static_cast<int>(b->data_size)), 0);
      ++clouds;
      const auto cloud = FromCloudMessage(m, nullptr);
      const auto state = states.find(m.utime);
      if (state == states.end()) {
        ++before_their_state;
        return;
      }
      if (!cloud->X_WC.isApprox(state->second, 1e-12)) ++mismatched;
      max_lag = std::max(max_lag, states.rbegin()->first - m.utime);
    }
  } watcher;
  lcm::Subscription* a = bus_.subscribe(kRobotStateChannel, &Watcher::State, &watcher);
  lcm::Subscription* b = bus_.subscribe(kCloudChannel, &Watcher::Cloud, &watcher);
  long long due = 0;
  for (int i = 0; i < 5000 && sim_->counters().clouds_published < 4; ++i) {
    due += IsFrameStep(i, sim_config_.camera_rate, sim_config_.control_rate) ? 1 : 0;
    Run(1);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  bus_.unsubscribe(a);
  bus_.unsubscribe(b);
  const SimNodeCounters& c = sim_->counters();
  std::printf("async camera: %lld frames due, %lld taken, %lld skipped, %lld published; largest lag %.1f ms\n", due,
              c.frames, c.frames_skipped, c.clouds_published, watcher.max_lag * 1e-3);
  EXPECT_GE(c.clouds_published, 4);
  EXPECT_EQ(watcher.clouds, c.clouds_published);
  EXPECT_EQ(c.frames + c.frames_skipped, due);
  EXPECT_LE(c.clouds_published, c.frames);
  EXPECT_GE(c.clouds_published, c.frames - 1);  // at most one still rendering
  EXPECT_EQ(watcher.before_their_state, 0);
  EXPECT_EQ(watcher.mismatched, 0);
  EXPECT_GT(watcher.max_lag, 0);  // delivered after its exposure, with states in between
  EXPECT_EQ(servo_->counters().clouds, c.clouds_published);
}

// Records every message of `steps` lock-step steps, as lcm-logger would;
// returns the span of the receive timestamps (us).
std::int64_t RecordRun(lcm::LCM* bus, const std::string& path, int steps,
                       const std::function<void(int)>& run) {
  struct Recorder {
    lcm::LogFile* log;
    std::int64_t first{-1}, last{-1};
    void Handle(const lcm::ReceiveBuffer* b, const std::string& channel) {
      WriteLogEvent(log, channel, b->data, static_cast<int>(b->data_size), b->recv_utime);
      if (first < 0) first = b->recv_utime;
      last = b->recv_utime;
    }
  };
  lcm::LogFile log(path, "w");
  EXPECT_TRUE(log.good());
  Recorder recorder{&log};
  lcm::Subscription* all = bus->subscribe(".*", &Recorder::Handle, &recorder);
  run(steps);
  bus->unsubscribe(all);
  return recorder.last - recorder.first;
}

// A complete log of a run (every message, in the order the nodes exchanged
// them) replays offline to exactly the twists the run published.
TEST_F(LcmLoop, ReplayOfACompleteLogIsExact) {
  const std::string path = TempPath("unveil_loop_test", ".lcm");
  RecordRun(&bus_, path, 1500, [this](int n) { Run(n); });  // 3 s
  std::ostringstream csv;
  const LogReplaySummary s = ReplayLcmLog(path, servo_config_, &csv);
  EXPECT_EQ(s.states, 1500);
  EXPECT_EQ(s.clouds, sim_->counters().frames);
  EXPECT_EQ(s.twists_compared, 1500);
  EXPECT_EQ(s.twists_differing, 0);
  EXPECT_EQ(s.max_difference, 0.0);  // bit for bit
  const std::string text = csv.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), s.clouds + 1);
  std::remove(path.c_str());
}

// A run with the safety filter in the servo replays, with the same filter
// (unveil-replay --safety on), to exactly the twists it published; without
// it, to others: the filter acted on the run.
TEST_F(LcmLoop, ReplayOfAFilteredRunIsExact) {
  servo_config_.cell = LoadRobotCellFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  servo_config_.safety = SafetyParams();
  servo_ = std::make_unique<ServoNode>(&bus_, servo_config_);
  const std::string path = TempPath("unveil_loop_safety_test", ".lcm");
  RecordRun(&bus_, path, 1000, [this](int n) { Run(n); });  // 2 s
  ASSERT_GT(servo_->counters().safety_changed, 0);
  EXPECT_EQ(servo_->counters().cell_mismatches, 0);
  std::ostringstream csv, unfiltered_csv;
  const LogReplaySummary s = ReplayLcmLog(path, servo_config_, &csv);
  EXPECT_EQ(s.twists_compared, 1000);
  EXPECT_EQ(s.twists_differing, 0);
  EXPECT_EQ(s.max_difference, 0.0);
  ServoNodeConfig unfiltered = servo_config_;
  unfiltered.safety.reset();
  const LogReplaySummary u = ReplayLcmLog(path, unfiltered, &unfiltered_csv);
  EXPECT_EQ(u.twists_compared, 1000);
  EXPECT_GT(u.twists_differing, 0);
  std::remove(path.c_str());
}

// A servo that falls behind (here: the simulator runs three steps between
// two drains of the bus) answers only the newest state of each batch; its
// own log (--log) replays to exactly the twists it published, with the
// safety filter's map of each batch, and to none for the states it did
// not answer.
TEST_F(LcmLoop, ReplayOfABehindServosOwnLogIsExact) {
  servo_config_.cell = LoadRobotCellFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  servo_config_.safety = SafetyParams();
  const std::string path = TempPath("unveil_loop_behind_test", ".lcm");
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    long long event_utime = 0;
    servo_ = std::make_unique<ServoNode>(&bus_, servo_config_,
                                         [&log, &event_utime](const std::string& channel, const void* data, int size) {
                                           WriteLogEvent(&log, channel, data, size, ++event_utime);
                                         });
    for (int i = 0; i < 1500; ++i) {  // 3 s
      sim_->Publish();
      if (i % 3 == 2) Drain();
      sim_->Advance();
    }
  }
  const ServoNodeCounters& c = servo_->counters();
  EXPECT_EQ(c.states, 1500);
  EXPECT_EQ(c.twists, 500);
  EXPECT_EQ(c.superseded_states, 1000);
  EXPECT_GT(c.safety_changed, 0);
  EXPECT_GE(sim_->last_frame().n_ooi, 3 * std::max(1, sim_->first_frame().n_ooi));  // it still unveils
  std::ostringstream csv;
  const LogReplaySummary s = ReplayLcmLog(path, servo_config_, &csv);
  EXPECT_EQ(s.states, 1500);
  EXPECT_EQ(s.clouds, c.clouds);
  EXPECT_EQ(s.twists_replayed, 500);
  EXPECT_EQ(s.twists_compared, 500);
  EXPECT_EQ(s.twists_differing, 0);
  EXPECT_EQ(s.max_difference, 0.0);
  std::printf("behind by 3 states: %lld twists for %lld states, stalk points %d -> %d\n", c.twists, c.states,
              sim_->first_frame().n_ooi, sim_->last_frame().n_ooi);
  std::remove(path.c_str());
}

// --realtime: the events come at the pace of their recorded timestamps, with
// the same results as the replay as fast as possible.
TEST_F(LcmLoop, RealtimeReplayFollowsTheRecordedClockWithTheSameResults) {
  const std::string path = TempPath("unveil_loop_realtime_test", ".lcm");
  const std::int64_t span_us = RecordRun(&bus_, path, 100, [this](int n) {
    for (int i = 0; i < n; ++i) {
      Run(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a recording that took >= 0.2 s
    }
  });
  std::ostringstream fast_csv, realtime_csv;
  const LogReplaySummary fast = ReplayLcmLog(path, servo_config_, &fast_csv);
  LogReplayOptions options;
  options.realtime = true;
  const auto start = std::chrono::steady_clock::now();
  const LogReplaySummary realtime = ReplayLcmLog(path, servo_config_, &realtime_csv, options);
  const auto elapsed_us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(span_us, 198000);  // 99 sleeps of 2 ms between the first message and the last
  EXPECT_GE(elapsed_us, span_us);  // paced: never ahead of the recording (no upper bound: a busy machine)
  EXPECT_EQ(realtime.twists_compared, 100);
  EXPECT_EQ(realtime.twists_differing, 0);
  EXPECT_EQ(fast.twists_compared, 100);
  EXPECT_EQ(realtime_csv.str(), fast_csv.str());
  std::remove(path.c_str());
}

}  // namespace
}  // namespace unveil
