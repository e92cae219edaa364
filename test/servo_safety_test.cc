// The safety filter in the servo as an LCM node: its map is built from the
// clouds the node takes, each robot state's joints place the arm, and the
// twist it publishes is the filter's, exactly what a filter of its own makes
// of the same cloud and joints; a state whose camera pose is not the cell's
// forward kinematics at its joints gets zero.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "lib/controller/registry.h"
#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"
#include "lib/safety/safety_flags.h"
#include "lib/servo/servo_node.h"

namespace unveil {
namespace {

struct TwistSink {
  std::vector<twist_t> twists;
  void Take(const lcm::ReceiveBuffer*, const std::string&, const twist_t* m) { twists.push_back(*m); }
};

const Joints kQ = (Joints() << 0.0, -1.9, 1.9, -1.6, -1.5708, 0.0).finished();

// A leaf 2 cm in front of the lens (inside the filter's margin) and the stalk behind it: reach drives
// the camera toward the ROI, through the leaf.
StampedCloud LeafAhead(const Eigen::Isometry3d& X_WC) {
  StampedCloud cloud;
  cloud.utime = 1000;
  cloud.X_WC = X_WC;
  cloud.points.ooi_C = Eigen::Vector3d(0.0, 0.0, 0.5);
  Points3 leaf(3, 25);
  for (int i = 0; i < 25; ++i) leaf.col(i) = Eigen::Vector3d(0.01 * (i % 5 - 2), 0.01 * (i / 5 - 2), 0.02);
  cloud.points.obstacle_C = leaf;
  return cloud;
}

class ServoSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(bus_.good());
    X_WC_ = CameraPose(config_.cell.model, kQ);
    ApplyControllerSpec("reach", &config_.task.controller, &config_.task.own);
    config_.roi_center_W = X_WC_ * Eigen::Vector3d(0.0, 0.0, 0.5);
    config_.task.reaching.roi_radius = 0.1;
    config_.task.filter_pole = -std::numeric_limits<double>::infinity();  // the twist is v_c1 at once
    SafetyFlags on;
    on.safety = "on";
    config_.safety = SafetyFromFlags(on, /*on_by_default=*/false);
    sub_ = bus_.subscribe(kTwistChannel, &TwistSink::Take, &sink_);
  }
  void TearDown() override { bus_.unsubscribe(sub_); }
  // Queues a message on the bus; Send() queues it and lets the nodes handle it.
  template <typename Message>
  void Queue(const char* channel, const Message& message) {
    const std::vector<char> bytes = Encode(message);
    bus_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
  }
  template <typename Message>
  void Send(const char* channel, const Message& message) {
    Queue(channel, message);
    while (bus_.handleTimeout(0) > 0) {
    }
  }
  // A filter of its own, as the servo builds it (the task's speed limits).
  MapSafetyFilter OwnFilter() const {
    SafetyParams params = *config_.safety;
    params.max_linear_speed = config_.task.max_linear_speed;
    params.max_angular_speed = config_.task.max_angular_speed;
    return MapSafetyFilter(config_.cell.model, Ur5eBodies(config_.cell.model, config_.cell.bodies), params);
  }
  RobotState StateAt(const Eigen::Isometry3d& X_WC) const {
    RobotState state;
    state.utime = 2000;
    state.q = kQ;
    state.X_WC = X_WC;
    return state;
  }
  lcm::LCM bus_{"memq://"};
  ServoNodeConfig config_;
  Eigen::Isometry3d X_WC_;
  TwistSink sink_;
  lcm::Subscription* sub_{nullptr};
};

TEST_F(ServoSafety, ItsTwistIsTheFiltersOfTheCloudsItTook) {
  ServoNode servo(&bus_, config_);
  ASSERT_NE(servo.safety(), nullptr);
  const StampedCloud cloud = LeafAhead(X_WC_);
  Send(kCloudChannel, ToCloudMessage(cloud));
  EXPECT_GT(servo.safety()->map().occupied(), 0);
  Send(kRobotStateChannel, ToRobotStateMessage(StateAt(X_WC_)));
  ASSERT_EQ(sink_.twists.size(), 1u);
  const Twist published = *FromTwistMessage(sink_.twists.back());
  const Twist wanted = servo.task().twist();
  ASSERT_GT(wanted[2], 0.05);  // reach moves the camera forward, into the leaf

  // A filter of its own, on the same cloud, at the same joints.
  MapSafetyFilter own = OwnFilter();
  own.AddCloud(ClassifiedCloud(0.001, cloud.X_WC, cloud.points.ooi_C, cloud.points.obstacle_C));
  const Twist expected = own.FilterAt(wanted, kQ);
  EXPECT_TRUE(own.last().changed);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(published[i], expected[i], 1e-12) << i;
  EXPECT_LT(published[2], 0.0);  // inside the margin: it backs away
  EXPECT_EQ(servo.counters().safety_changed, 1);
  EXPECT_EQ(servo.counters().cell_mismatches, 0);
  EXPECT_TRUE(config_.ParametersJson().at("safety").contains("margin"));
}

