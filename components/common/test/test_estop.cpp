// The emergency stop's latch: the newest sample (by stamp) wins, whatever order they arrive in.
#include <gtest/gtest.h>

#include "wmr/component/estop.hpp"

namespace wmr::component {
namespace {

bus::EmergencyStop sample(bool engaged, std::int64_t stamp, const char* source = "estop@a",
                          const char* reason = "person in the arena") {
  bus::EmergencyStop m;
  m.robot = "mario";
  m.engaged = engaged;
  m.seq = static_cast<std::uint32_t>(stamp);
  m.stamp_ns = stamp;
  m.source = source;
  m.reason = reason;
  return m;
}

TEST(EstopLatch, RaisedThenReleased) {
  EstopLatch l;
  EXPECT_FALSE(l.engaged());
  EXPECT_EQ(l.status(), "");
  EXPECT_TRUE(l.update(sample(true, 10)));
  EXPECT_TRUE(l.engaged());
  EXPECT_EQ(l.status(), "emergency stop by estop@a: person in the arena");
  EXPECT_FALSE(l.update(sample(true, 20, "estop@b", "again"))) << "still engaged: no change";
  EXPECT_EQ(l.status(), "emergency stop by estop@b: again");
  EXPECT_TRUE(l.update(sample(false, 30)));
  EXPECT_FALSE(l.engaged());
  EXPECT_EQ(l.newest()->stamp_ns, 30);
}

TEST(EstopLatch, ALateJoinerGetsTheNewestWhateverTheOrder) {
  // The raiser's (10) and the releaser's (20) samples, both held by their writers.
  EstopLatch a;
  EXPECT_FALSE(a.update(sample(false, 20)));
  EXPECT_FALSE(a.update(sample(true, 10))) << "an older raise must not stop a released robot";
  EXPECT_FALSE(a.engaged());
  EstopLatch b;
  b.update(sample(true, 10));
  b.update(sample(false, 20));
  EXPECT_FALSE(b.engaged());
  // Raised again after the release (30), the release (20) arriving last.
  EstopLatch c;
  c.update(sample(true, 30));
  EXPECT_FALSE(c.update(sample(false, 20)));
  EXPECT_TRUE(c.engaged());
}

TEST(EstopLatch, ATieStops) {
  EstopLatch l;
  l.update(sample(false, 5));
  EXPECT_TRUE(l.update(sample(true, 5)));
  EXPECT_FALSE(l.update(sample(false, 5)));
  EXPECT_TRUE(l.engaged());
  EstopLatch n;
  n.update(sample(true, 1, "supervisor@h", ""));
  EXPECT_EQ(n.status(), "emergency stop by supervisor@h: (no reason given)");
}

}  // namespace
}  // namespace wmr::component
