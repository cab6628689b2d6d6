// The fleet's pure parts: which robot a clock says was measured, and the name index.
#include <gtest/gtest.h>

#include "wmr/component/fleet.hpp"

namespace wmr::component {
namespace {

TEST(Fleet, TheClockSaysWhichRobotWasMeasured) {
  bus::Clock c;
  c.measured = true;
  EXPECT_TRUE(robot_measured(c, 0));
  EXPECT_TRUE(robot_measured(c, 7));
  // A robot alone: measured = false and no list: not measured.
  c.measured = false;
  EXPECT_FALSE(robot_measured(c, 0));
  // A fleet: the list names the robots whose report was lost, by index.
  c.unmeasured = {1, 4};
  EXPECT_TRUE(robot_measured(c, 0));
  EXPECT_FALSE(robot_measured(c, 1));
  EXPECT_TRUE(robot_measured(c, 2));
  EXPECT_FALSE(robot_measured(c, 4));
}

TEST(Fleet, TheIndexFindsEveryRobotAndNoOther) {
  const RobotIndex index({"alpha", "beta", "gamma"});
  EXPECT_EQ(index.size(), 3u);
  EXPECT_EQ(index.find("beta"), 1u);
  EXPECT_EQ(index.find("gamma"), 2u);
  EXPECT_FALSE(index.find("delta").has_value());
  EXPECT_FALSE(index.find("").has_value());
}

}  // namespace
}  // namespace wmr::component
