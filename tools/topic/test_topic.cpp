// The pure parts of wmr-topic: topic arguments, grouping, the echo QoS choice, hz statistics.
#include <gtest/gtest.h>

#include "topic.hpp"

namespace wmr::topic {
namespace {

using K = bus::DiscoveredEndpoint::Kind;

bus::DiscoveredEndpoint writer(std::string topic, std::string type, std::string who,
                               std::string rel = "reliable", std::string dur = "volatile") {
  return {std::move(topic), std::move(type), K::kWriter,
          std::move(who),   std::move(rel),  std::move(dur)};
}

TEST(TopicArg, NamesTheBadPartAndListsTheTopics) {
  const auto a = parse_topic_arg("mario/encoders");
  EXPECT_EQ(a.robot, "mario");
  EXPECT_EQ(a.info->kind, bus::MessageKind::kEncoderSample);
  EXPECT_EQ(a.name(), "mario/encoders");
  const auto message = [](const char* text) {
    try {
      parse_topic_arg(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("mario/posee").find("unknown topic 'posee'"), std::string::npos);
  EXPECT_NE(message("mario/posee").find("wheel_cmd, encoders"), std::string::npos);
  EXPECT_NE(message("9lives/pose").find("robot name '9lives'"), std::string::npos);
  EXPECT_NE(message("pose").find("expected ROBOT/TOPIC"), std::string::npos);
}

TEST(Summarize, GroupsByTopicAndMarksForeignOnes) {
  std::vector<bus::DiscoveredEndpoint> es{
      writer("mario/pose", "wmr::msg::Pose", "wmr-odometry"),
      {"mario/pose", "wmr::msg::Pose", K::kReader, "wmr-controller", "reliable", "volatile"},
      writer("luigi/pose", "wmr::msg::Pose", "wmr-odometry"),
      writer("rt/chatter", "std_msgs::msg::dds_::String_", "talker"),
      writer("mario/clock", "wmr::msg::Pose", "impostor"),
  };
  const auto all = summarize(es, "");
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].name, "luigi/pose");
  EXPECT_EQ(all[1].name, "mario/clock");
  EXPECT_FALSE(all[1].known);  // the name of a wmr topic with another type
  EXPECT_EQ(all[2].name, "mario/pose");
  EXPECT_TRUE(all[2].known);
  EXPECT_EQ(all[2].writers.size(), 1u);
  EXPECT_EQ(all[2].readers.size(), 1u);
  EXPECT_FALSE(all[3].known);
  const auto mario = summarize(es, "mario");
  ASSERT_EQ(mario.size(), 2u);
  EXPECT_EQ(mario[1].name, "mario/pose");
}

TEST(EchoProfile, LatchedOnlyWhenEveryWriterIsReliableAndTransientLocal) {
  const auto& pose = *bus::find_topic("pose");
  const auto& encoders = *bus::find_topic("encoders");
  const auto tl = writer("mario/pose", "wmr::msg::Pose", "a", "reliable", "transient_local");
  const auto be = writer("mario/pose", "wmr::msg::Pose", "b", "best_effort", "volatile");
  const auto vol = writer("mario/pose", "wmr::msg::Pose", "c", "reliable", "volatile");
  EXPECT_EQ(echo_profile({tl}, pose), bus::qos::kMonitorLatched);
  EXPECT_EQ(echo_profile({tl, be}, pose), bus::qos::kMonitor);
  EXPECT_EQ(echo_profile({vol}, pose), bus::qos::kMonitor);
  EXPECT_EQ(echo_profile({}, pose), bus::qos::kMonitorLatched);  // `state` in the table
  EXPECT_EQ(echo_profile({}, encoders), bus::qos::kMonitor);
}

TEST(RateStats, WindowAndTotal) {
  RateStats s(2);
  EXPECT_EQ(s.window().rate_hz, 0);
  for (const double t : {0.0, 0.1, 0.2, 0.4, 0.6}) s.add(t);
  const auto w = s.window();  // the last two intervals: 0.2, 0.2
  EXPECT_EQ(w.samples, 5u);
  EXPECT_EQ(w.intervals, 2u);
  EXPECT_NEAR(w.rate_hz, 5.0, 1e-9);
  EXPECT_NEAR(w.std_dev_s, 0.0, 1e-6);
  const auto t = s.total();  // 0.1, 0.1, 0.2, 0.2
  EXPECT_EQ(t.intervals, 4u);
  EXPECT_NEAR(t.rate_hz, 1 / 0.15, 1e-9);
  EXPECT_NEAR(t.min_s, 0.1, 1e-12);
  EXPECT_NEAR(t.max_s, 0.2, 1e-12);
  EXPECT_NEAR(t.std_dev_s, 0.05, 1e-9);
  EXPECT_NE(format_report(w).find("average rate: 5.000"), std::string::npos);
}

}  // namespace
}  // namespace wmr::topic
