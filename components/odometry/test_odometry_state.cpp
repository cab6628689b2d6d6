// The state file a restarted odometry goes on from: it reads back bit for bit, and a damaged or
// crafted one is refused naming the file and the expected form.
#include <gtest/gtest.h>

#include <cmath>

#include "odometry_app.hpp"

namespace wmr::odometry_app {
namespace {

TEST(OdometryState, RoundTripsBitForBit) {
  OdometryState s;
  s.sample.seq = 4'000'000'000u;
  s.sample.stamp_s = 123.45000000000001;
  s.sample.ticks_right = 65535;
  s.sample.ticks_left = 7;
  s.pose = {0.1 + 0.2, -1.0 / 3.0, std::nextafter(3.0, 4.0)};
  const OdometryState back = parse_state(to_text(s), "f");
  EXPECT_EQ(back.sample.seq, s.sample.seq);
  EXPECT_EQ(back.sample.stamp_s, s.sample.stamp_s);
  EXPECT_EQ(back.sample.ticks_right, s.sample.ticks_right);
  EXPECT_EQ(back.sample.ticks_left, s.sample.ticks_left);
  EXPECT_EQ(back.pose.x, s.pose.x);
  EXPECT_EQ(back.pose.y, s.pose.y);
  EXPECT_EQ(back.pose.theta, s.pose.theta);
}

TEST(OdometryState, DamagedOrCraftedFilesAreRefusedByName) {
  for (const std::string bad :
       {"", "wmr-odometry-state/2 1 0 0 0 0 0 0", "wmr-odometry-state/1 1 0 65536 0 0 0 0",
        "wmr-odometry-state/1 1 0 0 0 nan 0 0", "wmr-odometry-state/1 1 0 0 0 0 0",
        "wmr-odometry-state/1 1 0 0 0 0 0 0 extra", "wmr-odometry-state/1 -1 0 0 0 0 0 0x"}) {
    try {
      (void)parse_state(bad, "--state-file /tmp/s");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--state-file /tmp/s: '"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("expected one line 'wmr-odometry-state/1 seq"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace wmr::odometry_app
