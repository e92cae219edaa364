#include "lib/lcm/translators.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "lib/lcm/channels.h"

namespace unveil {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Publishes `message` on an in-process bus and returns what a subscriber got.
template <typename Message>
Message ThroughLcm(const char* channel, const Message& message) {
  struct Inbox {
    std::vector<Message> got;
    void Handle(const lcm::ReceiveBuffer*, const std::string&, const Message* m) { got.push_back(*m); }
  } inbox;
  lcm::LCM bus("memq://");
  EXPECT_TRUE(bus.good());
  bus.subscribe(channel, &Inbox::Handle, &inbox);
  EXPECT_EQ(bus.publish(channel, &message), 0);
  EXPECT_EQ(bus.handleTimeout(100), 1);
  EXPECT_EQ(inbox.got.size(), 1u);
  return inbox.got.empty() ? Message() : inbox.got[0];
}

Eigen::Isometry3d SomePose() {
  return Eigen::Translation3d(0.1, -0.2, 0.4) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 3).normalized());
}

TEST(Translators, CloudRoundTrip) {
  StampedCloud c;
  c.utime = 123456789;
  c.frame = 42;
  c.X_WC = SomePose();
  c.intrinsics = CameraIntrinsics{182.0, 182.0, 128.0, 72.0, 0.001};
  c.width = 256;
  c.height = 144;
  c.points.ooi_C.resize(3, 2);
  c.points.ooi_C << 0.01, 0.02, -0.03, 0.04, 0.5, 0.6;
  c.points.obstacle_C.resize(3, 3);
  c.points.obstacle_C << 0.1, 0.2, 0.3, -0.1, -0.2, -0.3, 1.0, 1.5, 2.0;
  std::string why;
  const auto back = FromCloudMessage(ThroughLcm(kCloudChannel, ToCloudMessage(c)), &why);
  ASSERT_TRUE(back.has_value()) << why;
  EXPECT_EQ(back->utime, c.utime);
  EXPECT_EQ(back->frame, 42);
  EXPECT_TRUE(back->X_WC.isApprox(c.X_WC, 1e-12));
  EXPECT_EQ(back->intrinsics.fx, 182.0);
  EXPECT_EQ(back->width, 256);
  // Points travel as float: equal to single precision.
  EXPECT_TRUE(back->points.ooi_C.isApprox(c.points.ooi_C, 1e-7));
  EXPECT_TRUE(back->points.obstacle_C.isApprox(c.points.obstacle_C, 1e-7));
  EXPECT_EQ(int{labelled_cloud_t::VERSION}, 1);
}

TEST(Translators, CloudWithNaNIsRefused) {
  StampedCloud c;
  c.points.ooi_C = Eigen::Matrix3Xd::Zero(3, 1);
  labelled_cloud_t m = ToCloudMessage(c);
  m.y[0] = std::numeric_limits<float>::quiet_NaN();
  std::string why;
  EXPECT_FALSE(FromCloudMessage(m, &why).has_value());
  EXPECT_EQ(why, "point 0 is not finite");
  m = ToCloudMessage(c);
  m.p_WC[1] = kNaN;
  EXPECT_FALSE(FromCloudMessage(m, &why).has_value());
  EXPECT_EQ(why, "camera pose is not finite");
  m = ToCloudMessage(c);
  m.q_WC[0] = 2.0;
  EXPECT_FALSE(FromCloudMessage(m, &why).has_value());
  m = ToCloudMessage(c);
  m.fx = 0.0;
  EXPECT_FALSE(FromCloudMessage(m, &why).has_value());
}

