// Fleet files: the shipped ones load, each robot gets its own task and start, and every malformed
// file is refused with file:line and the bad value.
#include <gtest/gtest.h>

#include <filesystem>

#include "wmr/config/fleet_file.hpp"

namespace wmr::config {
namespace {

const std::filesystem::path kDeploy = std::filesystem::path(WMR_SOURCE_DIR) / "deploy";

TEST(FleetFile, TheShippedMixedFleetLoads) {
  const Fleet f = load_fleet_file(kDeploy / "fleets" / "mixed.yaml");
  EXPECT_EQ(f.name, "mixed");
  ASSERT_EQ(f.robots.size(), 6u);
  EXPECT_EQ(f.robots[0].name, "park_dfl");
  EXPECT_EQ(f.robots[0].task_file.filename(), "parallel_parking_dfl.yaml");
  EXPECT_EQ(f.robots[0].plan.initial_pose.y, -1.0);
  EXPECT_EQ(f.robots[5].seed_offset, 5u);
  EXPECT_EQ(f.names().size(), 6u);
}

std::string error_of(const std::string& text) {
  try {
    (void)parse_fleet(text, "f.yaml", kDeploy / "fleets");
  } catch (const FleetFileError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(FleetFile, AnInitialPoseReplacesTheTasksOwn) {
  const Fleet f = parse_fleet(
      "fleet: g\nrobots:\n  - {name: a, task: ../tasks/forward_parking_polar.yaml,"
      " initial_pose: [1, 2, 0.5]}\n",
      "f.yaml", kDeploy / "fleets");
  EXPECT_EQ(f.robots[0].plan.initial_pose.x, 1.0);
  EXPECT_EQ(f.robots[0].plan.initial_pose.theta, 0.5);
}

TEST(FleetFile, MalformedFilesAreRefusedNamingTheValue) {
  const std::string task = "task: ../tasks/forward_parking_polar.yaml";
  EXPECT_NE(error_of("robots: [{name: a, " + task + "}]").find("'fleet'"), std::string::npos);
  EXPECT_NE(error_of("fleet: g\nrobots: []").find("non-empty list"), std::string::npos);
  EXPECT_NE(error_of("fleet: g/h\nrobots: [{name: a, " + task + "}]").find("'g/h'"),
            std::string::npos);
  EXPECT_NE(error_of("fleet: g\nrobots:\n  - {name: a, " + task + "}\n  - {name: a, " + task + "}")
                .find("f.yaml:4: robot 'a' twice (first at line 3)"),
            std::string::npos);
  EXPECT_NE(error_of("fleet: g\nrobots: [{name: a}]").find("needs a 'task'"), std::string::npos);
  EXPECT_NE(error_of("fleet: g\nrobots: [{name: a, task: nope.yaml}]").find("nope.yaml"),
            std::string::npos);
  EXPECT_NE(error_of("fleet: g\nrobots: [{name: a, " + task + ", seed: 3}]").find("'seed'"),
            std::string::npos);
  EXPECT_NE(error_of("fleet: g\nrobots: [{name: a, " + task + ", initial_pose: [1, .nan, 0]}]")
                .find("finite"),
            std::string::npos);
  EXPECT_NE(error_of("fleet: g\nrobots: [{name: " + std::string(33, 'x') + ", " + task + "}]")
                .find("1-32 characters"),
            std::string::npos);
  std::string many = "fleet: g\nrobots:\n";
  for (std::size_t i = 0; i <= kMaxFleetRobots; ++i) {
    many += "  - {name: r" + std::to_string(i) + ", " + task + "}\n";
  }
  EXPECT_NE(error_of(many).find("at most 1000"), std::string::npos);
}

}  // namespace
}  // namespace wmr::config
