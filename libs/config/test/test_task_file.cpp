// Task files: every file in deploy/tasks loads, malformed ones are refused with file:line:reason,
// and a task file runs in the simulator exactly like the scenario it describes.
#include <gtest/gtest.h>

#include <filesystem>

#include "wmr/config/run_settings.hpp"
#include "wmr/config/task_file.hpp"
#include "wmr/sim/runner.hpp"

namespace wmr::config {
namespace {

const std::filesystem::path kTasks = std::filesystem::path(WMR_SOURCE_DIR) / "deploy" / "tasks";

TEST(TaskFile, EveryShippedTaskFileLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kTasks)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_task_file(entry.path())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 8);
}

TEST(TaskFile, ViaPointParkingHasTheCompensatorReset) {
  const auto plan = load_task_file(kTasks / "parallel_parking_dfl.yaml");
  ASSERT_EQ(plan.steps.size(), 2u);
  EXPECT_EQ(plan.steps[0].task.xi0, -0.3);
  EXPECT_EQ(plan.steps[1].task.xi0, 0.3);
  EXPECT_EQ(plan.steps[0].end.within_distance_m, 0.05);
  EXPECT_TRUE(plan.steps[1].end.terminal_bounds);
  EXPECT_TRUE(plan.steps[1].end.timeout_fails);
}

TEST(TaskFile, RunsInTheSimulatorLikeTheScenario) {
  auto plan = load_task_file(kTasks / "parallel_parking_dfl.yaml");
  const auto cfg = sim::make_run_config("ideal");
  const auto r = sim::run(plan, cfg);
  EXPECT_TRUE(r.ok) << r.steps.back().ended_by;
  EXPECT_EQ(r.steps.back().ended_by, "terminal_bounds");
  EXPECT_EQ(r.metrics.inversions, 1);
}

void expect_error(const std::string& yaml, const std::string& fragment, int line) {
  try {
    (void)parse_task(yaml, "bad.yaml");
    FAIL() << "accepted: " << yaml;
  } catch (const TaskFileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.yaml:" + std::to_string(line) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

TEST(TaskFile, MalformedFilesAreRefusedWithLineAndReason) {
  expect_error("steps: [", "", 1);
  expect_error("name: x\nsteps: []\n", "non-empty", 2);
  expect_error("steps:\n  - posture: [0, 0, 0]\n    law: warp_drive\n    duration_s: 3\n",
               "unknown control law 'warp_drive'", 2);
  expect_error("steps:\n  - posture: [0, 0]\n    law: polar\n    duration_s: 3\n",
               "[x_m, y_m, theta_rad]", 2);
  expect_error(
      "steps:\n  - posture: [0, 0, 0]\n    law: polar\n    params: {k1: .nan}\n"
      "    duration_s: 3\n",
      "k1", 4);
  expect_error(
      "steps:\n  - posture: [0, 0, 0]\n    law: polar\n    params: {k9: 1}\n"
      "    duration_s: 3\n",
      "unknown parameter 'k9'", 2);
  expect_error(
      "steps:\n  - posture: [0, 0, 0]\n    law: polar\n    until: {terminal_bounds: true}\n",
      "needs timeout_s", 2);
  expect_error("steps:\n  - track: {path: eight}\n    law: polar\n", "posture law", 2);
  expect_error("steps:\n  - track: {path: spiral}\n    law: dfl\n", "unknown path 'spiral'", 2);
  expect_error("steps:\n  - wait: 2\n    law: dfl\n", "does not apply", 3);
  expect_error("stepz:\n  - wait: 2\n", "unknown key 'stepz'", 1);
  expect_error("steps:\n  - wait: two\n", "must be a number", 2);
}

TEST(TaskFile, DuplicateKeysAreRefusedWithBothLines) {
  // In a step: yaml-cpp keeps both, n["law"] would take the first.
  expect_error(
      "steps:\n  - posture: [0, 0, 0]\n    law: polar\n    law: dfl_posture\n"
      "    duration_s: 3\n",
      "duplicate key 'law' (first at line 3, again at line 4)", 4);
  // In params: the reader's map would keep the last.
  expect_error(
      "steps:\n  - posture: [0, 0, 0]\n    law: polar\n    params:\n      k1: 1\n"
      "      k1: 2\n    duration_s: 3\n",
      "duplicate key 'k1' (first at line 5, again at line 6)", 6);
  // At the top.
  expect_error("steps:\n  - wait: 1\nsteps:\n  - wait: 2\n",
               "duplicate key 'steps' (first at line 1, again at line 3)", 3);
  // In flow style too.
  expect_error("steps:\n  - {wait: 1, wait: 2}\n", "duplicate key 'wait'", 2);
  // Non-scalar keys are not names.
  expect_error("steps:\n  - {[a]: 1}\n", "a key must be a plain name", 2);
}

TEST(TaskFile, HugeDurationsAreRefusedWithTheLine) {
  expect_error(
      "steps:\n  - posture: [0, 0, 0]\n    law: polar\n    until: {terminal_bounds: true}\n"
      "    timeout_s: 1e19\n",
      "expected at most 86400 s", 5);
  expect_error("steps:\n  - wait: 1e300\n", "expected at most 86400 s", 2);
  expect_error("steps:\n  - track: {path: eight}\n    law: dfl\n    duration_s: 90000\n",
               "duration_s = 90000", 4);
  EXPECT_NO_THROW((void)parse_task("steps:\n  - wait: 86400\n", "ok.yaml"));
}

// Found by fuzz_run_settings: `watchdog_periods=6.7e107` reached static_cast<int> (undefined
// behaviour; UBSan: "outside the range of representable values of type 'int'").
TEST(RunSettings, AnOutOfRangeWatchdogIsRefusedBeforeItsConversion) {
  for (const char* bad : {"watchdog_periods=6.66667e+107", "watchdog_periods=-1",
                          "watchdog_periods=0", "watchdog_periods=2.5", "watchdog_periods=nan"}) {
    try {
      (void)build_run_config("ideal", 1, {bad});
      FAIL() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("watchdog_periods"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("1..1000"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(build_run_config("ideal", 1, {"watchdog_periods=5"}).watchdog_periods, 5);
}

TEST(TaskFile, MissingFileIsAClearError) {
  EXPECT_THROW(load_task_file("/nonexistent/task.yaml"), TaskFileError);
}

}  // namespace
}  // namespace wmr::config
