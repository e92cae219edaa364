#pragma once
/// @file
/// One event appended to an LCM log (the format lcm-logger writes and
/// unveil-replay, lcm-logplayer and lcm-spy read).

#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

namespace unveil {

/// `timestamp` is the receive time in microseconds, as lcm-logger records it.
inline void WriteLogEvent(lcm::LogFile* log, const std::string& channel, const void* data, int size,
                          std::int64_t timestamp) {
  lcm::LogEvent event;
  event.eventnum = 0;  // the log numbers its events itself
  event.timestamp = timestamp;
  event.channel = channel;
  event.datalen = size;
  event.data = const_cast<void*>(data);  // writeEvent only reads it
  log->writeEvent(&event);
}

}  // namespace unveil
