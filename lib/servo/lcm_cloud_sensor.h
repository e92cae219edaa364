#pragma once
/// @file
/// Clouds arriving over LCM (UNVEIL_CLOUD) behind the sensor interface: the
/// servo node hands each message to Receive(), which decodes and checks it,
/// and takes the cloud with Observe(), as the servo loop takes a camera's.
/// What a cloud says of itself (its capture time and pose) is kept.

#include <cstdint>
#include <optional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "lib/lcm/translators.h"
#include "lib/loop/sensor.h"

namespace unveil {

class LcmCloudSensor final : public Sensor {
 public:
  /// Decodes a received UNVEIL_CLOUD message; false (and why) for one that
  /// does not decode or is refused (NaN, bad intrinsics): nothing changes then.
  bool Receive(const lcm::ReceiveBuffer& buffer, std::string* why);
  /// Takes the cloud received last, with its own capture time and pose (its
  /// points moved out, not copied), or nothing when none has come since the
  /// last one taken (the servo node takes one only when one came; a loop
  /// that reads nothing as the end of its input must not poll it).
  std::optional<ClassifiedCloud> Take();
  /// The sensor interface's: Take() (the robot's pose and time are not used:
  /// the message says where and when it was taken).
  std::optional<ClassifiedCloud> Observe(const Eigen::Isometry3d& /*X_WC*/, double /*t*/) override { return Take(); }
  /// The exposure utime (µs) of the cloud waiting to be observed, if any.
  std::optional<std::int64_t> pending_utime() const {
    return last_ ? std::optional<std::int64_t>(last_->utime) : std::nullopt;
  }

 private:
  std::optional<StampedCloud> last_;
};

}  // namespace unveil
