// The robot side of the loop: the command guard refuses what it must, and the watchdog stops the
// wheels when the server goes silent.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "wmr/robot/robot_core.hpp"

namespace wmr::robot {
namespace {

RobotCoreConfig ideal() {
  RobotCoreConfig c;
  c.emulator = make_profile("ideal");
  return c;
}

/// Runs one period answering its report with `w` (as seq `seq`, default: this period).
void period(RobotCore& r, const WheelSpeeds& w, std::optional<std::uint32_t> seq = {}) {
  const auto rep = r.begin_period();
  r.receive_command(seq.value_or(rep.period), w, *rep.delivered_at_s);
  r.end_period();
}

TEST(RobotCore, AcceptsAFreshValidCommand) {
  RobotCore r(ideal(), {});
  period(r, {2.0, 2.0});
  EXPECT_EQ(r.counters().accepted, 1u);
  EXPECT_GT(r.emulator().true_pose().x, 0.0);
}

TEST(RobotCore, RefusesNonFiniteOutOfRangeReplayedAndStaleCommands) {
  RobotCore r(ideal(), {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  period(r, {nan, 1.0});
  period(r, {25.0, 1.0});     // beyond Ω = 20 rad/s
  period(r, {1.0, 1.0});      // accepted, seq 2
  period(r, {1.0, 1.0}, 2u);  // a replay of seq 2 in period 3
  period(r, {1.0, 1.0}, 0u);  // answers a report 4 periods old
  const auto& c = r.counters();
  EXPECT_EQ(c.non_finite, 1u);
  EXPECT_EQ(c.out_of_range, 1u);
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.out_of_sequence, 2u) << "seq 0 is also older than the last applied";
  for (int k = 0; k < 3; ++k) {
    (void)r.begin_period();
    r.end_period();
  }
  EXPECT_EQ(r.judge(r.period() - 3, {1, 1}), CommandVerdict::kStale) << "newer, but too old";
  EXPECT_EQ(r.judge(r.period(), {1, 1}), CommandVerdict::kAccepted);
}

TEST(RobotCore, SilentServerStopsTheWheelsWithinThreePeriods) {
  RobotCore r(ideal(), {});
  period(r, {3.0, 3.0});
  double last_x = r.emulator().true_pose().x;
  int moving_periods = 0;
  for (int k = 0; k < 10; ++k) {
    (void)r.begin_period();  // the server does not answer
    r.end_period();
    const double x = r.emulator().true_pose().x;
    if (x > last_x + 1e-12) ++moving_periods;
    last_x = x;
  }
  EXPECT_LE(moving_periods, 3);
  EXPECT_GE(r.counters().watchdog_stops, 1u);
  EXPECT_EQ(r.emulator().wheel_speeds(), WheelSpeeds{});
}

TEST(RobotCore, ContinuesTheNumberingOfAReplacedRobot) {
  RobotCore r(ideal(), {}, 100);
  EXPECT_EQ(r.first_period(), 100u);
  EXPECT_EQ(r.begin_period().period, 100u);
  EXPECT_EQ(r.judge(100, {1, 1}), CommandVerdict::kAccepted);
  EXPECT_EQ(r.judge(99, {1, 1}), CommandVerdict::kAccepted) << "answers the previous robot";
  EXPECT_EQ(r.judge(97, {1, 1}), CommandVerdict::kStale);
  r.receive_command(100, {2.0, 2.0}, r.time_s());
  r.end_period();
  EXPECT_EQ(r.counters().accepted, 1u);
  EXPECT_EQ(r.counters().watchdog_stops, 0u) << "the watchdog counts from the first period";
  for (int k = 0; k < 2; ++k) {
    (void)r.begin_period();
    r.end_period();
  }
  EXPECT_EQ(r.counters().watchdog_stops, 0u);
  EXPECT_NE(r.emulator().wheel_speeds(), WheelSpeeds{});
  (void)r.begin_period();  // period 103: 3 periods without a command
  r.end_period();
  EXPECT_EQ(r.counters().watchdog_stops, 1u);
  EXPECT_EQ(r.emulator().wheel_speeds(), WheelSpeeds{});
}

TEST(RobotCore, EmergencyStopHoldsTheWheelsAtZeroFromThePeriodItIsSeenIn) {
  RobotCore r(ideal(), {});
  for (int k = 0; k < 3; ++k) period(r, {5.0, 5.0});
  ASSERT_EQ(r.emulator().wheel_speeds(), (WheelSpeeds{5.0, 5.0}));
  r.set_emergency_stop(true);  // at the start of period 3, before the guard
  EXPECT_EQ(r.emergency_stop_period(), 3u);
  const auto rep = r.begin_period();
  EXPECT_EQ(r.receive_command(rep.period, {5.0, 5.0}, *rep.delivered_at_s),
            CommandVerdict::kEstopped);
  r.end_period();
  EXPECT_EQ(r.emulator().wheel_speeds(), WheelSpeeds{}) << "zero within the period";
  const Pose2 stopped = r.emulator().true_pose();
  for (int k = 0; k < 10; ++k) period(r, {5.0, 5.0});  // the controller keeps sending
  EXPECT_EQ(r.emulator().true_pose(), stopped) << "no motion while engaged";
  const GuardCounters& c = r.counters();
  EXPECT_EQ(c.estopped, 11u);
  EXPECT_EQ(c.accepted, 3u);
  EXPECT_EQ(c.watchdog_stops, 0u) << "the stop is the estop's, not the watchdog's";
  EXPECT_EQ(to_string(CommandVerdict::kEstopped), "estopped");
  // Released: commands are judged again; the watchdog counts from the release.
  r.set_emergency_stop(false);
  EXPECT_FALSE(r.emergency_stopped());
  period(r, {5.0, 5.0});
  EXPECT_EQ(c.accepted, 4u);
  EXPECT_EQ(r.emulator().wheel_speeds(), (WheelSpeeds{5.0, 5.0}));
  EXPECT_NE(r.emulator().true_pose(), stopped);
}

TEST(RobotCore, TheLimiterSitsBetweenTheGuardAndTheDriver) {
  RobotCoreConfig cfg = ideal();
  cfg.limiter.max_accel_radps2 = 100.0;  // 5 rad/s a period
  cfg.limiter.max_jerk_radps3 = 0.0;
  RobotCore r(cfg, {});
  std::vector<double> applied;
  for (int k = 0; k < 4; ++k) {
    period(r, {-20.0, -20.0});
    applied.push_back(r.emulator().wheel_speeds().right);
  }
  EXPECT_EQ(applied, (std::vector<double>{-5.0, -10.0, -15.0, -20.0}));
  applied.clear();
  for (int k = 0; k < 9; ++k) {
    period(r, {20.0, 20.0});
    applied.push_back(r.emulator().wheel_speeds().right);
  }
  EXPECT_EQ(applied, (std::vector<double>{-15, -10, -5, 0, 5, 10, 15, 20, 20}))
      << "the -20 -> +20 step takes 8 periods";
  EXPECT_EQ(r.counters().limited, 3u + 7u);
  EXPECT_EQ(r.counters().accepted, 13u) << "limited, not refused";
  // The held command keeps ramping in periods without a command; a safety stop is not limited.
  period(r, {-20.0, -20.0});
  EXPECT_EQ(r.emulator().wheel_speeds().right, 15.0);
  (void)r.begin_period();
  r.end_period();
  EXPECT_EQ(r.emulator().wheel_speeds().right, 10.0) << "the held -20, still limited";
  r.set_emergency_stop(true);
  (void)r.begin_period();
  r.end_period();
  EXPECT_EQ(r.emulator().wheel_speeds(), WheelSpeeds{}) << "the stop bypasses the limiter";
  r.set_emergency_stop(false);
  period(r, {20.0, 20.0});
  EXPECT_EQ(r.emulator().wheel_speeds().right, 5.0) << "from rest after the release";
}

TEST(RobotCore, WithTheDefaultLimitsAFullReversalIsNotAppliedInOnePeriod) {
  RobotCore r(ideal(), {});
  for (int k = 0; k < 10; ++k) period(r, {-20.0, -20.0});
  ASSERT_EQ(r.emulator().wheel_speeds().right, -20.0);
  const std::uint64_t before = r.counters().limited;
  int periods = 0;
  while (r.emulator().wheel_speeds().right != 20.0 && periods < 100) {
    period(r, {20.0, 20.0});
    ++periods;
  }
  EXPECT_GE(periods, 3) << "40 rad/s at 300 rad/s^2 and T_s = 50 ms";
  EXPECT_EQ(r.counters().limited - before, static_cast<std::uint64_t>(periods - 1));
}

TEST(RobotCore, BadLimiterConfigIsRefusedByName) {
  RobotCoreConfig c = ideal();
  c.limiter.max_accel_radps2 = -3.0;
  try {
    RobotCore r(c, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_accel_radps2 = -3"), std::string::npos) << e.what();
  }
}

TEST(RobotCore, InvalidConfigNamesTheValue) {
  RobotCoreConfig c = ideal();
  c.guard.watchdog_periods = 0;
  try {
    RobotCore r(c, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("watchdog_periods = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wmr::robot
