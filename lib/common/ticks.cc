#include "lib/common/ticks.h"

#include <cmath>

namespace unveil {

Rational AsRational(double x) {
  constexpr long long kMaxDenominator = 1000000;
  // Convergents h/k of x's continued fraction [a0; a1, a2, ...]: the
  // previous (h0/k0) and the current (h1/k1), from h_{-2}/k_{-2} = 0/1 and
  // h_{-1}/k_{-1} = 1/0.
  long long h0 = 0, k0 = 1, h1 = 1, k1 = 0;
  double r = x;
  for (int i = 0; i < 64; ++i) {
    const double a = std::floor(r);
    if (!(a < 1e15)) break;
    const long long ai = static_cast<long long>(a);
    const long long h2 = ai * h1 + h0, k2 = ai * k1 + k0;
    if (k2 > kMaxDenominator) break;
    h0 = h1, k0 = k1, h1 = h2, k1 = k2;
    if (std::abs(x - static_cast<double>(h1) / static_cast<double>(k1)) <= 1e-12 * x) break;
    r = 1.0 / (r - a);
  }
  return k1 == 0 ? Rational{static_cast<long long>(std::floor(x)), 1} : Rational{h1, k1};
}

long long WholePeriods(double seconds, double period) {
  const Rational f = AsRational(seconds / period);
  return f.p / f.q;
}

long long PeriodsToCover(double seconds, double period) {
  const Rational f = AsRational(seconds / period);
  return (f.p + f.q - 1) / f.q;
}

bool IsFrameStep(long long step, double camera_rate, double control_rate) {
  if (!(camera_rate < control_rate)) return true;
  const Rational f = AsRational(camera_rate / control_rate);  // frames per step
  return step == 0 || (step * f.p) / f.q != ((step - 1) * f.p) / f.q;
}

}  // namespace unveil
