// The robot side's wheel limiter: acceleration and jerk held per wheel, counted when it acts,
// invisible (bit for bit) below its limits; bad limits refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "wmr/robot/wheel_limiter.hpp"

namespace wmr::robot {
namespace {

constexpr double kTs = 0.05;
constexpr double kTol = 1e-9;

WheelLimiterConfig limits(double accel, double jerk) {
  WheelLimiterConfig c;
  c.max_accel_radps2 = accel;
  c.max_jerk_radps3 = jerk;
  return c;
}

/// Drives `target` from `from` until the output reaches it (at most `max_periods`), checking
/// every period's acceleration and jerk against the limits and that the output never goes past
/// the target. Returns the periods it took.
int ramp(WheelLimiter& l, double from, double target, int max_periods = 1000) {
  l.reset({from, from});
  double out = from;
  double rate = 0.0;
  const double a_max = l.config().max_accel_radps2;
  const double j_max = l.config().max_jerk_radps3;
  for (int n = 1; n <= max_periods; ++n) {
    const WheelSpeeds w = l.apply({target, target});
    EXPECT_EQ(w.right, w.left);
    const double a = (w.right - out) / kTs;
    if (a_max > 0.0) {
      EXPECT_LE(std::abs(a), a_max + kTol) << "period " << n;
    }
    if (j_max > 0.0) {
      EXPECT_LE(std::abs(a - rate) / kTs, j_max + kTol) << "period " << n;
    }
    EXPECT_LE(std::min(from, target) - kTol, w.right) << "period " << n << ": past the target";
    EXPECT_LE(w.right, std::max(from, target) + kTol) << "period " << n << ": past the target";
    out = w.right;
    rate = a;
    if (w.right == target) return n;
  }
  ADD_FAILURE() << "did not reach " << target << " in " << max_periods << " periods";
  return max_periods;
}

TEST(WheelLimiter, AStepFromMinusToPlusTwentyTakesManyPeriods) {
  WheelLimiter l(limits(100.0, 2000.0), kTs);
  const int n = ramp(l, -20.0, 20.0);
  // 40 rad/s at 100 rad/s² is 0.4 s = 8 periods at least, more with the jerk ramps.
  EXPECT_GE(n, 8);
  EXPECT_LE(n, 14);
  EXPECT_EQ(l.count(), static_cast<std::uint64_t>(n - 1)) << "the last period lands unlimited";
  EXPECT_FALSE(l.acted());
  EXPECT_EQ(l.apply({20.0, 20.0}), (WheelSpeeds{20.0, 20.0})) << "at rest at the target";
  EXPECT_EQ(l.count(), static_cast<std::uint64_t>(n - 1));
}

TEST(WheelLimiter, EachLimitHoldsAlone) {
  WheelLimiter accel_only(limits(50.0, 0.0), kTs);
  EXPECT_EQ(ramp(accel_only, -20.0, 20.0), 16) << "40 rad/s at 2.5 rad/s a period";
  WheelLimiter jerk_only(limits(0.0, 1000.0), kTs);
  EXPECT_GE(ramp(jerk_only, -20.0, 20.0), 6) << "no overshoot either";
  WheelLimiter down(limits(100.0, 2000.0), kTs);
  EXPECT_GE(ramp(down, 20.0, 0.0), 4) << "towards rest as well";
}

TEST(WheelLimiter, EveryPeriodWithinTheLimitsWhateverTheTargets) {
  WheelLimiter l(limits(80.0, 1500.0), kTs);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> speed(-20.0, 20.0);
  WheelSpeeds out{};
  WheelSpeeds rate{};
  for (int k = 0; k < 2000; ++k) {
    const WheelSpeeds w = l.apply({speed(rng), speed(rng)});
    const WheelSpeeds a{(w.right - out.right) / kTs, (w.left - out.left) / kTs};
    ASSERT_LE(std::abs(a.right), 80.0 + kTol) << k;
    ASSERT_LE(std::abs(a.left), 80.0 + kTol) << k;
    ASSERT_LE(std::abs(a.right - rate.right) / kTs, 1500.0 + kTol) << k;
    ASSERT_LE(std::abs(a.left - rate.left) / kTs, 1500.0 + kTol) << k;
    ASSERT_LE(std::abs(w.right), 20.0 + kTol) << k;
    out = w;
    rate = a;
  }
  EXPECT_GT(l.count(), 1000u);
}

TEST(WheelLimiter, BelowItsLimitsItChangesNothingBitForBit) {
  WheelLimiter l(limits(100.0, 2000.0), kTs);
  double max_a = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * kTs;
    // 2 rad/s and 1.5 rad/s sines: |a| ≤ 2 rad/s², |j| ≤ 2 rad/s³ (and the start from rest).
    const WheelSpeeds target{2.0 * std::sin(t), 1.5 * std::sin(t) + 0.3 * std::cos(2 * t) - 0.3};
    const WheelSpeeds w = l.apply(target);
    ASSERT_EQ(w.right, target.right) << k;
    ASSERT_EQ(w.left, target.left) << k;
    ASSERT_FALSE(l.acted()) << k;
    max_a = std::max(max_a, std::abs(target.right - 2.0 * std::sin(t - kTs)) / kTs);
  }
  EXPECT_EQ(l.count(), 0u);
  EXPECT_GT(l.target_peaks().accel_radps2, 1.5) << "measured, though not limited";
  EXPECT_LT(l.target_peaks().accel_radps2, 2.1);
  EXPECT_GT(l.target_peaks().jerk_radps3, 0.5);
  EXPECT_GT(max_a, 1.5);
}

TEST(WheelLimiter, ZeroMeansNoLimit) {
  WheelLimiter l(limits(0.0, 0.0), kTs);
  EXPECT_EQ(l.apply({20.0, -20.0}), (WheelSpeeds{20.0, -20.0}));
  EXPECT_EQ(l.apply({-20.0, 20.0}), (WheelSpeeds{-20.0, 20.0}));
  EXPECT_EQ(l.count(), 0u);
  EXPECT_DOUBLE_EQ(l.target_peaks().accel_radps2, 800.0);
  EXPECT_DOUBLE_EQ(l.target_peaks().jerk_radps3, 1200.0 / kTs);
}

TEST(WheelLimiter, BadLimitsAreRefusedByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    WheelLimiterConfig c;
    const char* expected;
  };
  for (const Case& k : {Case{limits(-1.0, 0.0), "max_accel_radps2 = -1: expected a finite"},
                        Case{limits(nan, 0.0), "max_accel_radps2 = nan"},
                        Case{limits(0.0, inf), "max_jerk_radps3 = inf"},
                        Case{limits(0.0, -5.0), "max_jerk_radps3 = -5: expected a finite jerk"}}) {
    try {
      WheelLimiter l(k.c, kTs);
      ADD_FAILURE() << "accepted: " << k.expected;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(k.expected), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(WheelLimiter(limits(1.0, 1.0), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace wmr::robot