TEST_F(ServoSafety, AStateOffTheCellsKinematicsGetsZero) {
  ServoNode servo(&bus_, config_);
  Send(kCloudChannel, ToCloudMessage(LeafAhead(X_WC_)));
  Eigen::Isometry3d moved = X_WC_;
  moved.translation().x() += 0.05;  // the cell's base or mount is not this robot's
  Send(kRobotStateChannel, ToRobotStateMessage(StateAt(moved)));
  ASSERT_EQ(sink_.twists.size(), 1u);
  EXPECT_EQ(*FromTwistMessage(sink_.twists.back()), Twist::Zero());
  EXPECT_EQ(servo.counters().cell_mismatches, 1);
  EXPECT_NE(servo.counters().last_error.find("0.050 m and 0.0 deg from the cell's kinematics"), std::string::npos)
      << servo.counters().last_error;
}

// Stale input commands zero with the filter too: inside the leaf's margin
// the filter backs the arm away while the cloud is fresh, but not on a map
// as old as a cloud the task no longer trusts.
TEST_F(ServoSafety, StaleInputStaysZero) {
  ServoNode servo(&bus_, config_);
  Send(kCloudChannel, ToCloudMessage(LeafAhead(X_WC_)));
  RobotState state = StateAt(X_WC_);
  Send(kRobotStateChannel, ToRobotStateMessage(state));
  ASSERT_EQ(sink_.twists.size(), 1u);
  EXPECT_LT(FromTwistMessage(sink_.twists.back())->z(), 0.0);  // fresh: it backs away
  const double period = config_.task.control_period;
  const int stale_after = static_cast<int>(std::ceil(config_.task.input_timeout / period)) + 2;
  for (int i = 0; i < stale_after; ++i) {
    state.utime += static_cast<std::int64_t>(period * 1e6);
    Send(kRobotStateChannel, ToRobotStateMessage(state));
  }
  EXPECT_EQ(servo.task().status(), TaskStatus::kNoCloud);
  EXPECT_EQ(*FromTwistMessage(sink_.twists.back()), Twist::Zero());
}

// A servo that is behind (messages queued while it worked) runs the task on
// every state but answers only the newest, after the whole queue, with the
// map of every cloud in it: a leaf seen between two states stops the
// camera's advance in the one twist that goes out.
TEST_F(ServoSafety, ABehindServoAnswersTheNewestStateWithTheWholeQueuesMap) {
  std::vector<std::string> order;  // the servo's record: what it handled and published
  ServoNode servo(&bus_, config_, [&order](const std::string& channel, const void*, int) { order.push_back(channel); });
  StampedCloud clear = LeafAhead(X_WC_);
  clear.points.obstacle_C = Points3(3, 0);
  Send(kCloudChannel, ToCloudMessage(clear));
  EXPECT_TRUE(sink_.twists.empty());  // no state to answer yet
  RobotState a = StateAt(X_WC_), b = StateAt(X_WC_);
  a.utime = 2000;
  b.utime = 4000;
  StampedCloud leaf = LeafAhead(X_WC_);
  leaf.utime = 3000;
  order.clear();
  Queue(kRobotStateChannel, ToRobotStateMessage(a));
  Queue(kCloudChannel, ToCloudMessage(leaf));
  Send(kRobotStateChannel, ToRobotStateMessage(b));
  ASSERT_EQ(sink_.twists.size(), 1u);
  EXPECT_EQ(sink_.twists[0].utime, 4000);
  EXPECT_EQ(servo.counters().states, 2);
  EXPECT_EQ(servo.counters().superseded_states, 1);
  EXPECT_EQ(servo.counters().twists, 1);
  ASSERT_GE(order.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(order.begin(), order.begin() + 4),
            (std::vector<std::string>{kRobotStateChannel, kCloudChannel, kRobotStateChannel, kTwistChannel}));
  // A filter of its own with both clouds: the same twist.
  MapSafetyFilter own = OwnFilter();
  own.AddCloud(ClassifiedCloud(0.001, clear.X_WC, clear.points.ooi_C, clear.points.obstacle_C));
  own.AddCloud(ClassifiedCloud(0.003, leaf.X_WC, leaf.points.ooi_C, leaf.points.obstacle_C));
  const Twist expected = own.FilterAt(servo.task().twist(), kQ);
  const Twist published = *FromTwistMessage(sink_.twists[0]);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(published[i], expected[i], 1e-12) << i;
  EXPECT_LT(published[2], 0.0);  // the leaf is in its map: it backs away
  // Nothing queued behind a state: it is answered at once.
  RobotState c = StateAt(X_WC_);
  c.utime = 6000;
  Send(kRobotStateChannel, ToRobotStateMessage(c));
  ASSERT_EQ(sink_.twists.size(), 2u);
  EXPECT_EQ(sink_.twists[1].utime, 6000);
  EXPECT_EQ(servo.counters().superseded_states, 1);
}

TEST_F(ServoSafety, WithoutTheFilterTheControllersTwistGoesOut) {
  config_.safety.reset();
  ServoNode servo(&bus_, config_);
  EXPECT_EQ(servo.safety(), nullptr);
  Send(kCloudChannel, ToCloudMessage(LeafAhead(X_WC_)));
  Send(kRobotStateChannel, ToRobotStateMessage(StateAt(X_WC_)));
  ASSERT_EQ(sink_.twists.size(), 1u);
  EXPECT_EQ(*FromTwistMessage(sink_.twists.back()), servo.task().twist());
  EXPECT_EQ(config_.ParametersJson().at("safety"), "off");
}

}  // namespace
}  // namespace unveil
