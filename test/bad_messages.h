#pragma once
/// @file
/// The bad messages of the fault tests, on every channel a node consumes
/// (UNVEIL_CLOUD and UNVEIL_ROBOT_STATE for the servo, UNVEIL_TWIST for the
/// simulator): a message of another type (wrong fingerprint), the right type
/// cut in half, and the right type with a NaN field. Each node must count
/// them (kBadMessagesPerChannel per channel) and ignore them.

#include <lcm/lcm-cpp.hpp>

#include "lib/controller/types.h"

namespace unveil {

constexpr int kBadMessagesPerChannel = 3;

/// Publishes them; `q` is a valid joint vector for the robot states.
void PublishBadMessages(lcm::LCM* bus, const Joints& q);

}  // namespace unveil
