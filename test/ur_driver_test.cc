#include "lib/robot/ur_driver.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "test/error_message.h"

namespace unveil {
namespace {

constexpr std::int64_t kPeriodUs = 2000;  // RTDE's 500 Hz
constexpr double kDt = kPeriodUs * 1e-6;

// vine.yaml's start joints (degrees): the camera before the cluster.
Joints StartJoints() {
  Joints q;
  q << -103.419, -95.370, 96.100, -25.386, -155.383, 157.350;
  return q * M_PI / 180.0;
}

UrState StateAt(std::int64_t utime, const Joints& q) {
  UrState state;
  state.utime = utime;
  state.q = q;
  return state;
}

Twist SomeTwist() {
  Twist V_C;
  V_C << 0.02, -0.01, 0.03, 0.05, -0.02, 0.01;
  return V_C;
}

TEST(UrDriver, StopsAtTheFirstPeriodPastTheTimeoutAndResumes) {
  UrDriver driver(Ur5eModel{}, UrDriverConfig{});
  Joints q = StartJoints();
  const std::int64_t t0 = 1'700'000'000'000'000;  // the host's clock
  const int last_twist_step = 500;
  std::int64_t first_stop = -1;
  for (int k = 0; k < 700; ++k) {
    const std::int64_t now = t0 + k * kPeriodUs;
    const UrCommand command = driver.Step(StateAt(now, q));
    if (k == 0) {
      EXPECT_FALSE(command.speed) << "no twist yet";
      EXPECT_EQ(driver.reason(), "no twist yet");
    }
    if (k > 0 && k <= last_twist_step) {
      EXPECT_TRUE(command.speed) << k;
    }
    if (k > last_twist_step && !command.speed && first_stop < 0) first_stop = now;
    if (command.speed) ApplyJointCommand(driver.model(), command.joints, kDt, &q);
    // The servo answers this state, the twist arriving before the next one.
    if (k < last_twist_step) driver.Count(driver.watchdog()->Offer(SomeTwist(), now, driver.now_us()));
  }
  // The last twist was accepted at the state of step last_twist_step - 1;
  // the arm moves while no more than the timeout (100 ms) has passed since.
  const std::int64_t accepted = t0 + (last_twist_step - 1) * kPeriodUs;
  ASSERT_GE(first_stop, 0);
  EXPECT_GT(first_stop - accepted, 100'000);
  EXPECT_LE(first_stop - accepted, 100'000 + kPeriodUs);
  EXPECT_EQ(driver.mode(), UrDriverMode::kStopped);
  EXPECT_EQ(driver.reason(), "no valid twist within the command timeout");
  // Fresh twists move it again.
  const std::int64_t now = t0 + 700 * kPeriodUs;
  EXPECT_FALSE(driver.Step(StateAt(now, q)).speed);
  driver.Count(driver.watchdog()->Offer(SomeTwist(), now, driver.now_us()));
  EXPECT_TRUE(driver.Step(StateAt(now + kPeriodUs, q)).speed);
  EXPECT_EQ(driver.counters().twists, last_twist_step + 1);
}

TEST(UrDriver, RefusesStaleAndInvalidTwists) {
  UrDriver driver(Ur5eModel{}, UrDriverConfig{});
  const Joints q = StartJoints();
  const std::int64_t t0 = 5'000'000;
  driver.Step(StateAt(t0, q));
  CommandWatchdog* watchdog = driver.watchdog();
  std::string why;
  EXPECT_EQ(watchdog->Offer(SomeTwist(), t0 - 100'001, driver.now_us(), &why), TwistVerdict::kStale);
  EXPECT_NE(why.find("stale"), std::string::npos) << why;
  EXPECT_EQ(watchdog->Offer(SomeTwist(), t0 + 1, driver.now_us(), &why), TwistVerdict::kStale) << "another clock";
  EXPECT_EQ(watchdog->Offer(std::nullopt, t0, driver.now_us(), &why), TwistVerdict::kInvalid);
  EXPECT_FALSE(driver.Step(StateAt(t0 + kPeriodUs, q)).speed);
  EXPECT_EQ(watchdog->Offer(SomeTwist(), driver.now_us() - 100'000, driver.now_us(), &why), TwistVerdict::kAccepted);
  EXPECT_TRUE(driver.Step(StateAt(t0 + 2 * kPeriodUs, q)).speed);
}

TEST(UrDriver, ProtectiveStopHaltsForGood) {
  UrDriver driver(Ur5eModel{}, UrDriverConfig{});
  const Joints q = StartJoints();
  std::int64_t now = 1'000'000;
  for (int k = 0; k < 10; ++k, now += kPeriodUs) {
    driver.Step(StateAt(now, q));
    driver.watchdog()->Offer(SomeTwist(), now, driver.now_us());
  }
  UrState state = StateAt(now, q);
  state.safety_mode = kUrSafetyProtectiveStop;
  const UrCommand at_stop = driver.Step(state);
  EXPECT_FALSE(at_stop.speed);
  EXPECT_EQ(at_stop.mode, UrDriverMode::kHalted);
  EXPECT_NE(driver.reason().find("protective stop"), std::string::npos) << driver.reason();
  // The stop cleared on the pendant and twists still coming: still halted.
  for (int k = 0; k < 100; ++k) {
    now += kPeriodUs;
    driver.watchdog()->Offer(SomeTwist(), driver.now_us(), driver.now_us());
    const UrCommand command = driver.Step(StateAt(now, q));
    EXPECT_FALSE(command.speed) << k;
    EXPECT_EQ(command.mode, UrDriverMode::kHalted);
  }
  EXPECT_NE(driver.reason().find("restart unveil-ur"), std::string::npos);
}

TEST(UrDriver, EmergencyStopAndPowerLossHalt) {
  for (const int safety_mode : std::initializer_list<int>{kUrSafetyRobotEmergencyStop, kUrSafetySystemEmergencyStop, kUrSafetySafeguardStop,
                                kUrSafetyFault, 42}) {
    UrDriver driver(Ur5eModel{}, UrDriverConfig{});
    UrState state = StateAt(1000, StartJoints());
    state.safety_mode = safety_mode;
    EXPECT_EQ(driver.Step(state).mode, UrDriverMode::kHalted) << safety_mode;
    EXPECT_NE(driver.reason().find(UrSafetyModeName(safety_mode)), std::string::npos) << driver.reason();
  }
  UrDriver driver(Ur5eModel{}, UrDriverConfig{});
  UrState state = StateAt(1000, StartJoints());
  state.robot_mode = 5;  // idle: no program runs the arm
  EXPECT_EQ(driver.Step(state).mode, UrDriverMode::kHalted);
  EXPECT_NE(driver.reason().find("robot mode 5"), std::string::npos) << driver.reason();
}

TEST(UrDriver, AStateThatCannotBeAMeasurementStopsThatPeriod) {
  UrDriver driver(Ur5eModel{}, UrDriverConfig{});
  const Joints q = StartJoints();
  driver.Step(StateAt(10'000, q));
  driver.watchdog()->Offer(SomeTwist(), 10'000, driver.now_us());
  UrState bad = StateAt(12'000, q);
  bad.q[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(driver.Step(bad).speed);
  EXPECT_FALSE(driver.Step(StateAt(10'000, q)).speed) << "time not after the last state's";
  EXPECT_EQ(driver.counters().bad_states, 2);
  EXPECT_EQ(driver.mode(), UrDriverMode::kStopped);
  EXPECT_TRUE(driver.Step(StateAt(14'000, q)).speed) << "not latched";
}

TEST(UrDriver, TimesAtTheEndsOfTheRangeDoNotOverflow) {
  // A pipe's utimes are outside data: differences of any two saturate.
  UrDriver driver(Ur5eModel{}, UrDriverConfig{});
  const Joints q = StartJoints();
  const std::int64_t lowest = std::numeric_limits<std::int64_t>::min();
  driver.Step(StateAt(lowest, q));
  EXPECT_EQ(driver.watchdog()->Offer(SomeTwist(), lowest, driver.now_us()), TwistVerdict::kAccepted);
  EXPECT_TRUE(driver.Step(StateAt(lowest + 2000, q)).speed);
  EXPECT_FALSE(driver.Step(StateAt(std::numeric_limits<std::int64_t>::max(), q)).speed) << "long past the timeout";
  EXPECT_EQ(driver.watchdog()->Offer(SomeTwist(), lowest, driver.now_us()), TwistVerdict::kStale);
}

TEST(UrDriver, RefusesBadSettings) {
  UrDriverConfig config;
  config.max_joint_speed = 4.0;
  EXPECT_EQ(ErrorMessageOf([&] { UrDriver(Ur5eModel{}, config); }),
            "--max-joint-speed must be in (0, pi] rad/s (the UR5e's limit is pi), got 4");
  config = {};
  config.command_timeout = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ErrorMessageOf([&] { UrDriver(Ur5eModel{}, config); }), "--command-timeout must be in [0, 1] s, got nan");
}

// Ten minutes of the robot's time at 500 Hz (300 000 periods), the arm
// integrated on the model: twists of any size, direction and sign, some
// not finite, some stale, some late, some missing for longer than the
// timeout. No command is over the joint speed limit or not finite, the
// joints stay within their limits, and the arm moves exactly when a twist
// was accepted within the timeout.
TEST(UrDriver, TenMinutesOfFuzzedTwistsKeepToTheLimits) {
  UrDriverConfig config;
  config.max_joint_speed = 1.0;
  UrDriver driver(Ur5eModel{}, config);
  const Ur5eModel& model = driver.model();
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Joints q = StartJoints();
  std::int64_t now = 1'700'000'000'000'000;
  std::int64_t accepted = -1;
  long long moving = 0, stops = 0, silences = 0, at_limit = 0;
  double fastest = 0.0;
  int silent_for = 0;
  Twist drift = SomeTwist();
  for (int k = 0; k < 300'000; ++k, now += kPeriodUs) {
    const UrCommand command = driver.Step(StateAt(now, q));
    ASSERT_TRUE(command.qdot.allFinite()) << k;
    const double fastest_joint = command.qdot.cwiseAbs().maxCoeff();
    ASSERT_LE(fastest_joint, config.max_joint_speed * (1.0 + 1e-12)) << k;
    fastest = std::max(fastest, fastest_joint);
    const bool should_move = accepted >= 0 && now - accepted <= 100'000;
    ASSERT_EQ(command.speed, should_move) << k;
    moving += command.speed;
    stops += !command.speed;
    at_limit += command.joints.at_position_limit;
    if (command.speed) ApplyJointCommand(model, command.joints, kDt, &q);
    for (int j = 0; j < 6; ++j) {
      ASSERT_GE(q[j], model.q_min[j]) << k;
      ASSERT_LE(q[j], model.q_max[j]) << k;
    }
    // The servo's side: mostly a twist per state, sometimes silent for up to 0.3 s.
    if (silent_for > 0) {
      --silent_for;
      continue;
    }
    if (unit(rng) < 2e-4) {
      silent_for = static_cast<int>(unit(rng) * 150);
      ++silences;
      continue;
    }
    // A direction held for a few seconds (so that joints reach their
    // limits), with noise, or now and then a twist of its own.
    if (unit(rng) < 1.0 / 1500) {
      for (int i = 0; i < 6; ++i) drift[i] = gauss(rng) * std::pow(10.0, -2.0 + 3.0 * unit(rng));
    }
    Twist V_C = drift;
    for (int i = 0; i < 6; ++i) V_C[i] += 0.1 * drift.norm() * gauss(rng);
    if (unit(rng) < 0.05) {
      for (int i = 0; i < 6; ++i) V_C[i] = gauss(rng) * std::pow(10.0, -3.0 + 6.0 * unit(rng));
    }
    const double kind = unit(rng);
    if (kind < 0.01) V_C[static_cast<int>(unit(rng) * 6) % 6] = std::numeric_limits<double>::quiet_NaN();
    if (kind >= 0.01 && kind < 0.02) V_C[0] = -std::numeric_limits<double>::infinity();
    const bool finite = V_C.allFinite();
    // Computed for this state, or a late one: up to 0.15 s old, or of a clock ahead.
    std::int64_t state_utime = now;
    const double age = unit(rng);
    if (age < 0.05) state_utime = now - static_cast<std::int64_t>(unit(rng) * 150'000);
    if (age >= 0.05 && age < 0.06) state_utime = now + 1 + static_cast<std::int64_t>(unit(rng) * 1000);
    const TwistVerdict verdict =
        driver.watchdog()->Offer(finite ? std::optional<Twist>(V_C) : std::nullopt, state_utime, driver.now_us());
    driver.Count(verdict);
    const bool fresh = finite && now - state_utime >= 0 && now - state_utime <= 100'000;
    ASSERT_EQ(verdict == TwistVerdict::kAccepted, fresh) << k;
    if (fresh) accepted = now;
  }
  const UrDriverCounters& c = driver.counters();
  // The run did go through every case.
  EXPECT_GT(moving, 200'000);
  EXPECT_GT(stops, 100);
  EXPECT_GT(silences, 20);
  EXPECT_GT(c.bad_twists, 1000);
  EXPECT_GT(c.stale_twists, 1000);
  EXPECT_GT(at_limit, 0) << "some twists drove a joint to its limit";
  EXPECT_GT(fastest, 0.99 * config.max_joint_speed) << "some commands were at the speed limit";
  EXPECT_EQ(c.states, 300'000);
}

}  // namespace
}  // namespace unveil
