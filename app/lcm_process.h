#pragma once
/// @file
/// What the LCM processes (unveil-sim, unveil-servo) share: the bus with a
/// clear error when multicast has no route, and a clean stop on SIGINT or
/// SIGTERM.

#include <csignal>
#include <memory>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "lib/common/check.h"

namespace unveil {

/// On this host only, with a receive buffer large enough for the clouds
/// (udpm drops messages over ~200 KB silently otherwise).
inline const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

inline std::unique_ptr<lcm::LCM> OpenBus(const std::string& url) {
  auto bus = std::make_unique<lcm::LCM>(url);
  UNVEIL_THROW_UNLESS(bus->good(), "--lcm-url " << url << ": LCM could not open it (for udpm:// the host "
                                                   "needs a multicast route: ip route add 224.0.0.0/4 dev lo)");
  return bus;
}

/// Set by SIGINT and SIGTERM; the loops poll it.
inline volatile std::sig_atomic_t g_stop = 0;

inline void InstallStopHandlers() {
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
}

}  // namespace unveil
