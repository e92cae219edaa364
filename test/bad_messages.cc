#include "test/bad_messages.h"

#include <cmath>
#include <vector>

#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"

namespace unveil {
namespace {

template <typename Message>
void PublishTruncated(lcm::LCM* bus, const char* channel, const Message& message) {
  const std::vector<char> bytes = Encode(message);
  bus->publish(channel, bytes.data(), static_cast<unsigned>(bytes.size() / 2));
}

}  // namespace

void PublishBadMessages(lcm::LCM* bus, const Joints& q) {
  const servo_status_t other = ToStatusMessage(ServoStatus());
  for (const char* channel : {kCloudChannel, kRobotStateChannel, kTwistChannel}) bus->publish(channel, &other);

  StampedCloud cloud;
  cloud.points.ooi_C = Eigen::Matrix3Xd::Constant(3, 2, 0.5);
  cloud.points.obstacle_C = Eigen::Matrix3Xd::Constant(3, 3, 1.0);
  labelled_cloud_t cloud_message = ToCloudMessage(cloud);
  RobotState state;
  state.q = q;
  robot_state_t state_message = ToRobotStateMessage(state);
  PublishTruncated(bus, kCloudChannel, cloud_message);
  PublishTruncated(bus, kRobotStateChannel, state_message);
  PublishTruncated(bus, kTwistChannel, ToTwistMessage(Twist::Constant(0.01), 0));

  cloud_message.y[3] = std::nanf("");
  bus->publish(kCloudChannel, &cloud_message);
  state_message.qdot[4] = std::nan("");
  bus->publish(kRobotStateChannel, &state_message);
  Twist nan_twist = Twist::Zero();
  nan_twist[2] = std::nan("");
  const twist_t twist_message = ToTwistMessage(nan_twist, 0);
  bus->publish(kTwistChannel, &twist_message);
}

}  // namespace unveil
