#include "lib/lcm/twist_translator.h"

namespace unveil {

twist_t ToTwistMessage(const Twist& V_C, std::int64_t utime) {
  twist_t message;
  message.utime = utime;
  for (int i = 0; i < 3; ++i) {
    message.v[i] = V_C[i];
    message.w[i] = V_C[3 + i];
  }
  return message;
}

std::optional<Twist> FromTwistMessage(const twist_t& message) {
  Twist V_C;
  for (int i = 0; i < 3; ++i) {
    V_C[i] = message.v[i];
    V_C[3 + i] = message.w[i];
  }
  if (!V_C.allFinite()) return std::nullopt;
  return V_C;
}

}  // namespace unveil