TEST(Translators, RobotStateRoundTrip) {
  RobotState s;
  s.utime = 77;
  s.q << 0.1, -1.2, 1.3, -0.4, 0.5, -0.6;
  s.qdot << 0.01, 0.02, 0.03, 0.04, 0.05, 0.06;
  s.X_WC = SomePose();
  s.stopped = true;
  std::string why;
  const auto back = FromRobotStateMessage(ThroughLcm(kRobotStateChannel, ToRobotStateMessage(s)), &why);
  ASSERT_TRUE(back.has_value()) << why;
  EXPECT_EQ(back->q, s.q);
  EXPECT_EQ(back->qdot, s.qdot);
  EXPECT_TRUE(back->X_WC.isApprox(s.X_WC, 1e-12));
  EXPECT_TRUE(back->stopped);
  robot_state_t m = ToRobotStateMessage(s);
  m.qdot[3] = kNaN;
  EXPECT_FALSE(FromRobotStateMessage(m, &why).has_value());
}

// The status is small (lcm-spy sees nothing above ~200 KB; the issue asks
// for well under 1 KB) and says what the task is doing.
TEST(Translators, StatusFromTheTask) {
  UnveilTaskParams params = UnveilTaskParams::PaperSimulation();
  UnveilTask task(params);
  task.computeControlLaw();
  EXPECT_EQ(MakeServoStatus(task, 0.0, false, false, 1, -1).state, ServoState::kWaiting);
  task.setPoints(Eigen::Matrix3Xd(Eigen::Vector3d(0, 0, 2)), Eigen::Matrix3Xd(Eigen::Vector3d(0.15, 0, 1)));
  task.setRoiCenter(Eigen::Vector3d(0.2, 0, 3));
  task.computeControlLaw();
  ServoStatus s = MakeServoStatus(task, 3.0, false, true, 2, 1);
  EXPECT_EQ(s.state, ServoState::kUnveiling);
  EXPECT_EQ(s.diagnostics.status, TaskStatus::kOk);
  EXPECT_EQ(s.diagnostics.n, 1);
  EXPECT_EQ(s.diagnostics.active_pairs, 1);
  const servo_status_t m = ToStatusMessage(s);
  EXPECT_LT(m.getEncodedSize(), 1024);
  std::string why;
  const auto back = FromStatusMessage(ThroughLcm(kServoStatusChannel, m), &why);
  ASSERT_TRUE(back.has_value()) << why;
  EXPECT_EQ(back->state, ServoState::kUnveiling);
  EXPECT_DOUBLE_EQ(back->diagnostics.min_r_hat, s.diagnostics.min_r_hat);
  EXPECT_EQ(back->quiet_since_utime, 1);
  EXPECT_DOUBLE_EQ(back->twist_norm, task.twist().norm());
  // No ray near an obstacle: min r̂ is +∞ in the library, a flag on the wire.
  task.setPoints(Eigen::Matrix3Xd(Eigen::Vector3d(0, 0, 2)), Eigen::Matrix3Xd(3, 0));
  task.setRoiCenter(Eigen::Vector3d(0.2, 0, 3));
  task.computeControlLaw();
  s = MakeServoStatus(task, 3.0, false, true, 3, -1);
  EXPECT_EQ(s.state, ServoState::kReaching);
  EXPECT_EQ(ToStatusMessage(s).has_min_r_hat, 0);
  EXPECT_TRUE(std::isinf(FromStatusMessage(ToStatusMessage(s), &why)->diagnostics.min_r_hat));
  // Stale input after it had been fine: stopped, with the reason.
  for (int i = 0; i < 200; ++i) task.computeControlLaw();
  s = MakeServoStatus(task, 3.0, false, true, 4, -1);
  EXPECT_EQ(s.state, ServoState::kStopped);
  EXPECT_EQ(ToStatusMessage(s).reason, int{servo_status_t::REASON_NO_ROI});  // (a copy: lcm-gen constants have no definition)
  servo_status_t bad = ToStatusMessage(s);
  bad.theta = kNaN;
  EXPECT_FALSE(FromStatusMessage(bad, &why).has_value());
  bad = ToStatusMessage(s);
  bad.state = 9;
  EXPECT_FALSE(FromStatusMessage(bad, &why).has_value());
}

