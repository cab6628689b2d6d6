// StepExecutor::resume (a controller started again mid-step, docs/RELIABILITY.md): the step keeps
// its time and its end; the law starts afresh from the estimate at the reference of that period.
#include <gtest/gtest.h>

#include "wmr/sim/runner.hpp"
#include "wmr/task/executor.hpp"

namespace wmr::task {
namespace {

struct Steps {
  std::vector<PeriodOutput> out;  ///< by period, from `from`
  std::uint64_t from = 0;
};

/// Steps `e` from period `from` until its step ends (the estimate: the reference's pose, as if
/// tracking were perfect), at most 10000 periods.
Steps step_until_end(StepExecutor& e, std::uint64_t from) {
  Steps r;
  r.from = from;
  for (std::uint64_t k = from; k < from + 10000; ++k) {
    PeriodInput in;
    in.period = k;
    in.pose = e.reference_at(k).pose;
    r.out.push_back(e.period(in));
    if (r.out.back().ended) break;
  }
  return r;
}

TEST(ExecutorResume, ATrackingStepKeepsItsTimeAndEndsWhenTheOriginalWould) {
  const sim::RunConfig c = sim::make_run_config("ideal");
  const Plan plan = sim::make_plan("eight_matched", "dfl");
  const PlanStep& step = plan.steps.at(0);
  StepExecutor first(c.command_path, c.period_s);
  first.start(step, 100, plan.initial_pose, {});
  const Steps a = step_until_end(first, 100);

  StepExecutor again(c.command_path, c.period_s);
  constexpr std::uint64_t kNow = 400;  // 300 periods (15 s) into the step
  again.resume(step, 100, kNow, a.out[kNow - 100].reference.pose, {});
  const Steps b = step_until_end(again, kNow);

  ASSERT_FALSE(b.out.empty());
  EXPECT_DOUBLE_EQ(b.out.front().task_t, 300 * c.period_s);
  EXPECT_EQ(b.out.front().reference.pose.x, a.out[kNow - 100].reference.pose.x);
  EXPECT_EQ(b.out.front().reference.pose.y, a.out[kNow - 100].reference.pose.y);
  // It ends at the original's end period, by the same rule.
  EXPECT_EQ(b.from + b.out.size(), a.from + a.out.size());
  EXPECT_EQ(b.out.back().ended_by, a.out.back().ended_by);
  EXPECT_TRUE(b.out.back().ok);
}

TEST(ExecutorResume, APostureStepResumesToItsGoal) {
  const sim::RunConfig c = sim::make_run_config("ideal");
  const Plan plan = sim::make_plan("forward_parking", "polar");
  const PlanStep& step = plan.steps.at(0);
  StepExecutor e(c.command_path, c.period_s);
  e.resume(step, 0, 40, plan.initial_pose, {});
  PeriodInput in;
  in.period = 40;
  in.pose = plan.initial_pose;
  const PeriodOutput out = e.period(in);
  EXPECT_TRUE(out.stepped);
  EXPECT_DOUBLE_EQ(out.task_t, 40 * c.period_s);
  EXPECT_EQ(out.reference.pose.x, step.goal.x);
}

TEST(ExecutorResume, ResumingBeforeTheStartIsRefusedNamingBoth) {
  const sim::RunConfig c = sim::make_run_config("ideal");
  const Plan plan = sim::make_plan("eight_matched", "dfl");
  StepExecutor e(c.command_path, c.period_s);
  try {
    e.resume(plan.steps.at(0), 50, 49, plan.initial_pose, {});
    FAIL() << "accepted";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("resumed at period 49, before its start 50"),
              std::string::npos)
        << err.what();
  }
}

}  // namespace
}  // namespace wmr::task
