// The LCM messages the processes decode: the first byte of the input says
// which (cloud, robot state, twist, servo status, servo parameters), the rest
// is the message's bytes as received. Each goes through DecodeMessage and its
// translator, as the servo, the simulator and the monitors take it; a
// refusal says why.
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"

namespace {

template <typename Message, typename Translate>
void Take(const std::uint8_t* data, std::size_t size, Translate translate) {
  Message message;
  std::string why;
  if (!unveil::DecodeMessage(data, size, &message, &why)) {
    if (why.empty()) std::abort();
    return;
  }
  translate(message, &why);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  if (size == 0) return 0;
  const std::uint8_t kind = data[0] % 5;
  ++data;
  --size;
  switch (kind) {
    case 0:
      Take<labelled_cloud_t>(data, size, [](const labelled_cloud_t& m, std::string* why) {
        const auto cloud = FromCloudMessage(m, why);
        if (cloud && (!cloud->points.ooi_C.allFinite() || !cloud->points.obstacle_C.allFinite())) std::abort();
      });
      break;
    case 1:
      Take<robot_state_t>(data, size, [](const robot_state_t& m, std::string* why) {
        const auto state = FromRobotStateMessage(m, why);
        if (state && !state->X_WC.matrix().allFinite()) std::abort();
      });
      break;
    case 2:
      Take<twist_t>(data, size, [](const twist_t& m, std::string*) {
        const auto twist = FromTwistMessage(m);
        if (twist && !twist->allFinite()) std::abort();
      });
      break;
    case 3:
      Take<servo_status_t>(data, size, [](const servo_status_t& m, std::string* why) { FromStatusMessage(m, why); });
      break;
    default:
      Take<servo_params_t>(data, size, [](const servo_params_t& m, std::string* why) { FromParamsMessage(m, why); });
      break;
  }
  return 0;
}
