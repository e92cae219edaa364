#include "lib/common/ticks.h"

#include <cmath>

#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace unveil {
namespace {

// A ratio that is a fraction of small whole numbers comes back as it, however
// floating point rounded it.
TEST(Ticks, RatiosAreTheirFractions) {
  const Rational a = AsRational(15.0 / 500.0).value();
  EXPECT_EQ(a.p, 3);
  EXPECT_EQ(a.q, 100);
  const Rational b = AsRational((1.0 / (33 * 0.002)) / 500.0).value();  // a frame every 33 cycles
  EXPECT_EQ(b.p, 1);
  EXPECT_EQ(b.q, 33);
  const Rational c = AsRational(0.0).value();
  EXPECT_EQ(c.p, 0);
  EXPECT_EQ(c.q, 1);
  // A number 5e-7 from 15 is no fraction of whole numbers below 10^6 within 1e-12.
  EXPECT_FALSE(AsRational(15.0000005).has_value());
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

// A time that is no fraction of the period is rounded as it is: a latency
// just over 15 periods is 16 to cover, not a fraction near 15.
TEST(Ticks, OtherTimesAreRoundedAsTheyAre) {
  EXPECT_FALSE(AsRational(0.030000001 / 0.002).has_value());
  EXPECT_EQ(PeriodsToCover(0.030000001, 0.002), 16);
  EXPECT_EQ(WholePeriods(0.030000001, 0.002), 15);
  EXPECT_EQ(NearestPeriods(0.030000001, 0.002), 15);
  EXPECT_EQ(NearestPeriods(0.5, 0.003), 167);  // 166.67
  EXPECT_EQ(NearestPeriods(0.003, 0.002), 2);  // 1.5: a half rounded up
  // Beyond every count (a timeout of 1e17 s, +inf): the most steps, never an overflow.
  EXPECT_EQ(WholePeriods(1e17, 0.002), kMaxTicks);
  EXPECT_EQ(PeriodsToCover(INFINITY, 0.002), kMaxTicks);
  EXPECT_EQ(WholePeriods(NAN, 0.002), 0);
  EXPECT_EQ(WholePeriods(-1.0, 0.002), 0);
  EXPECT_FALSE(AsRational(-1e300).has_value());
  EXPECT_FALSE(AsRational(NAN).has_value());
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
  // A ratio that is no fraction: frames where ⌊step·x⌋ changes, as it is.
  const double x = 0.0300000011;
  ASSERT_FALSE(AsRational(x).has_value());
  long long taken = 0;
  for (long long step = 0; step < 500000; ++step) taken += IsFrameStep(step, 500.0 * x, 500.0);
  EXPECT_EQ(taken, static_cast<long long>(std::floor(499999.0 * x)) + 1);
  // At or above the control rate: every step.
  EXPECT_TRUE(IsFrameStep(7, 500.0, 500.0));
  EXPECT_TRUE(IsFrameStep(7, INFINITY, 500.0));
}

TEST(SaturatingDifference, SaturatesAtTheRange) {
  const std::int64_t lo = std::numeric_limits<std::int64_t>::min(), hi = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(SaturatingDifference(5, 7), -2);
  EXPECT_EQ(SaturatingDifference(hi, lo), hi);
  EXPECT_EQ(SaturatingDifference(lo, hi), lo);
  EXPECT_EQ(SaturatingDifference(lo, 1), lo);
}

TEST(OncePerSecond, AtTheFirstTimeThenASecondAfterTheLast) {
  OncePerSecond second;
  std::vector<std::int64_t> due;
  for (std::int64_t t = 500'000; t <= 3'700'000; t += 300'000) {
    if (second.Due(t)) due.push_back(t);
  }
  EXPECT_EQ(due, (std::vector<std::int64_t>{500'000, 1'700'000, 2'900'000}));
}

}  // namespace
}  // namespace unveil
