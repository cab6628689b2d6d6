// The in-process runner: determinism, the paper's key claims per scenario (ideal profile), and the
// robot-side watchdog.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <utility>

#include "wmr/control/registry.hpp"
#include "wmr/sim/runner.hpp"

namespace wmr::sim {
namespace {

RunResult run_ideal(const std::string& scenario, const std::string& law, double period = 0.05) {
  RunConfig c = make_run_config("ideal");
  c.period_s = period;
  return run(make_plan(scenario, law), c);
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(Runner, SameSeedGivesTheSameRunBitForBit) {
  const auto plan = make_plan("eight_offset", "dfl");
  const auto a = run(plan, make_run_config("supermario", 7));
  const auto b = run(plan, make_run_config("supermario", 7));
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_TRUE(same_bits(a.trace[i].truth.x, b.trace[i].truth.x)) << i;
    ASSERT_TRUE(same_bits(a.trace[i].estimate.theta, b.trace[i].estimate.theta)) << i;
    ASSERT_TRUE(same_bits(a.trace[i].sent.omega, b.trace[i].sent.omega)) << i;
  }
}

TEST(Runner, MatchedEightIsLimitedOnlyByTheZeroOrderHold) {
  for (const char* law : {"linear", "nonlinear", "dfl", "io_linearization"}) {
    const auto coarse = run_ideal("eight_matched", law, 0.05);
    const auto fine = run_ideal("eight_matched", law, 0.01);
    ASSERT_TRUE(coarse.ok) << law;
    EXPECT_LT(*coarse.metrics.max_ep_m, 1e-3) << law << ": sub-millimetre with T_s = 50 ms";
    EXPECT_LT(*fine.metrics.max_ep_m, 0.5 * *coarse.metrics.max_ep_m)
        << law << ": the error shrinks with T_s";
  }
}

TEST(Runner, OffsetEightConverges) {
  for (const char* law : {"linear", "nonlinear", "dfl"}) {
    const auto r = run_ideal("eight_offset", law);
    ASSERT_TRUE(r.ok);
    const auto& end = r.trace.back();
    EXPECT_LT(
        std::hypot(end.reference.pose.x - end.estimate.x, end.reference.pose.y - end.estimate.y),
        5e-3)
        << law;
  }
}

TEST(Runner, FastPostureLawsParkWithAtMostOneBackup) {
  for (const char* scenario : {"forward_parking", "parallel_parking"}) {
    for (const char* law : {"polar", "dfl_posture"}) {
      const auto r = run_ideal(scenario, law);
      ASSERT_TRUE(r.ok) << scenario << " " << law << ": " << r.steps.back().ended_by;
      ASSERT_TRUE(r.metrics.settle_s.has_value()) << scenario << " " << law;
      EXPECT_LT(*r.metrics.settle_s, 40.0) << scenario << " " << law;
      EXPECT_LE(r.metrics.inversions, 1) << scenario << " " << law;
    }
  }
}

TEST(Runner, ViaPointParallelParkingBacksUpOnceThenGoesForward) {
  const auto r = run_ideal("parallel_parking", "dfl_posture");
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.steps[0].ended_by, "distance");
  EXPECT_EQ(r.metrics.inversions, 1);
  EXPECT_TRUE(within_terminal_bounds(r.metrics.final_error));
}

TEST(Runner, SlowPostureLawsReduceTheDistance) {
  for (const char* law : {"smooth_tv", "nonsmooth_tv"}) {
    const auto r = run_ideal("forward_parking", law);
    ASSERT_TRUE(r.ok) << law;
    const Pose2& e = r.metrics.final_error;
    EXPECT_LT(std::hypot(e.x, e.y), 0.25 * std::sqrt(2.0)) << law;
  }
}

TEST(Runner, WrongLawKindAndUnknownScenarioAreClearErrors) {
  EXPECT_THROW(make_plan("eight_matched", "polar"), std::invalid_argument);
  try {
    make_plan("figure_nine", "polar");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("forward_parking"), std::string::npos);
  }
}

TEST(Runner, WithoutCommandsTheRobotStaysAndTheWatchdogHolds) {
  RunConfig c = make_run_config("supermario");
  c.downlink->loss = link::LossModel::kIid;
  c.downlink->p_loss = 1.0;
  const auto r = run(make_plan("forward_parking", "polar"), c);
  EXPECT_LT(r.metrics.path_m, 1e-9);
  EXPECT_GT(r.metrics.frames_lost, 1000u);
}

