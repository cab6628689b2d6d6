// The driver seam: the guard and the watchdog stay in front of any driver, the boards get one
// frame a period, the boards' own watchdog stops them, and the emulated modem never queues.
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <vector>

#include "wmr/robot/emulator_driver.hpp"
#include "wmr/robot/robot_core.hpp"
#include "wmr/robot/wheel_board.hpp"

namespace wmr::robot {
namespace {

/// A driver that records what the robot core hands it.
class RecordingDriver final : public WheelDriver {
 public:
  struct Write {
    WheelSpeeds wheels;
    double t_s = 0.0;
  };
  std::vector<Write>* writes = nullptr;
  bool deliver = true;
  std::vector<double> stamps;  ///< the boards' stamp of each report (empty: k·T_s)
  std::size_t reads = 0;
  [[nodiscard]] std::string_view name() const override { return "recording"; }
  std::optional<DriverReport> read(std::uint32_t period, double t_s) override {
    if (!deliver) return std::nullopt;
    DriverReport r;
    r.sample.seq = period;
    r.sample.stamp_s = reads < stamps.size() ? stamps[reads] : 0.05 * period;
    ++reads;
    r.delivered_at_s = t_s + 0.01;
    return r;
  }
  void write(const WheelSpeeds& wheels, double t_s) override { writes->push_back({wheels, t_s}); }
  void finish_period(double) override {}
  [[nodiscard]] LinkStatus status() const override { return {}; }
};

RobotCoreConfig config() {
  RobotCoreConfig c;
  c.emulator = make_profile("supermario");
  return c;
}

TEST(RobotCoreDriver, RefusedCommandsNeverReachTheDriverAndEveryPeriodSendsOneFrame) {
  std::vector<RecordingDriver::Write> writes;
  auto d = std::make_unique<RecordingDriver>();
  d->writes = &writes;
  RobotCore core(std::move(d), config());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto r = core.begin_period();  // period 0: a good command
  EXPECT_EQ(core.receive_command(0, {2.0, 1.0}, *r.delivered_at_s), CommandVerdict::kAccepted);
  core.end_period();
  r = core.begin_period();  // period 1: only refused ones
  EXPECT_EQ(core.receive_command(1, {nan, 1.0}, 0.0), CommandVerdict::kNonFinite);
  EXPECT_EQ(core.receive_command(1, {25.0, 1.0}, 0.0), CommandVerdict::kOutOfRange);
  EXPECT_EQ(core.receive_command(0, {3.0, 3.0}, 0.0), CommandVerdict::kOutOfSequence);
  core.end_period();
  ASSERT_EQ(writes.size(), 2u) << "one frame per period";
  EXPECT_EQ(writes[0].wheels, (WheelSpeeds{2.0, 1.0}));
  EXPECT_DOUBLE_EQ(writes[0].t_s, 0.01);
  EXPECT_EQ(writes[1].wheels, (WheelSpeeds{2.0, 1.0})) << "the held command, not a refused one";
  EXPECT_DOUBLE_EQ(writes[1].t_s, 0.06) << "handed over when the period's report arrived";
}

TEST(RobotCoreDriver, TheWatchdogSendsAStopAfterThreeSilentPeriods) {
  std::vector<RecordingDriver::Write> writes;
  auto d = std::make_unique<RecordingDriver>();
  d->writes = &writes;
  d->deliver = false;  // the link carries no reports: the server cannot answer
  RobotCore core(std::move(d), config());
  (void)core.begin_period();
  core.receive_command(0, {2.0, 2.0}, 0.0);
  core.end_period();
  for (int k = 1; k <= 4; ++k) {
    (void)core.begin_period();
    core.end_period();
  }
  ASSERT_EQ(writes.size(), 5u);
  EXPECT_EQ(writes[1].wheels, (WheelSpeeds{2.0, 2.0}));
  EXPECT_EQ(writes[2].wheels, (WheelSpeeds{2.0, 2.0}));
  EXPECT_EQ(writes[3].wheels, WheelSpeeds{}) << "period 3: three periods after the last command";
  EXPECT_EQ(writes[4].wheels, WheelSpeeds{});
  EXPECT_EQ(core.counters().watchdog_stops, 2u);
  EXPECT_THROW((void)core.emulator(), std::logic_error) << "real hardware has no ground truth";
}

TEST(RobotCoreDriver, APeriodTheCallerMissedIsSkippedToFollowTheBoardsClock) {
  std::vector<RecordingDriver::Write> writes;
  auto d = std::make_unique<RecordingDriver>();
  d->writes = &writes;
  d->stamps = {10.00, 10.05, 10.20, 10.25};  // the caller missed the boards' 10.10 and 10.15
  RobotCore core(std::move(d), config());
  std::vector<std::uint32_t> periods;
  for (int i = 0; i < 4; ++i) {
    const auto r = core.begin_period(1.0 + i);
    periods.push_back(r.period);
    core.receive_command(r.period, {1.0, 1.0}, 1.0 + i);
    core.end_period(1.0 + i);
  }
  EXPECT_EQ(periods, (std::vector<std::uint32_t>{0, 1, 4, 5}));
  EXPECT_EQ(core.periods_skipped(), 2u);
  EXPECT_EQ(core.counters().accepted, 4u) << "the answer to the skipped-to period is fresh";
  EXPECT_EQ(writes.size(), 4u) << "no frames for the skipped periods";
}

TEST(WheelBoard, ItsOwnWatchdogStopsTheWheelsWhenFramesStop) {
  WheelBoardConfig c;
  c.emulator = make_profile("ideal");
  c.watchdog_s = 0.25;  // 50 inner steps of 5 ms
  WheelBoard b(c, {});
  b.command(WheelSpeeds{3.0, 3.0});
  for (int j = 0; j < 50; ++j) b.step_inner();
  EXPECT_EQ(b.emulator().wheel_speeds(), (WheelSpeeds{3.0, 3.0})) << "49 steps after: running";
  EXPECT_FALSE(b.watchdog_stopped());
  b.step_inner();
  EXPECT_TRUE(b.watchdog_stopped());
  EXPECT_EQ(b.emulator().wheel_speeds(), WheelSpeeds{});
  EXPECT_EQ(b.counters().watchdog_trips, 1u);
  b.command(link::CommandFrame{0, 10, -10});  // levels
  b.step_inner();
  EXPECT_FALSE(b.watchdog_stopped());
  EXPECT_NEAR(b.emulator().wheel_speeds().right, 10 * c.emulator.command_step_radps(), 1e-12);
  EXPECT_NEAR(b.emulator().wheel_speeds().left, -10 * c.emulator.command_step_radps(), 1e-12);
}

TEST(WheelBoard, LatchedFramesCountTheirSeqAndCycle) {
  WheelBoardConfig c;
  c.emulator = make_profile("supermario");
  WheelBoard b(c, {});
  b.command(WheelSpeeds{5.0, 5.0});
  for (int j = 0; j < 300; ++j) b.step_inner();
  const link::EncoderFrame f0 = b.latch_frame();
  const link::EncoderFrame f1 = b.latch_frame();
  EXPECT_EQ(f0.seq, 0u);
  EXPECT_EQ(f1.seq, 1u);
  EXPECT_EQ(f0.cycle, static_cast<std::uint8_t>(300 % 256));
  EXPECT_GT(f0.ticks_right, 0u);
}

TEST(EmulatorDriver, AFrameHandedOverWhileTheModemSendsWaitsAndANewerOneReplacesIt) {
  EmulatorDriverConfig c;
  c.board.emulator = make_profile("ideal");
  c.downlink = link::RadioLinkConfig{};  // 8 bytes: 16.7 ms on the air
  EmulatorDriver d(c, {});
  (void)d.read(0, 0.0);
  d.write({1.0, 1.0}, 0.000);  // on the air until 16.7 ms
  d.write({2.0, 2.0}, 0.001);  // waits
  d.write({3.0, 3.0}, 0.002);  // replaces the waiting one
  d.finish_period(0.05);
  EXPECT_EQ(d.status().counters.superseded, 1u);
  EXPECT_EQ(d.status().counters.frames_tx, 2u);
  // The third command left at 16.7 ms and arrived at 33.3 ms: applied from the 35 ms step on.
  EXPECT_EQ(d.emulator()->wheel_speeds(), (WheelSpeeds{3.0, 3.0}));
}

}  // namespace
}  // namespace wmr::robot
