#pragma once
/// @file
/// Every LCM channel unveil uses, in one place (UPPER_SNAKE, ≤ 63 characters).

namespace unveil {

/// unveil::twist_t — the servo's camera-frame twist command.
inline constexpr const char* kTwistChannel = "UNVEIL_TWIST";

}  // namespace unveil
