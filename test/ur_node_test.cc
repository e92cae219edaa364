#include "lib/ur/ur_node.h"

#include <cmath>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"
#include "test/error_message.h"

namespace unveil {
namespace {

Joints StartJoints() {
  Joints q;
  q << -103.419, -95.370, 96.100, -25.386, -155.383, 157.350;
  return q * M_PI / 180.0;
}

UrState StateAt(std::int64_t utime) {
  UrState state;
  state.utime = utime;
  state.q = StartJoints();
  state.qdot << 0.1, 0.0, -0.1, 0.0, 0.0, 0.2;
  return state;
}

struct Listener {
  std::vector<robot_state_t> states;
  std::vector<robot_status_t> statuses;
  void OnState(const lcm::ReceiveBuffer*, const std::string&, const robot_state_t* m) { states.push_back(*m); }
  void OnStatus(const lcm::ReceiveBuffer*, const std::string&, const robot_status_t* m) { statuses.push_back(*m); }
};

class UrNodeTest : public ::testing::Test {
 protected:
  UrNodeTest() {
    bus_.subscribe(kRobotStateChannel, &Listener::OnState, &listener_);
    bus_.subscribe(kRobotStatusChannel, &Listener::OnStatus, &listener_);
    model_.X_EC.translation() << 0.0, 0.05, 0.02;
  }
  void Drain() {
    while (bus_.handleTimeout(0) > 0) {
    }
  }
  lcm::LCM bus_{"memq://"};
  Listener listener_;
  Ur5eModel model_;
};

TEST_F(UrNodeTest, PublishesTheStateWithTheCellsCameraPoseAndMovesOnATwist) {
  UrNode node(&bus_, model_, UrNodeConfig{});
  const std::int64_t t0 = 1'700'000'000'000'000;
  EXPECT_FALSE(node.Handle(StateAt(t0)).speed);
  Drain();
  ASSERT_EQ(listener_.states.size(), 1u);
  std::string why;
  const auto state = FromRobotStateMessage(listener_.states[0], &why);
  ASSERT_TRUE(state) << why;
  EXPECT_EQ(state->utime, t0);
  EXPECT_TRUE(state->stopped);
  EXPECT_EQ(state->qdot, StateAt(t0).qdot);
  EXPECT_TRUE(state->X_WC.isApprox(CameraPose(model_, StartJoints()), 1e-12));
  // The servo's answer to that state arrives; the next period moves.
  Twist V_C;
  V_C << 0.0, 0.0, 0.05, 0.0, 0.0, 0.1;
  const twist_t twist = ToTwistMessage(V_C, t0);
  bus_.publish(kTwistChannel, &twist);
  const UrCommand command = node.Handle(StateAt(t0 + 2000));
  ASSERT_TRUE(command.speed);
  EXPECT_TRUE(command.qdot.isApprox(ComputeJointVelocity(node.driver().model(), StartJoints(), V_C).qdot, 1e-12));
  EXPECT_EQ(node.driver().counters().twists, 1);
}

TEST_F(UrNodeTest, StatusAtItsPeriodAndAtEveryChangeOfMode) {
  UrNodeConfig config;
  config.dry_run = true;
  UrNode node(&bus_, model_, config);
  const std::int64_t t0 = 1'000'000;
  for (int k = 0; k < 100; ++k) node.Handle(StateAt(t0 + 2000 * k));  // 0.2 s, stopped: "no twist yet"
  Drain();
  ASSERT_EQ(listener_.statuses.size(), 2u) << "at the first state and 0.1 s later";
  EXPECT_EQ(listener_.statuses[0].mode, +robot_status_t::STOPPED);
  EXPECT_EQ(listener_.statuses[0].reason, "no twist yet");
  EXPECT_EQ(listener_.statuses[0].dry_run, 1);
  EXPECT_EQ(listener_.statuses[1].utime, t0 + 100'000);
  UrState stop = StateAt(t0 + 200'000);
  stop.safety_mode = kUrSafetyRobotEmergencyStop;
  node.Handle(stop);
  Drain();
  ASSERT_EQ(listener_.statuses.size(), 3u) << "the change at once";
  EXPECT_EQ(listener_.statuses[2].mode, +robot_status_t::HALTED);
  EXPECT_EQ(listener_.statuses[2].safety_mode, kUrSafetyRobotEmergencyStop);
  EXPECT_NE(listener_.statuses[2].reason.find("robot emergency stop"), std::string::npos);
  EXPECT_EQ(listener_.statuses[2].states, 101);
}

TEST(UrBridgeRecords, RoundTripAndRefusals) {
  UrState state = StateAt(123456789);
  state.safety_mode = kUrSafetyReduced;
  state.robot_mode = 7;
  const std::string bytes = EncodeUrState(state) + EncodeUrState(StateAt(123458789));
  ASSERT_EQ(bytes.size(), 2 * kUrStateRecordBytes);
  std::size_t at = 0;
  const auto source = [&](std::size_t limit) {
    return ByteSource(
        [&, limit](char* buffer, std::size_t n) {
          const std::size_t k = std::min({n, limit - at, std::size_t{7}});  // short reads
          std::copy(bytes.data() + at, bytes.data() + at + k, buffer);
          at += k;
          return k;
        },
        "state pipe");
  };
  UrStateReader reader(source(bytes.size()));
  const auto first = reader.Next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->utime, 123456789);
  EXPECT_EQ(first->q, state.q);
  EXPECT_EQ(first->qdot, state.qdot);
  EXPECT_EQ(first->safety_mode, kUrSafetyReduced);
  EXPECT_TRUE(reader.Next());
  EXPECT_FALSE(reader.Next()) << "the end between records";
  at = 0;
  UrStateReader cut(source(kUrStateRecordBytes + 50));
  cut.Next();
  EXPECT_EQ(ErrorMessageOf([&] { cut.Next(); }), "state pipe: state 1: the stream ends inside it (50 of 128 bytes)");

  UrCommand command;
  command.state_utime = 42;
  command.speed = true;
  command.qdot << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6;
  const UrCommandRecord record = DecodeUrCommand(EncodeUrCommand(command), "command pipe");
  EXPECT_EQ(record.utime, 42);
  EXPECT_EQ(record.kind, UrCommandKind::kSpeed);
  EXPECT_EQ(record.qdot, command.qdot);
  command.speed = false;
  command.mode = UrDriverMode::kHalted;
  EXPECT_EQ(DecodeUrCommand(EncodeUrCommand(command), "command pipe").kind, UrCommandKind::kHalted);
  EXPECT_EQ(DecodeUrCommand(EncodeUrCommand(command), "command pipe").qdot, Joints::Zero()) << "no speed unless moving";
}

TEST_F(UrNodeTest, RunsThroughPipesUntilTheStatesEnd) {
  int states_pipe[2], commands_pipe[2];
  ASSERT_EQ(::pipe(states_pipe), 0);
  ASSERT_EQ(::pipe(commands_pipe), 0);
  std::string written;
  for (int k = 0; k < 50; ++k) written += EncodeUrState(StateAt(1000 + 2000 * k));
  ASSERT_EQ(::write(states_pipe[1], written.data(), written.size()), static_cast<ssize_t>(written.size()));
  ::close(states_pipe[1]);
  UrNode node(&bus_, model_, UrNodeConfig{});
  UrStateReader reader(ByteSource::FromDescriptor(states_pipe[0], "state pipe"));
  std::ostringstream log_text;
  CsvTableWriter<UrNodeStep> log(&log_text, UrNodeStepFields(), "log");
  int seconds = 0;
  EXPECT_EQ(RunUrNode(&reader, commands_pipe[1], &node, &log, [&] { ++seconds; }), 50);
  ::close(commands_pipe[1]);
  std::string replies(50 * kUrCommandRecordBytes + 1, '\0');
  std::size_t got = 0;
  for (ssize_t n; (n = ::read(commands_pipe[0], &replies[got], replies.size() - got)) > 0;) got += static_cast<std::size_t>(n);
  ASSERT_EQ(got, 50 * kUrCommandRecordBytes);
  for (int k = 0; k < 50; ++k) {
    const UrCommandRecord r =
        DecodeUrCommand(replies.substr(k * kUrCommandRecordBytes, kUrCommandRecordBytes), "command pipe");
    EXPECT_EQ(r.utime, 1000 + 2000 * k);
    EXPECT_EQ(r.kind, UrCommandKind::kStop);
  }
  EXPECT_EQ(seconds, 1);
  const std::string text = log_text.str();
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "utime,safety_mode,robot_mode,mode,qdot1,qdot2,qdot3,qdot4,qdot5,qdot6,accepted_utime,twists,"
            "stale_twists,bad_twists");
  EXPECT_NE(text.find("\n1000,1,7,stopped,0,0,0,0,0,0,,0,0,0\n"), std::string::npos) << text.substr(0, 300);
  ::close(states_pipe[0]);
  ::close(commands_pipe[0]);
}

}  // namespace
}  // namespace unveil
