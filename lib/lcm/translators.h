#pragma once
/// @file
/// Translators between the unveil LCM messages (lcm_types/) and the
/// library's plain structs. They never subscribe or publish: transport is
/// the caller's (tests use memq://). A message that carries a NaN or an
/// infinity where a number is expected is refused: the From*() functions
/// return nullopt and say why, and the receiving process counts and ignores
/// it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <unveil/labelled_cloud_t.hpp>
#include <unveil/robot_state_t.hpp>
#include <unveil/robot_status_t.hpp>
#include <unveil/servo_params_t.hpp>
#include <unveil/servo_status_t.hpp>
#include <unveil/twist_t.hpp>

#include "lib/controller/unveil_task.h"
#include "lib/perception/intrinsics.h"
#include "lib/controller/types.h"
#include "lib/perception/labelled_cloud.h"
#include "lib/robot/command_watchdog.h"

namespace unveil {

/// A message's LCM encoding: the bytes that go on the bus and into a log.
template <typename Message>
std::vector<char> Encode(const Message& message) {
  std::vector<char> bytes(static_cast<std::size_t>(message.getEncodedSize()));
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

/// Decodes `size` received bytes as one `Message` (labelled_cloud_t,
/// robot_state_t, robot_status_t, servo_params_t, servo_status_t or twist_t). False, with
/// why, for bytes that are not exactly one: another type, too few or too many
/// bytes, or a count the bytes cannot hold. The counts (a cloud's num_points,
/// the lengths of a parameters message's strings) are checked before the
/// generated decoder runs: it would allocate whatever a count says, and
/// throws for a negative one.
template <typename Message>
bool DecodeMessage(const void* data, std::size_t size, Message* message, std::string* why);

/// A classified cloud with where and how it was taken.
struct StampedCloud {
  std::int64_t utime{0};
  std::int64_t frame{0};
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};
  CameraIntrinsics intrinsics;
  int width{0}, height{0};
  ClassifiedPoints points;  ///< camera frame
};
labelled_cloud_t ToCloudMessage(const StampedCloud& cloud);
std::optional<StampedCloud> FromCloudMessage(const labelled_cloud_t& message, std::string* why);

struct RobotState {
  std::int64_t utime{0};
  Joints q{Joints::Zero()};
  Joints qdot{Joints::Zero()};
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};
  bool stopped{false};
};
robot_state_t ToRobotStateMessage(const RobotState& state);
std::optional<RobotState> FromRobotStateMessage(const robot_state_t& message, std::string* why);

/// An UNVEIL_TWIST message as a robot receives it: decoded from `data` and
/// offered to `watchdog` at the robot's clock `now_us`
/// (lib/robot/command_watchdog.h). kInvalid, with `why`, for bytes that do
/// not decode or a field that is not finite; kStale, with `why`, for a
/// twist of a state older than the timeout.
TwistVerdict ReceiveTwist(const void* data, std::size_t size, std::int64_t now_us, CommandWatchdog* watchdog,
                          std::string* why);

enum class ServoState { kWaiting, kReaching, kUnveiling, kSettled, kStopped };

/// What the servo is doing: its state and the controller's diagnostics (the
/// message carries the fields a monitor charts: status (the reason), n, m,
/// active_pairs, min_r_hat, θ, f, cloud_age).
struct ServoStatus {
  std::int64_t utime{0};
  ServoState state{ServoState::kWaiting};
  UnveilDiagnostics diagnostics;
  double dist_roi{0.0};
  double v_c1_norm{0.0}, v_c2_norm{0.0}, twist_norm{0.0};
  std::int64_t quiet_since_utime{-1};  ///< start of the current quiet stretch, -1: moving
};

/// The status of `controller` after its last computeControlLaw(): stopped
/// (or waiting, before any valid input) when it commands zero for a reason,
/// settled when `settled`, unveiling when some (i, j) pair is active,
/// reaching otherwise.
ServoStatus MakeServoStatus(const ServoController& controller, double dist_roi, bool settled, bool ever_ok,
                            std::int64_t utime, std::int64_t quiet_since_utime);
servo_status_t ToStatusMessage(const ServoStatus& status);
std::optional<ServoStatus> FromStatusMessage(const servo_status_t& message, std::string* why);

/// What the servo runs with: its controller's name and every parameter.
struct ServoParams {
  std::int64_t utime{0};
  std::string controller{"paper"};
  std::string parameters_json{"{}"};  ///< a JSON object
};
servo_params_t ToParamsMessage(const ServoParams& params);
/// Refuses parameters that are not a JSON object.
std::optional<ServoParams> FromParamsMessage(const servo_params_t& message, std::string* why);

}  // namespace unveil
