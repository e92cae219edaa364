// A new controller is one file: this test file defines one ("sidestep"),
// registers it, and runs it by name through the task file, the servo loop
// and the servo node, none of which names it.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "lib/common/check.h"
#include "lib/controller/registry.h"
#include "lib/controller/task_params_file.h"
#include "lib/controller/unveil_task.h"
#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"
#include "lib/loop/robot.h"
#include "lib/loop/sensor.h"
#include "lib/loop/servo_loop.h"
#include "lib/servo/servo_node.h"
#include "test/temp_path.h"

namespace unveil {
namespace {

// The controller: while an OOI point is in view, a sideways translation of
// `speed` along the camera's x axis; it counts the clouds it was given.
struct SidestepParams {
  double speed{0.05};  ///< m/s
  std::vector<YamlField> Fields() { return {{"sidestep_speed", &speed}}; }
  void Validate() const {
    UNVEIL_THROW_UNLESS(std::isfinite(speed) && speed >= 0.0, "sidestep_speed must be >= 0, got " << speed);
  }
};

class Sidestep final : public Controller {
 public:
  explicit Sidestep(const SidestepParams& params) : params_(params) {}
  void Reset() override { clouds_ = 0; }
  CloudTerm OnCloud(const CloudView& cloud) override {
    ++clouds_;
    CloudTerm out;
    out.field = CountPoints(cloud.ooi_C, cloud.obstacle_C, cloud.visible);
    if (cloud.visible > 0) out.term[0] = params_.speed;
    return out;
  }
  std::vector<DiagnosticValue> Diagnostics() const override { return {{"clouds", static_cast<double>(clouds_)}}; }

 private:
  SidestepParams params_;
  int clouds_{0};
};

// Registered once for the whole test program.
const bool kRegistered = [] {
  ControllerEntry e;
  e.name = "sidestep";
  e.help = "a test's own controller";
  e.defaults = ControllerParams::Of(SidestepParams());
  e.make = [](const ControllerParams& own) { return std::make_unique<Sidestep>(own.As<SidestepParams>()); };
  RegisterController(std::move(e));
  return true;
}();

// A camera that translates by its commanded twist; a sensor that always
// shows one OOI point straight ahead.
class SlidingCamera final : public Robot {
 public:
  Eigen::Isometry3d X_WC() const override { return X_WC_; }
  void SetVelocity(const Twist& V_C) override { V_C_ = V_C; }
  void Advance(double dt) override { X_WC_.translation() += X_WC_.linear() * V_C_.head<3>() * dt; }

