#pragma once
/// @file
/// Time as whole control periods ("ticks"). The servo loop, the simulated
/// robot and its camera, the settle detector and the servo task's input
/// ages count control steps in integers; every conversion of a time in
/// seconds (a time limit, a timeout, a latency, a hold) or of a ratio of
/// rates to control steps is made here. A ratio that is a fraction p/q of
/// whole numbers (q ≤ 10^6, within 1e-12 of it) is taken as that fraction,
/// and the rest is exact integer arithmetic; any other ratio is rounded as
/// it is. So 0.7 s at 2 ms is 350 steps, although 0.7 / 0.002 is
/// 349.99999999999994 in floating point, and a 15 Hz camera at 500 Hz takes
/// frame k at step ⌈100·k/3⌉ exactly, for ever.

#include <cstdint>
#include <optional>

namespace unveil {

/// A ratio of whole numbers, p/q with q ≥ 1.
struct Rational {
  long long p{0};
  long long q{1};
};

/// The counts of steps are at most this (about 1.5·10^18, so that sums of
/// two stay exact): a longer time, or +∞, is this many steps.
inline constexpr long long kMaxTicks = 1LL << 60;

/// `x` as the fraction p/q it is: the first convergent of its continued
/// fraction with q ≤ 10^6 within 1e-12·x of it; nullopt for none, for x < 0,
/// a non-finite x or p above kMaxTicks.
std::optional<Rational> AsRational(double x);

/// The whole periods in `seconds` (≥ 0; +∞ and more than kMaxTicks
/// periods: kMaxTicks; NaN or < 0: 0): ⌊seconds / period⌋.
long long WholePeriods(double seconds, double period);
/// The periods that cover `seconds`, likewise: ⌈seconds / period⌉.
long long PeriodsToCover(double seconds, double period);
/// The nearest whole number of periods, likewise (a half rounded up).
long long NearestPeriods(double seconds, double period);

/// True when control step `step` takes a camera frame: frame k is taken at
/// the first step at or after k / camera_rate, so frames come at the camera
/// rate on average (15 Hz at 500 Hz: every 33 or 34 steps); every step when
/// camera_rate >= control_rate.
bool IsFrameStep(long long step, double camera_rate, double control_rate);

/// a − b for times (µs) or counters that come from outside (a pipe, the
/// bus), saturated at the int64 range instead of overflowing.
inline std::int64_t SaturatingDifference(std::int64_t a, std::int64_t b) {
  std::int64_t d;
  if (__builtin_sub_overflow(a, b, &d)) return a > b ? INT64_MAX : INT64_MIN;
  return d;
}

/// A process's once-a-second line, on its input's clock: Due() is true at
/// the first time it is asked and then at the first time a second (µs) or
/// more after the last true one.
class OncePerSecond {
 public:
  bool Due(std::int64_t utime) {
    if (last_ && SaturatingDifference(utime, *last_) < 1'000'000) return false;
    last_ = utime;
    return true;
  }

 private:
  std::optional<std::int64_t> last_;
};

}  // namespace unveil
