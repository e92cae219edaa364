#pragma once
/// @file
/// Time as whole control periods ("ticks"). The servo loop, the simulated
/// robot and its camera, and the servo task's input ages count control
/// steps in integers; a time given in seconds (a time limit, a timeout, a
/// latency) or a ratio of rates becomes a count of steps here, and only
/// here: the ratio is taken as the fraction p/q of whole numbers it is (or
/// the nearest one with q ≤ 10^6), and the rest is exact integer arithmetic.
/// So 0.7 s at 2 ms is 350 steps, although 0.7 / 0.002 is
/// 349.99999999999994 in floating point, and a 15 Hz camera at 500 Hz takes
/// frame k at step ⌈100·k/3⌉ exactly, for ever.

namespace unveil {

/// A ratio of whole numbers, p/q with q ≥ 1.
struct Rational {
  long long p{0};
  long long q{1};
};

/// `x` (finite, ≥ 0) as a fraction p/q: the first convergent of its continued
/// fraction within 1e-12·x of it, or the last one with q ≤ 10^6.
Rational AsRational(double x);

/// The whole periods in `seconds` (finite, ≥ 0): ⌊seconds / period⌋.
long long WholePeriods(double seconds, double period);
/// The periods that cover `seconds` (finite, ≥ 0): ⌈seconds / period⌉.
long long PeriodsToCover(double seconds, double period);

/// True when control step `step` takes a camera frame: frame k is taken at
/// the first step at or after k / camera_rate, so frames come at the camera
/// rate on average (15 Hz at 500 Hz: every 33 or 34 steps); every step when
/// camera_rate >= control_rate.
bool IsFrameStep(long long step, double camera_rate, double control_rate);

}  // namespace unveil
