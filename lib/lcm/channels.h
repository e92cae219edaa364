#pragma once
/// @file
/// Every LCM channel unveil uses, in one place (UPPER_SNAKE, ≤ 63 characters).

namespace unveil {

/// unveil::twist_t — the servo's camera-frame twist command.
inline constexpr const char* kTwistChannel = "UNVEIL_TWIST";
/// unveil::labelled_cloud_t — the classified cloud the servo consumes (large:
/// a 256x144 cloud is ~0.5 MB, so receivers need udpm's recv_buf_size).
inline constexpr const char* kCloudChannel = "UNVEIL_CLOUD";
/// unveil::robot_state_t — joints and camera pose, from the robot driver.
inline constexpr const char* kRobotStateChannel = "UNVEIL_ROBOT_STATE";
/// unveil::robot_status_t — the robot driver's mode (moving, stopped,
/// halted) and why, at 10 Hz and at every change.
inline constexpr const char* kRobotStatusChannel = "UNVEIL_ROBOT_STATUS";
/// unveil::servo_status_t — small, at the control rate, for lcm-spy charts.
inline constexpr const char* kServoStatusChannel = "UNVEIL_SERVO_STATUS";
/// unveil::servo_params_t — what the servo runs with, at start and every second.
inline constexpr const char* kServoParamsChannel = "UNVEIL_SERVO_PARAMS";

}  // namespace unveil
