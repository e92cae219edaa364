#include "lib/lcm/twist_translator.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "lib/lcm/channels.h"

namespace unveil {
namespace {

class Receiver {
 public:
  void Handle(const lcm::ReceiveBuffer*, const std::string& channel, const twist_t* message) {
    channels.push_back(channel);
    messages.push_back(*message);
  }
  std::vector<std::string> channels;
  std::vector<twist_t> messages;
};

// Through a real (in-process) LCM bus: encode, publish, receive, decode.
TEST(TwistTranslator, RoundTripThroughLcm) {
  lcm::LCM bus("memq://");
  ASSERT_TRUE(bus.good());
  Receiver receiver;
  bus.subscribe(kTwistChannel, &Receiver::Handle, &receiver);
  Twist V_C;
  V_C << 0.1, -0.2, 0.3, -1.5, 2.25, 1e-9;
  const twist_t sent = ToTwistMessage(V_C, 1234567890123);
  ASSERT_EQ(bus.publish(kTwistChannel, &sent), 0);
  ASSERT_EQ(bus.handleTimeout(100), 1);
  ASSERT_EQ(receiver.messages.size(), 1u);
  EXPECT_EQ(receiver.channels[0], "UNVEIL_TWIST");
  EXPECT_EQ(receiver.messages[0].utime, 1234567890123);
  const auto decoded = FromTwistMessage(receiver.messages[0]);
  ASSERT_TRUE(decoded.has_value());
  EXPECT_EQ(*decoded, V_C);  // bit for bit
  EXPECT_EQ(twist_t::VERSION, 1);
}

TEST(TwistTranslator, NonFiniteFieldsAreRejected) {
  twist_t message = ToTwistMessage(Twist::Zero(), 0);
  EXPECT_TRUE(FromTwistMessage(message).has_value());
  message.w[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(FromTwistMessage(message).has_value());
  message.w[1] = 0;
  message.v[2] = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(FromTwistMessage(message).has_value());
}

// A truncated buffer does not decode (the receiving process counts and
// ignores it).
TEST(TwistTranslator, TruncatedBufferDoesNotDecode) {
  const twist_t message = ToTwistMessage(Twist::Ones(), 42);
  std::vector<char> buffer(static_cast<std::size_t>(message.getEncodedSize()));
  ASSERT_EQ(message.encode(buffer.data(), 0, static_cast<int>(buffer.size())),
            static_cast<int>(buffer.size()));
  twist_t decoded;
  EXPECT_LT(decoded.decode(buffer.data(), 0, static_cast<int>(buffer.size()) - 1), 0);
  EXPECT_EQ(decoded.decode(buffer.data(), 0, static_cast<int>(buffer.size())),
            static_cast<int>(buffer.size()));
}

}  // namespace
}  // namespace unveil
