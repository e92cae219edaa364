#pragma once
/// @file
/// The rule every robot of unveil applies to the servo's twists, the
/// simulator's node and the UR5e driver alike. A twist carries the utime of
/// the robot state it was computed from (twist_t.utime):
/// - one with a field that is not finite is invalid;
/// - one computed for a state older than the timeout (a servo that stalled
///   and works through its backlog), or stamped later than the robot's
///   clock (another clock), is stale;
/// neither is executed. The arm holds still (zero velocity) when no twist has
/// been accepted within the last timeout, and moves again as soon as one is.
/// Times are the robot's clock in whole microseconds; any int64 is taken
/// (their differences saturate).

#include <cstdint>
#include <optional>
#include <string>

#include "lib/common/ticks.h"
#include "lib/controller/types.h"

namespace unveil {

enum class TwistVerdict { kAccepted, kInvalid, kStale };

class CommandWatchdog {
 public:
  explicit CommandWatchdog(std::int64_t timeout_us) : timeout_us_(timeout_us) {}

  /// `twist` as decoded (nullopt: a field not finite), computed for the state
  /// at `state_utime`, received when the robot's clock reads `now_us`. On a
  /// refusal `why` (when given) says what was wrong.
  TwistVerdict Offer(const std::optional<Twist>& twist, std::int64_t state_utime, std::int64_t now_us,
                     std::string* why = nullptr) {
    if (!twist) {
      if (why) *why = "a field is not finite";
      return TwistVerdict::kInvalid;
    }
    const std::int64_t age_us = SaturatingDifference(now_us, state_utime);
    if (!(age_us >= 0 && age_us <= timeout_us_)) {
      if (why) {
        *why = "computed for the state at utime " + std::to_string(state_utime) + ", " +
               std::to_string(static_cast<double>(age_us) * 1e-6) + " s ago: stale, not executed";
      }
      return TwistVerdict::kStale;
    }
    twist_ = *twist;
    accepted_us_ = now_us;
    return TwistVerdict::kAccepted;
  }

  /// True when no twist has been accepted in the timeout up to `now_us`.
  bool Stopped(std::int64_t now_us) const {
    return !accepted_us_ || SaturatingDifference(now_us, *accepted_us_) > timeout_us_;
  }
  /// What the arm executes at `now_us`: the last accepted twist, or zero when Stopped().
  Twist Command(std::int64_t now_us) const { return Stopped(now_us) ? Twist::Zero() : twist_; }

  std::int64_t timeout_us() const { return timeout_us_; }
  /// When the last twist was accepted (the robot's clock); nullopt: none yet.
  std::optional<std::int64_t> accepted_us() const { return accepted_us_; }

 private:
  std::int64_t timeout_us_;
  Twist twist_{Twist::Zero()};
  std::optional<std::int64_t> accepted_us_;
};

}  // namespace unveil
