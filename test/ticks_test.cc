#include "lib/common/ticks.h"

#include <cmath>

#include <gtest/gtest.h>

namespace unveil {
namespace {

// A ratio that is a fraction of small whole numbers comes back as it, however
// floating point rounded it.
TEST(Ticks, RatiosAreTheirFractions) {
  const Rational a = AsRational(15.0 / 500.0);
  EXPECT_EQ(a.p, 3);
  EXPECT_EQ(a.q, 100);
  const Rational b = AsRational((1.0 / (33 * 0.002)) / 500.0);  // a frame every 33 cycles
  EXPECT_EQ(b.p, 1);
  EXPECT_EQ(b.q, 33);
  const Rational c = AsRational(0.0);
  EXPECT_EQ(c.p, 0);
  EXPECT_EQ(c.q, 1);
  // π: the closest convergent with q <= 10^6 (355/113 is within 3e-7; the next ones are closer).
  const Rational pi = AsRational(M_PI);
  EXPECT_LE(pi.q, 1000000);
  EXPECT_NEAR(static_cast<double>(pi.p) / static_cast<double>(pi.q), M_PI, 1e-10);
}

TEST(Ticks, PeriodsInSecondsAreWhole) {
  ASSERT_LT(0.7 / 0.002, 350.0);  // the floating-point quotient this is about
  EXPECT_EQ(WholePeriods(0.7, 0.002), 350);
  EXPECT_EQ(PeriodsToCover(0.7, 0.002), 350);
  EXPECT_EQ(WholePeriods(0.3, 0.002), 150);
  EXPECT_EQ(PeriodsToCover(0.3, 0.002), 150);
  EXPECT_EQ(WholePeriods(0.301, 0.002), 150);
  EXPECT_EQ(PeriodsToCover(0.301, 0.002), 151);
  EXPECT_EQ(WholePeriods(0.0, 0.002), 0);
  EXPECT_EQ(PeriodsToCover(0.0, 0.002), 0);
  EXPECT_EQ(WholePeriods(3600.0, 0.002), 1800000);
  for (int n = 1; n <= 20000; ++n) {
    const double seconds = n * 0.002;
    ASSERT_EQ(WholePeriods(seconds, 0.002), n) << n;
    ASSERT_EQ(PeriodsToCover(seconds, 0.002), n) << n;
  }
}

// 15 Hz at 500 Hz: frame k at step ⌈100k/3⌉, exactly, over an hour.
TEST(Ticks, FramesComeAtTheCameraRateForEver) {
  long long frames = 0;
  for (long long step = 0; step < 1800000; ++step) {
    const bool due = IsFrameStep(step, 15.0, 500.0);
    const bool expected = step == 0 || (step * 3) / 100 != ((step - 1) * 3) / 100;
    ASSERT_EQ(due, expected) << step;
    frames += due;
  }
  EXPECT_EQ(frames, 54000);  // 15 a second for 3600 s
  // A frame every 33 cycles, as the replay asks.
  for (long long step = 0; step < 100000; ++step) {
    ASSERT_EQ(IsFrameStep(step, 1.0 / (33 * 0.002), 500.0), step % 33 == 0) << step;
  }
  // At or above the control rate: every step.
  EXPECT_TRUE(IsFrameStep(7, 500.0, 500.0));
  EXPECT_TRUE(IsFrameStep(7, INFINITY, 500.0));
}

}  // namespace
}  // namespace unveil
