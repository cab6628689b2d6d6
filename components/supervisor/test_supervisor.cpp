// The supervisor's sequencing without a bus.
#include <gtest/gtest.h>

#include "supervisor.hpp"
#include "wmr/config/task_file.hpp"

namespace {

using wmr::supervisor::Sequencer;
using wmr::supervisor::StepReport;

wmr::task::Plan parking() {
  return wmr::config::load_task_file(std::string(WMR_SOURCE_DIR) +
                                     "/deploy/tasks/parallel_parking_dfl.yaml");
}

TEST(Supervisor, StepsFollowEachOtherThenIdle) {
  const auto plan = parking();
  ASSERT_GE(plan.steps.size(), 2u);
  Sequencer s(plan, "mario", 7);
  const auto t0 = s.first();
  EXPECT_EQ(t0.step, 0u);
  EXPECT_EQ(t0.start_period, 0u);
  EXPECT_EQ(t0.task_id, 7u);
  EXPECT_EQ(t0.steps_total, plan.steps.size());
  EXPECT_FALSE(s.on_report({1, 5, true, "distance", false}));  // not the running step
  for (std::uint32_t i = 0; i + 1 < plan.steps.size(); ++i) {
    const auto next = s.on_report({i, 100 * (i + 1), true, "distance", false});
    ASSERT_TRUE(next);
    EXPECT_EQ(next->step, i + 1);
    EXPECT_EQ(next->start_period, 100 * (i + 1) + 1);
    EXPECT_NE(next->kind, wmr::bus::TaskKind::kIdle);
  }
  const auto last = static_cast<std::uint32_t>(plan.steps.size() - 1);
  const auto idle = s.on_report({last, 999, true, "terminal_bounds", false});
  ASSERT_TRUE(idle);
  EXPECT_EQ(idle->kind, wmr::bus::TaskKind::kIdle);
  EXPECT_EQ(idle->start_period, 1000u);
  EXPECT_TRUE(s.done());
  EXPECT_TRUE(s.ok());
}

TEST(Supervisor, AbortingFailureEndsWithIdle) {
  auto plan = parking();
  plan.steps[0].on_failure = wmr::task::OnFailure::kAbort;
  Sequencer s(plan, "mario", 1);
  const auto idle = s.on_report({0, 20, false, "timeout", false});
  ASSERT_TRUE(idle);
  EXPECT_EQ(idle->kind, wmr::bus::TaskKind::kIdle);
  EXPECT_EQ(idle->start_period, 21u);
  EXPECT_TRUE(s.done());
  EXPECT_FALSE(s.ok());
}

TEST(Supervisor, ContinueGoesOnButFails) {
  auto plan = parking();
  plan.steps[0].on_failure = wmr::task::OnFailure::kContinue;
  Sequencer s(plan, "mario", 1);
  const auto next = s.on_report({0, 20, false, "timeout", false});
  ASSERT_TRUE(next);
  EXPECT_EQ(next->step, 1u);
  EXPECT_FALSE(s.done());
  EXPECT_FALSE(s.ok());
}

TEST(Supervisor, RefusalAbortsWhateverOnFailureSays) {
  auto plan = parking();
  plan.steps[0].on_failure = wmr::task::OnFailure::kContinue;
  Sequencer s(plan, "mario", 1);
  wmr::bus::TaskStatus st;
  st.task_id = 1;
  st.step = 0;
  st.period = 0;
  st.state = wmr::bus::TaskState::kFailed;
  st.message = "law 'dfl_posture': xi0 = 0: forbidden";
  const auto r = wmr::supervisor::to_report(st);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->refused);
  EXPECT_EQ(r->ended_by, "error: law 'dfl_posture': xi0 = 0: forbidden");
  const auto idle = s.on_report(*r);
  ASSERT_TRUE(idle);
  EXPECT_EQ(idle->kind, wmr::bus::TaskKind::kIdle);
  EXPECT_EQ(idle->start_period, 1u);
}

TEST(Supervisor, RunningStatusIsNoEnd) {
  wmr::bus::TaskStatus st;
  st.state = wmr::bus::TaskState::kRunning;
  EXPECT_FALSE(wmr::supervisor::to_report(st));
}

TEST(Supervisor, MissingComponentsAreNamedWithTheirHosts) {
  const std::vector<std::string> expected{"robot@robot_pc", "controller@desk", "recorder@desk"};
  EXPECT_TRUE(wmr::supervisor::missing_components(
                  expected, {"recorder@desk", "robot@robot_pc", "controller@desk", "other@x"})
                  .empty());
  const auto missing =
      wmr::supervisor::missing_components(expected, {"controller@desk", "robot@desk"});
  EXPECT_EQ(missing, (std::vector<std::string>{"robot@robot_pc", "recorder@desk"}));
  EXPECT_EQ(wmr::supervisor::describe_components(missing),
            "robot (on host robot_pc), recorder (on host desk)");
  // Two robots of one name need two participants.
  EXPECT_EQ(wmr::supervisor::missing_components({"robot@a", "robot@a"}, {"robot@a"}).size(), 1u);
}

}  // namespace
