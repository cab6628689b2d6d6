// Fast DDS ↔ Cyclone DDS interoperability: for every topic type, a writer of one vendor and a
// reader of the other on one domain, counted in samples (not matches: matching can look
// one-sided) and compared field by field.
#include <gtest/gtest.h>

#include <thread>

#include "test_support.hpp"

namespace wmr::bus::test {
namespace {

using namespace std::chrono_literals;

template <class T>
void cross(Participant& from, Participant& to, std::string_view profile, int count) {
  SCOPED_TRACE(std::string(T::kTypeName) + " " + std::string(from.backend()) + " -> " +
               std::string(to.backend()) + " on " + std::string(profile));
  const std::string topic = topic_name("interop", std::string(T::kTypeName.substr(10)));
  Reader<T> reader(to, topic, profile);
  Writer<T> writer(from, topic, profile);
  ASSERT_TRUE(writer.wait_for_match(1, 10s));
  ASSERT_TRUE(reader.wait_for_match(1, 10s));
  std::vector<T> got;
  if (profile == qos::kRadio) {
    // Best effort, keep last 1: write, then take, one at a time.
    for (int i = 0; i < count; ++i) {
      ASSERT_EQ(writer.write(make_sample<T>(i)), WriteResult::kOk);
      const auto one = take_n(reader, 1, 2s);
      ASSERT_EQ(one.size(), 1u) << "sample " << i << " did not arrive";
      got.push_back(one[0]);
    }
  } else {
    for (int i = 0; i < count; ++i) ASSERT_EQ(writer.write(make_sample<T>(i)), WriteResult::kOk);
    got = take_n(reader, static_cast<std::size_t>(count), 10s);
  }
  ASSERT_EQ(got.size(), static_cast<std::size_t>(count)) << "samples lost across vendors";
  for (int i = 0; i < count; ++i) {
    EXPECT_EQ(differences(make_sample<T>(i), got[static_cast<std::size_t>(i)]),
              std::vector<std::string>{})
        << "sample " << i;
  }
}

void every_type(Participant& from, Participant& to, std::string_view profile) {
  std::apply([&](auto... m) { (cross<decltype(m)>(from, to, profile, 5), ...); }, AllMessages{});
}

TEST(Interop, FastddsWriterToCycloneddsReaderEveryType) {
  auto fast = make_participant(options(kInteropFastToCyclone, "fastdds"));
  auto cyclone = make_participant(options(kInteropFastToCyclone, "cyclonedds"));
  every_type(*fast, *cyclone, qos::kCommand);
}

TEST(Interop, CycloneddsWriterToFastddsReaderEveryType) {
  auto fast = make_participant(options(kInteropCycloneToFast, "fastdds"));
  auto cyclone = make_participant(options(kInteropCycloneToFast, "cyclonedds"));
  every_type(*cyclone, *fast, qos::kCommand);
}

TEST(Interop, ParticipantNamesAreSeenAcrossVendors) {
  // The supervisor waits for every component of a deployment by these names.
  auto fo = options(kInteropParticipantNames, "fastdds");
  fo.name = "controller@desk";
  auto co = options(kInteropParticipantNames, "cyclonedds");
  co.name = "robot@robot_pc";
  auto fast = make_participant(fo);
  auto cyclone = make_participant(co);
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  std::vector<std::string> seen_by_fast;
  std::vector<std::string> seen_by_cyclone;
  while (std::chrono::steady_clock::now() < deadline) {
    seen_by_fast = fast->remote_participants();
    seen_by_cyclone = cyclone->remote_participants();
    if (!seen_by_fast.empty() && !seen_by_cyclone.empty()) break;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(seen_by_fast, std::vector<std::string>{"robot@robot_pc"});
  EXPECT_EQ(seen_by_cyclone, std::vector<std::string>{"controller@desk"});
  fast.reset();  // gone: no longer listed
  const auto gone_by = std::chrono::steady_clock::now() + 5s;
  while (!cyclone->remote_participants().empty() && std::chrono::steady_clock::now() < gone_by) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(cyclone->remote_participants(), std::vector<std::string>{});
}

TEST(Interop, DiscoveredEndpointsAcrossVendors) {
  // wmr topic list on either backend sees the writers and readers of the other.
  auto fo = options(kInteropDiscoveredEndpoints, "fastdds");
  fo.name = "fast";
  auto co = options(kInteropDiscoveredEndpoints, "cyclonedds");
  co.name = "cyclone";
  auto fast = make_participant(fo);
  auto cyclone = make_participant(co);
  Writer<Pose> fast_w(*fast, "x/pose", qos::kState);
  Reader<EncoderSample> cyclone_r(*cyclone, "x/encoders", qos::kRadio);
  using K = DiscoveredEndpoint::Kind;
  const std::vector<DiscoveredEndpoint> by_cyclone{
      {"x/pose", "wmr::msg::Pose", K::kWriter, "fast", "reliable", "transient_local"}};
  const std::vector<DiscoveredEndpoint> by_fast{
      {"x/encoders", "wmr::msg::EncoderSample", K::kReader, "cyclone", "best_effort", "volatile"}};
  EXPECT_TRUE(wait_until([&] { return cyclone->discovered_endpoints() == by_cyclone; }, 10s))
      << cyclone->discovered_endpoints().size() << " endpoints seen by cyclone";
  EXPECT_TRUE(wait_until([&] { return fast->discovered_endpoints() == by_fast; }, 10s))
      << fast->discovered_endpoints().size() << " endpoints seen by fast";
}

TEST(Interop, RadioProfileBothWays) {
  // Best effort with deadline and lifespan, keyed: the profile of wheel_cmd and encoders.
  auto fast = make_participant(options(kInteropRadio, "fastdds"));
  auto cyclone = make_participant(options(kInteropRadio, "cyclonedds"));
  cross<WheelCommand>(*fast, *cyclone, qos::kRadio, 20);
  cross<EncoderSample>(*cyclone, *fast, qos::kRadio, 20);
  cross<Pose>(*fast, *cyclone, qos::kState, 1);
  cross<Pose>(*cyclone, *fast, qos::kState, 1);
}

TEST(Interop, RobotStatusStateBothWaysAndToALateRecorder) {
  // robot_status's own profile, both ways; then a late `command` reader (the recorder's) of the
  // other vendor gets the newest status of a `state` writer.
  auto fast = make_participant(options(kInteropRobotStatus, "fastdds"));
  auto cyclone = make_participant(options(kInteropRobotStatus, "cyclonedds"));
  cross<RobotStatus>(*fast, *cyclone, qos::kState, 1);
  cross<RobotStatus>(*cyclone, *fast, qos::kState, 1);
  for (auto [from, to] :
       {std::pair{fast.get(), cyclone.get()}, std::pair{cyclone.get(), fast.get()}}) {
    SCOPED_TRACE(std::string(from->backend()) + " -> late " + std::string(to->backend()));
    const std::string topic =
        topic_name("late_" + std::string(from->backend()), topics::kRobotStatus);
    Writer<RobotStatus> writer(*from, topic, qos::kState);
    for (int i = 1; i <= 3; ++i)
      ASSERT_EQ(writer.write(make_sample<RobotStatus>(i)), WriteResult::kOk);
    Reader<RobotStatus> recorder(*to, topic, qos::kCommand);
    const auto got = take_n(recorder, 1, 10s);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(differences(make_sample<RobotStatus>(3), got[0]), std::vector<std::string>{});
  }
}

}  // namespace
}  // namespace wmr::bus::test
