#pragma once
/// @file
/// Offline replay of an LCM log of a run (the servo's own --log, or
/// lcm-logger's): the recorded clouds and robot states go, in log order,
/// through a ServoNode on an in-process bus, in the batches the run's servo
/// handled before each twist it published (so it answers the same states
/// with the same map), as fast as possible or (realtime) paced by the log's
/// timestamps; the
/// twists it computes are compared with the twists the run published (the
/// log's UNVEIL_TWIST, matched by utime), and one CSV row per cloud is
/// written in the format of ReplayCsvHeader().

#include <iosfwd>
#include <string>

#include "lib/servo/servo_node.h"

namespace unveil {

struct LogReplaySummary {
  long long clouds{0}, states{0}, twists_replayed{0};
  long long twists_compared{0};  ///< replayed twists with a logged one of the same utime
  long long twists_differing{0}; ///< of which not equal to 1e-12
  double max_difference{0.0};    ///< largest |Δ| over the compared components
  long long bad_events{0};       ///< events the servo refused
};

struct LogReplayOptions {
  /// Hand each event to the servo when its recorded receive time comes, as
  /// the run did (the results do not change: the servo's clock is the
  /// messages' utime); false: as fast as possible.
  bool realtime{false};
};

/// Throws InputError for an unreadable log.
LogReplaySummary ReplayLcmLog(const std::string& path, const ServoNodeConfig& config, std::ostream* csv,
                              const LogReplayOptions& options = {});

}  // namespace unveil
