// Writes one message of each unveil LCM type to a log file, with known
// values, for the Java decoding test (test/java_decode_test.cmake).
#include <cstdio>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "lib/lcm/channels.h"
#include "lib/lcm/log_event.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"

namespace {

template <typename Message>
void Write(lcm::LogFile* log, const char* channel, const Message& message, long long utime) {
  const std::vector<char> buffer = unveil::Encode(message);
  unveil::WriteLogEvent(log, channel, buffer.data(), static_cast<int>(buffer.size()), utime);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  lcm::LogFile log(argv[1], "w");
  if (!log.good()) return 1;
  unveil::Twist V;
  V << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6;
  Write(&log, unveil::kTwistChannel, unveil::ToTwistMessage(V, 1000), 1000);
  unveil::StampedCloud c;
  c.frame = 7;
  c.intrinsics = unveil::CameraIntrinsics{182.0, 182.0, 128.0, 72.0, 0.001};
  c.points.ooi_C = Eigen::Matrix3Xd::Constant(3, 2, 0.5);
  c.points.obstacle_C = Eigen::Matrix3Xd::Constant(3, 3, 1.25);
  Write(&log, unveil::kCloudChannel, unveil::ToCloudMessage(c), 2000);
  unveil::RobotState s;
  s.q << 0.25, 0, 0, 0, 0, -1.5;
  s.stopped = true;
  Write(&log, unveil::kRobotStateChannel, unveil::ToRobotStateMessage(s), 3000);
  unveil::ServoStatus status;
  status.state = unveil::ServoState::kUnveiling;
  status.diagnostics.status = unveil::TaskStatus::kOk;
  status.diagnostics.n = 12;
  status.diagnostics.active_pairs = 34;
  status.diagnostics.theta = 0.0125;
  status.quiet_since_utime = 3500;
  Write(&log, unveil::kServoStatusChannel, unveil::ToStatusMessage(status), 4000);
  unveil::ServoParams params;
  params.utime = 4500;
  params.parameters_json = R"({"d_0": 0.01})";
  Write(&log, unveil::kServoParamsChannel, unveil::ToParamsMessage(params), 5000);
  unveil::robot_status_t robot;
  robot.utime = 6000;
  robot.mode = +unveil::robot_status_t::HALTED;
  robot.safety_mode = 3;
  robot.robot_mode = 7;
  robot.states = 42;
  robot.max_joint_speed = 1.0;
  robot.reason = "halted by the arm's protective stop";
  Write(&log, unveil::kRobotStatusChannel, robot, 6000);
  return 0;
}
