// Context::qos: the QoS profile of every topic in each mode, without DDS.
#include <gtest/gtest.h>

#include <stdexcept>

#include "wmr/bus/topics.hpp"
#include "wmr/component/component.hpp"

namespace wmr::component {
namespace {

namespace topics = bus::topics;

TEST(ContextQos, RealTimeUsesTheTopicTable) {
  Context ctx;
  ctx.options.mode = Mode::kRealtime;
  for (const auto& info : bus::kTopicTable) EXPECT_EQ(ctx.qos(info.suffix), info.profile);
  EXPECT_EQ(ctx.qos(topics::kRobotStatus), bus::qos::kState);
  EXPECT_EQ(ctx.link_qos(), bus::qos::kRadio);
}

TEST(ContextQos, LockstepIsKeepAllForPerPeriodTopicsOnly) {
  Context ctx;
  ctx.options.mode = Mode::kLockstep;
  for (const auto& s : {topics::kWheelCmd, topics::kEncoders, topics::kGroundTruth, topics::kPose,
                        topics::kReference, topics::kControlState, topics::kClock}) {
    EXPECT_EQ(ctx.qos(s), bus::qos::kLockstep) << s;
  }
  EXPECT_EQ(ctx.qos(topics::kTask), bus::qos::kCommand);
  EXPECT_EQ(ctx.qos(topics::kTaskStatus), bus::qos::kCommand);
  // Once a second and on link changes, not per period: keep last 1, a late joiner gets the newest.
  EXPECT_EQ(ctx.qos(topics::kRobotStatus), bus::qos::kState);
  EXPECT_EQ(ctx.link_qos(), bus::qos::kLockstep);
}

TEST(ContextQos, UnknownTopicIsRefused) {
  Context ctx;
  EXPECT_THROW((void)ctx.qos("odometry"), std::invalid_argument);
}

}  // namespace
}  // namespace wmr::component
