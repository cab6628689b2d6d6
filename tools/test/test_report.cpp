// The run report (tools/sim/report.cpp): the robot's guard counters are in the JSON and the
// table, so that a run whose commands were refused does not look like a clean success.
#include <gtest/gtest.h>

#include "sim/report.hpp"

namespace wmr::report {
namespace {

sim::RunResult result_with_guard(const robot::GuardCounters& g) {
  sim::RunResult r;
  r.plan = sim::make_plan("forward_parking", "polar");
  r.config = sim::make_run_config("supermario");
  r.guard = g;
  return r;
}

TEST(Report, GuardCountersAreInTheJsonByKind) {
  const auto j = to_json(result_with_guard({5, 1, 2, 3, 400, 97, 0, 0}));
  ASSERT_TRUE(j.contains("guard")) << j.dump();
  const auto& g = j["guard"];
  EXPECT_EQ(g["accepted"], 5u);
  EXPECT_EQ(g["non_finite"], 1u);
  EXPECT_EQ(g["out_of_range"], 2u);
  EXPECT_EQ(g["out_of_sequence"], 3u);
  EXPECT_EQ(g["stale"], 400u);
  EXPECT_EQ(g["refused"], 406u);
  EXPECT_EQ(g["watchdog_stops"], 97u);
}

TEST(Report, TheTableShowsRefusalsAndSaysWhichKind) {
  const auto t = table({result_with_guard({5, 1, 2, 3, 400, 97, 0, 0})});
  EXPECT_NE(t.find("refused"), std::string::npos) << t;
  EXPECT_NE(t.find("the robot refused 406 of 411 commands (stale 400, out of sequence 3, out of "
                   "range 2, non-finite 1); its watchdog stopped the wheels in 97 periods"),
            std::string::npos)
      << t;
  const auto clean = table({result_with_guard({100, 0, 0, 0, 0, 0, 0, 0})});
  EXPECT_EQ(clean.find("the robot refused"), std::string::npos) << clean;
}

}  // namespace
}  // namespace wmr::report
