#pragma once
/// @file
/// Translates between unveil::twist_t messages and the library's Twist.
/// Translators never subscribe or publish: transport is the caller's.

#include <cstdint>
#include <optional>

#include <unveil/twist_t.hpp>

#include "lib/controller/types.h"

namespace unveil {

/// The message for `V_C` ([v; ω], camera frame) computed at `utime` (µs).
twist_t ToTwistMessage(const Twist& V_C, std::int64_t utime);

/// The twist a message carries; nullopt when any field is NaN or infinite
/// (a receiver then treats the command as invalid and stops).
std::optional<Twist> FromTwistMessage(const twist_t& message);

}  // namespace unveil