TEST(Runner, AHugeStepDurationIsRefusedNotOverflowed) {
  // 1e19 s / 50 ms overflows a long: lround's result is unspecified (the step ended after one
  // period) and the trace reserve asked for a negative count. Now: a clear error, no throw.
  for (const double huge : {1e19, 1e300, task::kMaxStepDurationS * 1.01}) {
    Plan plan = make_plan("forward_parking", "polar");
    plan.steps.front().end.max_duration_s = huge;
    EXPECT_THROW(task::validate(plan), std::invalid_argument) << huge;
    RunResult r;
    ASSERT_NO_THROW(r = run(plan, make_run_config("ideal"))) << huge;
    EXPECT_FALSE(r.ok) << huge;
    ASSERT_EQ(r.steps.size(), 1u);
    EXPECT_NE(r.steps[0].ended_by.find("expected (0, 86400] s"), std::string::npos)
        << r.steps[0].ended_by;
    EXPECT_TRUE(r.trace.empty());
  }
}

TEST(Runner, APeriodTheRadioCannotCarryIsRefusedNamingBothNumbers) {
  // 10 ms: the 10-byte report needs 20.8 ms of the 4800 bit/s uplink; every command would
  // arrive stale and the robot would never move while the run reported ok.
  RunConfig c = make_run_config("supermario");
  c.period_s = 0.01;
  try {
    c.validate();
    FAIL() << "accepted a 10 ms period on the 4800 bit/s radio";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("period_s = 0.01"), std::string::npos) << m;
    EXPECT_NE(m.find("20.8333 ms"), std::string::npos) << m;
    EXPECT_NE(m.find("4800 bit/s uplink"), std::string::npos) << m;
  }
  // 50 ms with 35 ms of modem latency each way: each frame fits, but a report and its command
  // take 107.5 ms, more than the 2 periods a command may be old.
  c.period_s = 0.05;
  c.uplink->extra_latency_s = c.downlink->extra_latency_s = 0.035;
  try {
    c.validate();
    FAIL() << "accepted a period whose round trip exceeds the command age limit";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("107.5 ms"), std::string::npos) << m;
    EXPECT_NE(m.find("2 periods (100 ms)"), std::string::npos) << m;
  }
  c.uplink->extra_latency_s = c.downlink->extra_latency_s = 0.005;
  // The paper's 50 ms, a faster radio, or no radio: fine.
  c.period_s = 0.05;
  EXPECT_NO_THROW(c.validate());
  c.period_s = 0.01;
  c.uplink->bit_rate_bps = c.downlink->bit_rate_bps = 115200;
  c.uplink->extra_latency_s = c.downlink->extra_latency_s = 0.001;
  EXPECT_NO_THROW(c.validate());
  RunConfig ideal = make_run_config("ideal");
  ideal.period_s = 0.01;
  EXPECT_NO_THROW(ideal.validate());
}

