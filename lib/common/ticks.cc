#include "lib/common/ticks.h"

#include <cmath>

namespace unveil {

std::optional<Rational> AsRational(double x) {
  constexpr long long kMaxDenominator = 1000000;
  if (!(x >= 0.0) || !(x <= static_cast<double>(kMaxTicks))) return std::nullopt;  // NaN, < 0, too large
  // Convergents h/k of x's continued fraction [a0; a1, a2, ...]: the
  // previous (h0/k0) and the current (h1/k1), from h_{-2}/k_{-2} = 0/1 and
  // h_{-1}/k_{-1} = 1/0. Each next k and h is bounded (10^6, kMaxTicks)
  // before it is computed in integers, so nothing overflows.
  long long h0 = 0, k0 = 1, h1 = 1, k1 = 0;
  double r = x;
  for (int i = 0; i < 64; ++i) {
    const double a = std::floor(r);
    if (!(a <= static_cast<double>(kMaxTicks))) return std::nullopt;
    const long long ai = static_cast<long long>(a);
    // k2 = ai·k1 + k0 past the denominator bound (tested before it overflows).
    if (k1 != 0 && ai > (kMaxDenominator - k0) / k1) return std::nullopt;
    const long long k2 = ai * k1 + k0;
    if (k2 > kMaxDenominator) return std::nullopt;
    const double h2d = a * static_cast<double>(h1) + static_cast<double>(h0);
    if (!(h2d <= static_cast<double>(kMaxTicks))) return std::nullopt;
    const long long h2 = ai * h1 + h0;
    h0 = h1, k0 = k1, h1 = h2, k1 = k2;
    if (std::abs(x - static_cast<double>(h1) / static_cast<double>(k1)) <= 1e-12 * x) return Rational{h1, k1};
    const double rest = r - a;
    if (!(rest > 0.0)) return std::nullopt;
    r = 1.0 / rest;
  }
  return std::nullopt;
}

namespace {

// `x` periods as whole ones by `rational` (p, q) or, when x is no fraction,
// by `real` (floor, ceil or nearest), clamped to [0, kMaxTicks].
template <typename Rat, typename Real>
long long Periods(double x, Rat rational, Real real) {
  if (!(x > 0.0)) return 0;  // 0, < 0 and NaN
  if (!(x < static_cast<double>(kMaxTicks))) return kMaxTicks;
  if (const std::optional<Rational> f = AsRational(x)) return rational(f->p, f->q);
  return static_cast<long long>(real(x));
}

}  // namespace

long long WholePeriods(double seconds, double period) {
  return Periods(seconds / period, [](long long p, long long q) { return p / q; },
                 [](double x) { return std::floor(x); });
}

long long PeriodsToCover(double seconds, double period) {
  return Periods(seconds / period, [](long long p, long long q) { return (p + q - 1) / q; },
                 [](double x) { return std::ceil(x); });
}

long long NearestPeriods(double seconds, double period) {
  return Periods(seconds / period, [](long long p, long long q) { return (2 * p + q) / (2 * q); },
                 [](double x) { return std::floor(x + 0.5); });
}

// (step·p, p < q ≤ 10^6, is exact below 9·10^12 steps: 585 years at 500 Hz.)
bool IsFrameStep(long long step, double camera_rate, double control_rate) {
  if (!(camera_rate < control_rate)) return true;
  if (step == 0) return true;
  const double x = camera_rate / control_rate;  // frames per step
  if (const std::optional<Rational> f = AsRational(x)) return (step * f->p) / f->q != ((step - 1) * f->p) / f->q;
  return std::floor(static_cast<double>(step) * x) != std::floor(static_cast<double>(step - 1) * x);
}

}  // namespace unveil