 private:
  Eigen::Isometry3d X_WC_{Eigen::Isometry3d::Identity()};
  Twist V_C_{Twist::Zero()};
};

class OnePointAhead final : public Sensor {
 public:
  std::optional<ClassifiedCloud> Observe(const Eigen::Isometry3d& X_WC, double t) override {
    Points3 ooi(3, 1);
    ooi << 0.0, 0.0, 0.5;
    return ClassifiedCloud(t, X_WC, ooi, Points3(3, 0));
  }
};

UnveilTaskParams SidestepTask() {
  UnveilTaskParams params = UnveilTaskParams::PaperExperiment();
  ApplyControllerSpec("sidestep", &params.controller, &params.own);
  return params;
}

TEST(ControllerRegistry, TheTestsControllerIsListedByName) {
  ASSERT_TRUE(kRegistered);
  const ControllerEntry* entry = FindController("sidestep");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(&Controllers().back(), entry);
  EXPECT_FALSE(entry->NeedsScene(entry->defaults));
  EXPECT_NE(ControllerHelp().find("sidestep (a test's own controller)"), std::string::npos);
  EXPECT_NE(ControllerNames().find("sidestep"), std::string::npos);
  UnveilTaskParams params;
  EXPECT_THROW(ApplyControllerSpec("sidestep-fast", &params.controller, &params.own), InputError);
  // A second entry of the same name, or one whose field is another's, is a programming error.
  ControllerEntry again;
  again.name = "sidestep";
  again.make = [](const ControllerParams&) { return std::unique_ptr<Controller>(); };
  EXPECT_THROW(RegisterController(again), std::logic_error);
  again.name = "twin";
  again.defaults = ControllerParams::Of(SidestepParams());
  EXPECT_THROW(RegisterController(again), std::logic_error);
}

TEST(ControllerRegistry, ItsParametersAreFieldsOfTheTaskFile) {
  const std::string path = TempPath("sidestep", ".yaml");
  {
    std::ofstream f(path);
    f << "sidestep_speed: 0.125\nd_0: 0.02\n";
  }
  const UnveilTaskParams params = LoadTaskParams(path, SidestepTask());
  EXPECT_EQ(params.controller, "sidestep");
  EXPECT_EQ(params.own.Of<SidestepParams>("sidestep").speed, 0.125);
  EXPECT_EQ(TaskParamsJson(params).at("sidestep_speed").get<double>(), 0.125);
  EXPECT_EQ(TaskParamsJson(params).at("controller").get<std::string>(), "sidestep");
  {
    std::ofstream f(path);
    f << "sidestep_speed: -1\n";
  }
  try {
    LoadTaskParams(path, SidestepTask());
    ADD_FAILURE() << "a negative sidestep_speed was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":1: sidestep_speed must be >= 0, got -1"), std::string::npos)
        << e.what();
  }
  std::remove(path.c_str());
}

TEST(ControllerRegistry, ItRunsThroughTheServoLoop) {
  UnveilTaskParams params = SidestepTask();
  params.filter_pole = -std::numeric_limits<double>::infinity();  // the output is the saturated sum
  UnveilTask task(params);
  SlidingCamera camera;
  OnePointAhead sensor;
  ServoLoopConfig loop;
  loop.control_period = params.control_period;
  loop.t_max = 1.0;
  loop.stop_when_settled = false;
  loop.roi_center_W = Eigen::Vector3d(0.0, 0.0, 0.3);  // inside the ROI, on the axis: v_c1 = 0 at the start
  std::vector<StepRecord> records;
  const ServoLoopResult result = RunServoLoop(loop, &camera, &sensor, &task, [&](const StepRecord& r) {
    records.push_back(r);
  });
  ASSERT_EQ(records.size(), 501u);
  EXPECT_EQ(records.front().v_c2, (Twist() << 0.05, 0, 0, 0, 0, 0).finished());
  EXPECT_EQ(records.front().diagnostics.status, TaskStatus::kOk);
  EXPECT_EQ(records.back().diagnostics.Own("clouds"), static_cast<double>(result.frames));
  EXPECT_EQ(result.frames, 16);  // 15 Hz for 1 s, the first at t = 0
  // Its own diagnostic is a column of run.csv and the replay's CSV, after the shared ones.
  std::ostringstream csv;
  {
    CsvTableWriter<StepRecord> writer(&csv, StepFieldsWithOwn({"t", "status"}, "sidestep"), "test.csv");
    writer.Write(records.back());
    writer.Write(StepRecord());  // a record without the controller's part: the cell is missing
  }
  EXPECT_EQ(csv.str(), "t,status,clouds\n1,ok,16\n0,no_roi,\n");
  // The camera stepped sideways (v_c1 turning it back to the ROI centre as it went).
  EXPECT_GT(camera.X_WC().translation().x(), 0.02);
}

TEST(ControllerRegistry, ItRunsInTheServoNode) {
  lcm::LCM bus("memq://");
  ASSERT_TRUE(bus.good());
  struct Sink {
    std::vector<twist_t> twists;
    std::vector<servo_params_t> params;
    void Twist(const lcm::ReceiveBuffer*, const std::string&, const twist_t* m) { twists.push_back(*m); }
    void Params(const lcm::ReceiveBuffer*, const std::string&, const servo_params_t* m) { params.push_back(*m); }
  } sink;
  lcm::Subscription* a = bus.subscribe(kTwistChannel, &Sink::Twist, &sink);
  lcm::Subscription* b = bus.subscribe(kServoParamsChannel, &Sink::Params, &sink);
  ServoNodeConfig config;
  config.task = SidestepTask();
  config.roi_center_W = Eigen::Vector3d(0.0, 0.0, 0.3);
  ServoNode servo(&bus, config);
  StampedCloud cloud;
  cloud.utime = 1000;
  cloud.width = 640;
  cloud.height = 480;
  cloud.points.ooi_C = Points3(3, 1);
  cloud.points.ooi_C << 0.0, 0.0, 0.5;
  cloud.points.obstacle_C = Points3(3, 0);
  const std::vector<char> cloud_bytes = Encode(ToCloudMessage(cloud));
  bus.publish(kCloudChannel, cloud_bytes.data(), static_cast<unsigned>(cloud_bytes.size()));
  RobotState state;
  state.utime = 2000;
  const std::vector<char> state_bytes = Encode(ToRobotStateMessage(state));
  bus.publish(kRobotStateChannel, state_bytes.data(), static_cast<unsigned>(state_bytes.size()));
  while (bus.handleTimeout(0) > 0) {
  }
  bus.unsubscribe(a);
  bus.unsubscribe(b);
  ASSERT_EQ(sink.twists.size(), 1u);
  EXPECT_EQ(sink.twists[0].utime, 2000);
  EXPECT_GT(sink.twists[0].v[0], 0.0);  // the sideways term, through the filter
  EXPECT_EQ(servo.task().diagnostics().Own("clouds"), 1.0);
  ASSERT_FALSE(sink.params.empty());
  EXPECT_EQ(sink.params[0].controller, "sidestep");  // what lcm-spy shows
  EXPECT_EQ(nlohmann::json::parse(sink.params[0].parameters_json).at("sidestep_speed").get<double>(), 0.05);
}

}  // namespace
}  // namespace unveil