TEST(Runner, InvalidConfigNamesTheValue) {
  RunConfig c = make_run_config("ideal");
  c.period_s = 0.0123;
  try {
    run(make_plan("forward_parking", "polar"), c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("period_s = 0.0123"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wmr::sim

namespace wmr::sim {
namespace {

RunResult run_supermario(const std::string& scenario, const std::string& law) {
  return run(make_plan(scenario, law), make_run_config("supermario", 1));
}

TEST(RunnerSupermario, TrackingErrorsAreCentimetreScaleAndDflIsBest) {
  const auto lin = run_supermario("eight_matched", "linear");
  const auto dfl = run_supermario("eight_matched", "dfl");
  EXPECT_LT(*lin.metrics.mean_ep_m, 0.01) << "the paper: 1.0 cm";
  EXPECT_LT(*dfl.metrics.mean_ep_m, *lin.metrics.mean_ep_m) << "the paper: 0.38 cm < 1.0 cm";
  EXPECT_GT(*lin.metrics.max_ep_m, 0.005) << "the start-from-rest transient of Sec. 5.5";
}

TEST(RunnerSupermario, Table71TimeVaryingLawsAreSlowAndErraticTheOthersFastAndNatural) {
  const auto smooth = run_supermario("forward_parking", "smooth_tv");
  const auto nonsmooth = run_supermario("forward_parking", "nonsmooth_tv");
  const auto polar = run_supermario("forward_parking", "polar");
  const auto dfl = run_supermario("forward_parking", "dfl_posture");
  EXPECT_FALSE(smooth.metrics.settle_s.has_value()) << "very slow: not within 100 s";
  EXPECT_GE(smooth.metrics.inversions, 10) << "many backups";
  ASSERT_TRUE(nonsmooth.metrics.settle_s.has_value());
  EXPECT_GE(nonsmooth.metrics.inversions, 5) << "backups";
  for (const auto* fast : {&polar, &dfl}) {
    ASSERT_TRUE(fast->metrics.settle_s.has_value()) << fast->plan.law;
    EXPECT_LT(*fast->metrics.settle_s, 20.0) << fast->plan.law;
    EXPECT_LT(4.0 * *fast->metrics.settle_s, *nonsmooth.metrics.settle_s) << fast->plan.law;
    EXPECT_LE(fast->metrics.inversions, 1) << fast->plan.law;
  }
  // Sec. 6.3: both polar commands saturate for 2 to 3 s.
  EXPECT_GT(polar.metrics.sat_v_s, 1.5);
  EXPECT_LT(polar.metrics.sat_v_s, 4.0);
}

TEST(RunnerSupermario, ParallelParkingPolarNoBackupDflOneBackup) {
  const auto polar = run_supermario("parallel_parking", "polar");
  const auto dfl = run_supermario("parallel_parking", "dfl_posture");
  EXPECT_EQ(polar.metrics.inversions, 0);
  EXPECT_EQ(dfl.metrics.inversions, 1);
  EXPECT_TRUE(polar.metrics.settle_s.has_value());
  EXPECT_TRUE(dfl.metrics.settle_s.has_value());
}

TEST(RunnerSupermario, OdometryErrorStaysSmallWithoutNonidealities) {
  const auto r = run_supermario("eight_matched", "dfl");
  EXPECT_LT(r.metrics.odometry_error_m, 0.005);
  EXPECT_EQ(r.metrics.frames_lost, 0u);
  // Every command is accepted: the guard judges each as it reaches the robot side, before the
  // driver (the last one would reach the boards after the end of the run: the radio takes 47.5 ms
  // from measurement to the boards, past the period's last 5 ms inner step).
  EXPECT_EQ(r.guard.accepted, r.trace.size());
  EXPECT_EQ(r.guard.stale + r.guard.out_of_sequence + r.guard.non_finite, 0u);
}

TEST(Runner, AfterLostReportsTheLawIsSteppedWithTheTimeThatElapsed) {
  // Radio loss on the uplink: some periods have no report, no step. Replaying each law on what it
  // was given, with elapsed_s = periods since its previous step x T_s, gives its outputs bit for
  // bit; replaying with one period each time (the old dt) does not.
  for (const auto& [scenario, law_name] :
       {std::pair{"eight_offset", "dfl"}, std::pair{"forward_parking", "smooth_tv"},
        std::pair{"forward_parking", "dfl_posture"}}) {
    RunConfig c = make_run_config("ideal");
    link::RadioLinkConfig radio;
    radio.bit_rate_bps = 1e6;
    radio.loss = link::LossModel::kIid;
    radio.p_loss = 0.3;
    radio.seed = 5;
    c.uplink = radio;
    const auto plan = make_plan(scenario, law_name);
    const auto r = run(plan, c);
    ASSERT_EQ(plan.steps.size(), 1u);
    const control::TaskSpec& task = plan.steps[0].task;
    for (const bool with_elapsed : {true, false}) {
      auto law = control::make_law(task.law, task.params);
      law->reset({plan.initial_pose, r.trace.front().reference, task.xi0});
      std::optional<std::uint64_t> previous;
      int gaps = 0;
      int same = 0;
      int stepped = 0;
      for (const TraceRow& row : r.trace) {
        if (!row.measured) continue;
        const auto k = static_cast<std::uint64_t>(std::llround(row.t / c.period_s));
        control::LawInput in;
        in.t = row.task_t;
        in.dt = c.period_s;
        if (with_elapsed && previous)
          in.elapsed_s = static_cast<double>(k - *previous) * c.period_s;
        if (previous && k > *previous + 1) ++gaps;
        previous = k;
        in.pose = row.estimate;
        in.reference = row.reference;
        const control::LawOutput out = law->step(in);
        ++stepped;
        if (same_bits(out.command.v, row.law.command.v) &&
            same_bits(out.command.omega, row.law.command.omega) &&
            same_bits(out.internals.xi, row.law.internals.xi)) {
          ++same;
        }
      }
      EXPECT_GT(gaps, 50) << scenario << " " << law_name << ": the radio lost reports";
      if (with_elapsed) {
        EXPECT_EQ(same, stepped) << scenario << " " << law_name;
      } else {
        EXPECT_LT(same, stepped) << scenario << " " << law_name << ": dt alone is not enough";
      }
    }
  }
}

}  // namespace
}  // namespace wmr::sim