// The generated decoders trust the counts a message declares. A cloud whose
// num_points is negative made labelled_cloud_t::decode throw std::length_error
// (out of the servo's LCM handler: the process ended), and one of 2^31 - 1
// allocated 8 GB per coordinate before finding the bytes missing. A
// parameters message with a string of length 0 threw the same way in the
// simulator's monitor. DecodeMessage checks the counts first.
std::vector<char> WithInt32At(std::vector<char> bytes, std::size_t offset, std::int32_t value) {
  const auto u = static_cast<std::uint32_t>(value);
  for (int i = 0; i < 4; ++i) bytes[offset + static_cast<std::size_t>(i)] = static_cast<char>(u >> (24 - 8 * i));
  return bytes;
}
StampedCloud ThreePoints() {
  StampedCloud c;
  c.points.ooi_C = Eigen::Matrix3Xd::Constant(3, 1, 0.5);
  c.points.obstacle_C = Eigen::Matrix3Xd::Constant(3, 2, 0.25);
  return c;
}

TEST(DecodeMessage, TakesWhatEncodeWrites) {
  const std::vector<char> bytes = Encode(ToCloudMessage(ThreePoints()));
  ASSERT_EQ(bytes.size(), 124u + 13u * 3u);  // the layout CountsFit() reads
  labelled_cloud_t m;
  std::string why;
  ASSERT_TRUE(DecodeMessage(bytes.data(), bytes.size(), &m, &why)) << why;
  EXPECT_EQ(m.num_points, 3);
  // num_points is where DecodeMessage looks for it.
  const std::vector<char> four = WithInt32At(bytes, 120, 4);
  EXPECT_FALSE(DecodeMessage(four.data(), four.size(), &m, &why));
  EXPECT_NE(why.find("num_points 4 does not match the message's 163 bytes"), std::string::npos) << why;
}

TEST(DecodeMessage, NegativePointCountIsRefusedBeforeDecoding) {
  const std::vector<char> bytes = WithInt32At(Encode(ToCloudMessage(ThreePoints())), 120, -3);
  labelled_cloud_t m;
  std::string why;
  EXPECT_FALSE(DecodeMessage(bytes.data(), bytes.size(), &m, &why));
  EXPECT_NE(why.find("num_points -3"), std::string::npos) << why;
}

TEST(DecodeMessage, HugePointCountIsRefusedBeforeDecoding) {
  const std::vector<char> bytes =
      WithInt32At(Encode(ToCloudMessage(ThreePoints())), 120, std::numeric_limits<std::int32_t>::max());
  labelled_cloud_t m;
  std::string why;
  EXPECT_FALSE(DecodeMessage(bytes.data(), bytes.size(), &m, &why));
  EXPECT_TRUE(m.x.empty());  // nothing was allocated for it
}

TEST(DecodeMessage, ParamsStringOfLengthZeroIsRefused) {
  ServoParams params;
  const std::vector<char> good = Encode(ToParamsMessage(params));
  servo_params_t m;
  std::string why;
  ASSERT_TRUE(DecodeMessage(good.data(), good.size(), &m, &why)) << why;
  for (const std::int32_t length : {0, -1, 1 << 30}) {
    const std::vector<char> bad = WithInt32At(good, 16, length);  // the controller's length
    EXPECT_FALSE(DecodeMessage(bad.data(), bad.size(), &m, &why)) << length;
    EXPECT_NE(why.find("controller has length " + std::to_string(length)), std::string::npos) << why;
  }
}

TEST(DecodeMessage, TruncatedOrLongerOrOtherTypeIsRefused) {
  const std::vector<char> bytes = Encode(ToRobotStateMessage(RobotState()));
  robot_state_t m;
  std::string why;
  EXPECT_FALSE(DecodeMessage(bytes.data(), bytes.size() - 1, &m, &why));
  EXPECT_NE(why.find("does not decode as robot_state_t"), std::string::npos) << why;
  std::vector<char> longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(DecodeMessage(longer.data(), longer.size(), &m, &why));
  twist_t t;
  EXPECT_FALSE(DecodeMessage(bytes.data(), bytes.size(), &t, &why));
  EXPECT_NE(why.find("does not decode as twist_t"), std::string::npos) << why;
}

}  // namespace
}  // namespace unveil
