// The bus test suite, run once per backend (CTest registers it twice with WMR_BACKEND set, as
// ROS 2's test_rmw_implementation does). Every test has its own domain (test_domains.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "test_support.hpp"

namespace wmr::bus::test {
namespace {

using namespace std::chrono_literals;

std::shared_ptr<Participant> participant(Domain d, const std::string& name = "p") {
  auto o = options(suite_domain(d));
  o.name = name;
  return make_participant(o);
}

// ---- every topic type, field by field ----

template <class T>
void round_trip(Participant& pub, Participant& sub, const std::string& suffix) {
  SCOPED_TRACE(std::string(T::kTypeName));
  const std::string topic = topic_name("suite", suffix);
  Reader<T> reader(sub, topic, qos::kCommand);
  Writer<T> writer(pub, topic, qos::kCommand);
  ASSERT_TRUE(writer.wait_for_match(1, 5s));
  constexpr int kCount = 3;
  for (int i = 0; i < kCount; ++i) ASSERT_EQ(writer.write(make_sample<T>(i)), WriteResult::kOk);
  const auto got = take_n(reader, kCount);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kCount));
  for (int i = 0; i < kCount; ++i) {
    EXPECT_EQ(differences(make_sample<T>(i), got[static_cast<std::size_t>(i)]),
              std::vector<std::string>{})
        << "sample " << i;
  }
}

TEST(BusSuite, EveryTopicTypeArrivesFieldByField) {
  auto pub = participant(kSuiteEveryType, "pub");
  auto sub = participant(kSuiteEveryType, "sub");
  round_trip<WheelCommand>(*pub, *sub, "wheel_cmd");
  round_trip<EncoderSample>(*pub, *sub, "encoders");
  round_trip<Pose>(*pub, *sub, "pose");
  round_trip<GroundTruth>(*pub, *sub, "ground_truth");
  round_trip<ReferenceSample>(*pub, *sub, "reference");
  round_trip<ControlState>(*pub, *sub, "control_state");
  round_trip<Task>(*pub, *sub, "task");
  round_trip<TaskStatus>(*pub, *sub, "task_status");
  round_trip<Clock>(*pub, *sub, "clock");
  round_trip<RobotStatus>(*pub, *sub, "robot_status");
  round_trip<EmergencyStop>(*pub, *sub, "emergency_stop");
}

TEST(BusSuite, KeyedInstancesAreKeptApart) {
  // command = keep last 64 per instance: two robots' poses on one topic both arrive.
  auto p = participant(kSuiteKeyedInstances);
  Reader<Pose> reader(*p, "fleet/pose", qos::kState);
  Writer<Pose> writer(*p, "fleet/pose", qos::kState);
  ASSERT_TRUE(writer.wait_for_match(1, 5s));
  Pose a = make_sample<Pose>(1);
  Pose b = make_sample<Pose>(2);
  b.robot = "luigi";
  ASSERT_EQ(writer.write(a), WriteResult::kOk);
  ASSERT_EQ(writer.write(b), WriteResult::kOk);
  auto got = take_n(reader, 2);
  ASSERT_EQ(got.size(), 2u);  // keep last 1 is per instance
  std::sort(got.begin(), got.end(),
            [](const Pose& x, const Pose& y) { return x.robot.view() < y.robot.view(); });
  EXPECT_EQ(got[0], b);
  EXPECT_EQ(got[1], a);
}

TEST(BusSuite, CallbackGetsEverySample) {
  auto pub = participant(kSuiteCallback, "pub");
  auto sub = participant(kSuiteCallback, "sub");
  Reader<ControlState> reader(*sub, "suite/control_state", qos::kTelemetry);
  std::mutex m;
  std::vector<std::uint32_t> seqs;
  reader.on_data([&](const ControlState& s, const SampleInfo& info) {
    EXPECT_GT(info.source_timestamp_ns, 0);
    const std::lock_guard lock(m);
    seqs.push_back(s.seq);
  });
  Writer<ControlState> writer(*pub, "suite/control_state", qos::kTelemetry);
  ASSERT_TRUE(writer.wait_for_match(1, 5s));
  constexpr std::uint32_t kCount = 100;
  ControlState s = make_sample<ControlState>(0);
  for (std::uint32_t i = 0; i < kCount; ++i) {
    s.seq = i;
    ASSERT_EQ(writer.write(s), WriteResult::kOk);
  }
  ASSERT_TRUE(wait_until([&] {
    const std::lock_guard lock(m);
    return seqs.size() >= kCount;
  }));
  reader.on_data({});
  const std::lock_guard lock(m);
  ASSERT_EQ(seqs.size(), kCount);
  for (std::uint32_t i = 0; i < kCount; ++i) EXPECT_EQ(seqs[i], i);  // reliable, in order
}

// ---- QoS semantics of the deploy/qos profiles ----

TEST(BusQos, RadioKeepsOnlyTheLatestCommand) {
  auto pub = participant(kSuiteKeepLast, "pub");
  auto sub = participant(kSuiteKeepLast, "sub");
  Reader<WheelCommand> reader(*sub, "suite/wheel_cmd", qos::kRadio);
  Writer<WheelCommand> writer(*pub, "suite/wheel_cmd", qos::kRadio);
  ASSERT_TRUE(writer.wait_for_match(1, 5s));
  ASSERT_TRUE(reader.wait_for_match(1, 5s));
  // A burst of ten, then one look at the reader's history. Only a look that finds the burst's
  // newest command judges (a loaded machine may not have delivered it yet: then the burst is
  // repeated, up to 20 times); it must find that command alone. Keep-all would show up to ten.
  WheelCommand c = make_sample<WheelCommand>(0);
  std::uint32_t seq = 0;
  for (int burst = 0; burst < 20; ++burst) {
    for (int i = 0; i < 10; ++i) {
      c.seq = ++seq;
      ASSERT_EQ(writer.write(c), WriteResult::kOk);
    }
    ASSERT_TRUE(reader.wait(1s)) << "nothing delivered";
    std::this_thread::sleep_for(10ms);  // within the 100 ms lifespan
    const auto got = take_all(reader);
    ASSERT_LE(got.size(), 1u) << "keep last 1 must hold only the newest command";
    if (!got.empty() && got[0].seq == seq) return;
  }
  FAIL() << "the newest command of a burst was never the one held, in 20 bursts";
}

TEST(BusQos, WaitForAcksReturnsOnceTheReaderHasEverySample) {
  auto pub = participant(kSuiteAcks, "pub");
  auto sub = participant(kSuiteAcks, "sub");
  Reader<Task> reader(*sub, "suite/task", qos::kCommand);
  Writer<Task> writer(*pub, "suite/task", qos::kCommand);
  ASSERT_TRUE(writer.wait_for_match(1, 5s));
  ASSERT_TRUE(reader.wait_for_match(1, 5s));
  constexpr int kCount = 20;
  for (int i = 0; i < kCount; ++i) ASSERT_EQ(writer.write(make_sample<Task>(i)), WriteResult::kOk);
  ASSERT_TRUE(writer.wait_for_acks(5s));
  // Acknowledged: every sample is in the reader's history already, with no waiting.
  EXPECT_EQ(take_all(reader).size(), static_cast<std::size_t>(kCount));
}

TEST(BusQos, StateLateJoinerGetsTheLastValue) {
  auto pub = participant(kSuiteLateJoiner, "pub");
  Writer<Pose> writer(*pub, "suite/pose", qos::kState);
  for (int i = 1; i <= 5; ++i) ASSERT_EQ(writer.write(make_sample<Pose>(i)), WriteResult::kOk);
  auto sub = participant(kSuiteLateJoiner, "late");
  Reader<Pose> reader(*sub, "suite/pose", qos::kState);
  const auto got = take_n(reader, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], make_sample<Pose>(5));
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(take_all(reader).empty()) << "keep last 1: only the last value is replayed";
}

TEST(BusQos, RobotStatusLateJoinersGetTheNewestStatus) {
  // robot_status: `state` writers (the robot). A late tool (`state`) and a late recorder
  // (`command`, keep last 64: components/recorder) both get the newest status, then the next.
  auto pub = participant(kSuiteRobotStatus, "robot");
  const std::string topic = topic_name("suite", topics::kRobotStatus);
  Writer<RobotStatus> writer(*pub, topic, qos::kState);
  for (int i = 1; i <= 3; ++i)
    ASSERT_EQ(writer.write(make_sample<RobotStatus>(i)), WriteResult::kOk);
  auto sub = participant(kSuiteRobotStatus, "late");
  Reader<RobotStatus> tool(*sub, topic, qos::kState);
  Reader<RobotStatus> recorder(*sub, topic, qos::kCommand);
  for (auto* r : {&tool, &recorder}) {
    const auto got = take_n(*r, 1);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(differences(make_sample<RobotStatus>(3), got[0]), std::vector<std::string>{});
  }
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(take_all(tool).empty()) << "keep last 1: only the newest status is replayed";
  EXPECT_TRUE(take_all(recorder).empty()) << "the writer keeps only the newest status";
  EXPECT_EQ(tool.status().incompatible_qos + recorder.status().incompatible_qos, 0u);
  ASSERT_EQ(writer.write(make_sample<RobotStatus>(4)), WriteResult::kOk);
  for (auto* r : {&tool, &recorder}) {
    const auto got = take_n(*r, 1);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].seq, make_sample<RobotStatus>(4).seq);
  }
}

TEST(BusQos, RadioMissedDeadlineRaisesTheEvent) {
  auto pub = participant(kSuiteDeadline, "pub");
  auto sub = participant(kSuiteDeadline, "sub");
  Reader<WheelCommand> reader(*sub, "suite/wheel_cmd", qos::kRadio);
  std::atomic<int> reader_events{0};
  reader.on_event([&](const Event& e) {
    if (e.kind == EventKind::kDeadlineMissed) ++reader_events;
  });
  Writer<WheelCommand> writer(*pub, "suite/wheel_cmd", qos::kRadio);
  ASSERT_TRUE(writer.wait_for_match(1, 5s));
  ASSERT_TRUE(reader.wait_for_match(1, 5s));
  // 20 Hz for 0.5 s: within the 75 ms deadline, no event expected for the reader.
  WheelCommand c = make_sample<WheelCommand>(0);
  for (std::uint32_t i = 0; i < 10; ++i) {
    c.seq = i;
    ASSERT_EQ(writer.write(c), WriteResult::kOk);
    std::this_thread::sleep_for(50ms);
  }
  const int during = reader_events.load();
  // Then silence: the deadline must be missed on both sides.
  ASSERT_TRUE(wait_until([&] { return reader_events.load() > during; }, 2s))
      << "no requested-deadline-missed event after the writer stopped";
  EXPECT_TRUE(wait_until([&] { return writer.status().deadline_missed > 0; }, 2s));
  EXPECT_GT(reader.status().deadline_missed, 0u);
  EXPECT_LE(during, 2) << "deadline missed while commands came at 20 Hz";
}

TEST(BusQos, RadioLifespanExpiresAnOldCommand) {
  auto pub = participant(kSuiteLifespan, "pub");
  auto sub = participant(kSuiteLifespan, "sub");
  Reader<WheelCommand> reader(*sub, "suite/wheel_cmd", qos::kRadio);
  Writer<WheelCommand> writer(*pub, "suite/wheel_cmd", qos::kRadio);
  ASSERT_TRUE(writer.wait_for_match(1, 5s));
  ASSERT_TRUE(reader.wait_for_match(1, 5s));
  // Fresh: taken at once, it is there.
  ASSERT_EQ(writer.write(make_sample<WheelCommand>(1)), WriteResult::kOk);
  ASSERT_TRUE(reader.wait(1s));
  const auto fresh = take_all(reader);
  ASSERT_EQ(fresh.size(), 1u);
  // Old: left for 3 × the 100 ms lifespan, it has expired.
  ASSERT_EQ(writer.write(make_sample<WheelCommand>(2)), WriteResult::kOk);
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(take_all(reader).empty()) << "a command older than its lifespan was delivered";
}

TEST(BusQos, IncompatibleQosIsReportedAndNothingFlows) {
  auto pub = participant(kSuiteIncompatibleQos, "pub");
  auto sub = participant(kSuiteIncompatibleQos, "sub");
  // A best-effort volatile writer cannot serve a reliable transient-local reader.
  Reader<Pose> reader(*sub, "suite/pose", qos::kState);
  Writer<Pose> writer(*pub, "suite/pose", qos::kRadio);
  ASSERT_TRUE(wait_until([&] {
    return reader.status().incompatible_qos > 0 || writer.status().incompatible_qos > 0;
  })) << "no incompatible-QoS event on either side";
  EXPECT_EQ(writer.matched(), 0);
  EXPECT_EQ(writer.write(make_sample<Pose>(1)), WriteResult::kOk);
  EXPECT_FALSE(reader.wait(300ms));
  EXPECT_FALSE(reader.take().has_value());
}

TEST(BusEvents, MatchedAndLivelinessAreReported) {
  auto pub = participant(kSuiteEvents, "pub");
  auto sub = participant(kSuiteEvents, "sub");
  Reader<Pose> reader(*sub, "suite/pose", qos::kState);
  std::mutex m;
  std::vector<Event> events;
  reader.on_event([&](const Event& e) {
    const std::lock_guard lock(m);
    events.push_back(e);
  });
  {
    Writer<Pose> writer(*pub, "suite/pose", qos::kState);
    ASSERT_TRUE(reader.wait_for_match(1, 5s));
    ASSERT_TRUE(writer.wait_for_match(1, 5s));
    ASSERT_EQ(writer.write(make_sample<Pose>(1)), WriteResult::kOk);
    ASSERT_EQ(take_n(reader, 1).size(), 1u);
    EXPECT_TRUE(wait_until([&] { return reader.status().alive_writers == 1; }));
  }
  EXPECT_TRUE(wait_until([&] { return reader.matched() == 0; }))
      << "the reader still counts a deleted writer";
  const std::lock_guard lock(m);
  const auto has = [&](EventKind k, std::int32_t current) {
    return std::any_of(events.begin(), events.end(),
                       [&](const Event& e) { return e.kind == k && e.current == current; });
  };
  EXPECT_TRUE(has(EventKind::kMatched, 1));
  EXPECT_TRUE(has(EventKind::kMatched, 0));
  EXPECT_TRUE(has(EventKind::kLivelinessChanged, 1));
}

// ---- flow control (the radio budget) ----

TEST(BusQos, FlowLimitedWriterIsLimitedOrRefused) {
  auto pub = participant(kSuiteFlow, "pub");
  if (pub->backend() == "fastdds") {
    // Measured in bytes on the wire by bus.fastdds_backend.FastddsFlow.*: in one process Fast DDS
    // delivers intra-process, which bypasses flow controllers, so it cannot be seen from here.
    Writer<WheelCommand> writer(*pub, "suite/wheel_cmd", qos::kRadioFlow);
    EXPECT_EQ(writer.write(make_sample<WheelCommand>(1)), WriteResult::kOk);
    return;
  }
  // No flow controller in Cyclone 0.10: a writer asking for one is refused, not left unlimited.
  try {
    Writer<WheelCommand> writer(*pub, "suite/wheel_cmd", qos::kRadioFlow);
    FAIL() << "a radio_flow writer was created without a flow controller";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("flow controller"), std::string::npos) << e.what();
  }
  Reader<WheelCommand> reader(*pub, "suite/wheel_cmd", qos::kRadioFlow);  // readers are fine
}

// ---- bad input: each a clear error ----

TEST(BusErrors, UnknownQosProfileListsTheKnownOnes) {
  auto p = participant(kSuiteUnknownProfile);
  try {
    Writer<WheelCommand> w(*p, "suite/wheel_cmd", "radoi");
    FAIL() << "no error for an unknown profile";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("radoi"), std::string::npos) << what;
    for (const auto* name : {"radio", "state", "command", "telemetry"}) {
      EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
  EXPECT_THROW(Reader<Pose>(*p, "suite/pose", ""), std::invalid_argument);
}

TEST(BusErrors, TopicUsedWithAnotherTypeInOneParticipant) {
  auto p = participant(kSuiteTopicTypeClash);
  Writer<WheelCommand> w(*p, "suite/x", qos::kRadio);
  try {
    Reader<Pose> r(*p, "suite/x", qos::kState);
    FAIL() << "no error for a topic reused with another type";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("wmr::msg::WheelCommand"), std::string::npos) << what;
    EXPECT_NE(what.find("wmr::msg::Pose"), std::string::npos) << what;
  }
}

TEST(BusErrors, UnmatchedTypesAcrossParticipantsAreReported) {
  // DDS itself never matches them and says nothing; the bus reports the type clash on both sides.
  auto pub = participant(kSuiteTypeMismatch, "pub");
  auto sub = participant(kSuiteTypeMismatch, "sub");
  Writer<WheelCommand> w(*pub, "suite/y", qos::kState);
  Reader<Pose> r(*sub, "suite/y", qos::kState);
  std::mutex m;
  std::string detail;
  r.on_event([&](const Event& e) {
    if (e.kind != EventKind::kTypeMismatch) return;
    const std::lock_guard lock(m);
    detail = e.detail;
  });
  ASSERT_TRUE(wait_until([&] {
    return w.status().type_mismatches > 0 && r.status().type_mismatches > 0;
  })) << "writer "
      << w.status().type_mismatches << ", reader " << r.status().type_mismatches;
  for (int i = 0; i < 5; ++i) {
    w.write(make_sample<WheelCommand>(i));
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(w.matched(), 0);
  EXPECT_EQ(r.matched(), 0);
  EXPECT_FALSE(r.take().has_value());
  const std::lock_guard lock(m);
  if (!detail.empty()) {  // the event may have fired before the handler was set
    EXPECT_NE(detail.find("wmr::msg::WheelCommand"), std::string::npos) << detail;
    EXPECT_NE(detail.find("wmr::msg::Pose"), std::string::npos) << detail;
  }
}

// ---- discovery: what `wmr topic list` shows ----

TEST(BusDiscovery, DiscoveredEndpointsListTheOtherParticipantsWritersAndReaders) {
  auto pub = participant(kSuiteDiscoveredEndpoints, "pub");
  auto sub = participant(kSuiteDiscoveredEndpoints, "sub");
  auto watcher = participant(kSuiteDiscoveredEndpoints, "watcher");
  std::optional<Writer<Pose>> pose_w;
  pose_w.emplace(*pub, "suite/pose", qos::kState);
  Writer<EncoderSample> enc_w(*pub, "suite/encoders", qos::kRadio);
  Reader<Pose> pose_r(*sub, "suite/pose", qos::kTelemetry);
  using K = DiscoveredEndpoint::Kind;
  const std::vector<DiscoveredEndpoint> expected{
      {"suite/encoders", "wmr::msg::EncoderSample", K::kWriter, "pub", "best_effort", "volatile"},
      {"suite/pose", "wmr::msg::Pose", K::kWriter, "pub", "reliable", "transient_local"},
      {"suite/pose", "wmr::msg::Pose", K::kReader, "sub", "reliable", "volatile"},
  };
  std::vector<DiscoveredEndpoint> seen;
  if (!wait_until([&] { return (seen = watcher->discovered_endpoints()) == expected; }, 10s)) {
    std::string text;
    for (const auto& e : seen) {
      text += e.topic + " " + e.type + " " + std::string(to_string(e.kind)) + " " + e.participant +
              " " + e.reliability + " " + e.durability + "\n";
    }
    ADD_FAILURE() << "the watcher sees:\n" << text;
  }
  // A participant's own endpoints are not listed; the others' are.
  std::vector<DiscoveredEndpoint> by_sub;
  EXPECT_TRUE(wait_until([&] { return (by_sub = sub->discovered_endpoints()).size() == 2; }, 10s));
  for (const auto& e : by_sub) EXPECT_EQ(e.participant, "pub") << e.topic;
  // A writer that goes away is no longer listed.
  pose_w.reset();
  EXPECT_TRUE(wait_until(
      [&] {
        const auto now = watcher->discovered_endpoints();
        return now.size() == 2 &&
               std::none_of(now.begin(), now.end(), [](const DiscoveredEndpoint& e) {
                 return e.kind == K::kWriter && e.topic == "suite/pose";
               });
      },
      10s));
}

TEST(BusErrors, MalformedDdsProfileFileIsAClearError) {
  const TempFile bad("bad_dds.xml", "<dds>\n<profiles>\n</dds>\n");
  auto o = options(suite_domain(kSuiteMalformedQos));
  o.dds_profile_file = bad.path();
  try {
    make_participant(o);
    FAIL() << "no error for a malformed DDS profile file";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bad.path()), std::string::npos) << what;
    EXPECT_NE(what.find("malformed XML at line"), std::string::npos) << what;
  }
}

TEST(BusErrors, MalformedQosFileNamesFileAndLine) {
  const bool fast = backend_under_test() == "fastdds";
  const TempFile bad(fast ? "bad_qos.xml" : "bad_qos.yaml",
                     fast ? "<dds>\n<profiles>\n<data_writer profile_name=\"radio\">\n</dds>\n"
                          : "version: 1\nprofiles:\n  radio: {reliability: [\n");
  auto o = options(suite_domain(kSuiteMalformedQos));
  o.qos_file = bad.path();
  try {
    make_participant(o);
    FAIL() << "no error for a malformed QoS file";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bad.path()), std::string::npos) << what;
    EXPECT_NE(what.find("malformed"), std::string::npos) << what;
  }
}

TEST(BusErrors, UnknownQosKeyIsRefused) {
  if (backend_under_test() != "cyclonedds") GTEST_SKIP() << "YAML file of the cyclonedds backend";
  const TempFile bad("typo_qos.yaml",
                     "version: 1\nprofiles:\n  radio:\n    reliability: best_effort\n"
                     "    dedline_ms: 75\n");
  auto o = options(suite_domain(kSuiteMalformedQos));
  o.qos_file = bad.path();
  try {
    make_participant(o);
    FAIL() << "no error for an unknown key";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dedline_ms"), std::string::npos) << what;
    EXPECT_NE(what.find(":5:"), std::string::npos) << what;
  }
}

TEST(BusErrors, MissingProfileFilesAreNamed) {
  auto o = options(suite_domain(kSuiteMissingFile));
  o.dds_profile_file = "/nonexistent/dds.xml";
  try {
    make_participant(o);
    FAIL() << "no error for a missing DDS profile file";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dds.xml"), std::string::npos) << e.what();
  }
  o = options(suite_domain(kSuiteMissingFile));
  o.qos_file = "/nonexistent/qos";
  EXPECT_THROW(make_participant(o), std::invalid_argument);
  o = options(suite_domain(kSuiteMissingFile));
  o.domain_id = 233;
  EXPECT_THROW(make_participant(o), std::invalid_argument);
}

TEST(BusErrors, NonLoopbackProfileIsRefused) {
  // Never created: the guard refuses it before any socket is opened.
  const bool fast = backend_under_test() == "fastdds";
  const TempFile lan(
      fast ? "lan_fastdds.xml" : "lan_cyclonedds.xml",
      fast ? "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
             "<participant profile_name=\"lan\" is_default_profile=\"false\"><rtps/></participant>"
             "</profiles></dds>"
           : "<CycloneDDS><Domain Id=\"any\"><General><AllowMulticast>true</AllowMulticast>"
             "</General></Domain></CycloneDDS>");
  auto o = options(suite_domain(kSuiteNonLoopback));
  o.dds_profile_file = lan.path();
  if (fast) o.participant_profile = "lan";
  try {
    make_participant(o);
    FAIL() << "a non-loopback profile was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("breaks the address guard"), std::string::npos) << what;
    EXPECT_NE(what.find("Allowed: loopback only"), std::string::npos) << what;
    EXPECT_NE(what.find(fast ? "useBuiltinTransports" : "AllowMulticast"), std::string::npos)
        << what;
  }
}

TEST(BusErrors, AllowListRefusesForeignInterfaceWildcardAndMulticast) {
  // A multi-host deployment allows its hosts' addresses; still never an interface this machine
  // does not have, a wildcard, or multicast. Refused before any socket is opened.
  const bool fast = backend_under_test() == "fastdds";
  // Fast DDS keeps profiles by name for the whole process: one name per case.
  int n = 0;
  const auto fast_xml = [&n](const std::string& bind, const std::string& peer,
                             const std::string& extra) {
    const std::string name = "allow_case_" + std::to_string(n++);
    return "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
           "<transport_descriptors><transport_descriptor><transport_id>u</transport_id>"
           "<type>UDPv4</type><interfaceWhiteList><address>" +
           bind +
           "</address></interfaceWhiteList></transport_descriptor></transport_descriptors>"
           "<participant profile_name=\"" +
           name +
           "\"><rtps><useBuiltinTransports>false"
           "</useBuiltinTransports><userTransports><transport_id>u</transport_id></userTransports>"
           "<builtin><metatrafficUnicastLocatorList><locator><udpv4><address>" +
           bind + "</address></udpv4></locator></metatrafficUnicastLocatorList>" + extra +
           "<initialPeersList><locator><udpv4><address>" + peer +
           "</address></udpv4></locator></initialPeersList></builtin></rtps></participant>"
           "</profiles></dds>";
  };
  const auto cyclone_xml = [](const std::string& bind, const std::string& peer,
                              const std::string& multicast) {
    return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"" +
           bind + "\"/></Interfaces><AllowMulticast>" + multicast +
           "</AllowMulticast></General><Discovery><Peers><Peer address=\"" + peer +
           "\"/></Peers></Discovery></Domain></CycloneDDS>";
  };
  struct Case {
    std::string xml;
    std::string expected;
  };
  const std::string mcast =
      "<metatrafficMulticastLocatorList><locator><udpv4><address>239.255.0.1</address></udpv4>"
      "</locator></metatrafficMulticastLocatorList>";
  const std::vector<Case> cases =
      fast ? std::vector<Case>{{fast_xml("10.99.0.1", "127.0.0.1", ""),
                                "'10.99.0.1' is not an address of this machine"},
                               {fast_xml("127.0.0.1", "0.0.0.0", ""), "wildcard"},
                               {fast_xml("127.0.0.1", "127.0.0.1", mcast), "multicast"},
                               {fast_xml("127.0.0.1", "10.99.0.7", ""),
                                "'10.99.0.7' is not allowed"}}
           : std::vector<Case>{
                 {cyclone_xml("10.99.0.1", "127.0.0.1", "false"),
                  "'10.99.0.1' is not an address of this machine"},
                 {cyclone_xml("127.0.0.1", "0.0.0.0", "false"), "wildcard"},
                 {cyclone_xml("127.0.0.1", "127.0.0.1", "true"), "AllowMulticast"},
                 {cyclone_xml("127.0.0.1", "10.99.0.7", "false"), "'10.99.0.7' is not allowed"}};
  int i = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.expected);
    const TempFile file("allow_" + std::to_string(i++) + (fast ? "_fastdds.xml" : "_cyclone.xml"),
                        c.xml);
    auto o = options(suite_domain(kSuiteNonLoopback));
    o.dds_profile_file = file.path();
    if (fast) o.participant_profile = "allow_case_" + std::to_string(i - 1);
    o.allowed_addresses = {"10.99.0.1", "10.99.0.2"};
    try {
      make_participant(o);
      ADD_FAILURE() << "accepted: " << c.xml;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.expected), std::string::npos) << what;
      EXPECT_NE(what.find("Allowed: loopback, 10.99.0.1, 10.99.0.2"), std::string::npos) << what;
    }
  }
  auto o = options(suite_domain(kSuiteNonLoopback));
  o.allowed_addresses = {"not-an-address"};
  EXPECT_THROW(make_participant(o), std::invalid_argument);
}

TEST(BusErrors, ParticipantProfileMustExist) {
  auto o = options(suite_domain(kSuiteParticipantProfile));
  o.participant_profile = "no_such_profile";
  try {
    make_participant(o);
    FAIL() << "no error for an unknown participant profile";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no_such_profile"), std::string::npos) << what;
    if (backend_under_test() == "fastdds") {
      EXPECT_NE(what.find("lo_udp"), std::string::npos) << what;  // lists the known ones
    }
  }
}

TEST(BusErrors, OversizedSequenceIsNotSent) {
  auto p = participant(kSuiteOversized);
  Writer<Task> w(*p, "suite/task", qos::kCommand);
  Task t = make_sample<Task>(1);
  t.params.resize(kTaskParamsMax + 1);
  EXPECT_EQ(w.write(t), WriteResult::kInvalid);
  t = make_sample<Task>(1);
  t.trajectory.waypoints.resize(kWaypointsMax + 1);
  EXPECT_EQ(w.write(t), WriteResult::kInvalid);
  t.trajectory.waypoints.resize(kWaypointsMax);
  EXPECT_EQ(w.write(t), WriteResult::kOk);
}

// ---- within a process (ParticipantOptions::intra_process) ----

std::shared_ptr<Participant> intra_participant(Domain d, const std::string& name) {
  auto o = options(suite_domain(d));
  o.name = name;
  o.intra_process = true;
  return make_participant(o);
}

TEST(BusIntraProcess, DeliversOnceWithoutDdsAndCountsLocalMatches) {
  auto p = intra_participant(kSuiteIntraLocal, "composed");
  Reader<Pose> reader(*p, "suite/pose", qos::kState);
  Writer<Pose> writer(*p, "suite/pose", qos::kState);
  // Matched at once, in this thread: no discovery between endpoints of one process.
  EXPECT_EQ(writer.matched(), 1);
  EXPECT_EQ(reader.matched(), 1);
  const Pose sent = make_sample<Pose>(7);
  ASSERT_EQ(writer.write(sent), WriteResult::kOk);
  Pose got{};
  SampleInfo info;
  ASSERT_TRUE(reader.take(got, &info)) << "delivered within write(), before it returned";
  EXPECT_EQ(differences(sent, got), std::vector<std::string>{});
  EXPECT_GT(info.source_timestamp_ns, 0);
  // The DDS copy of a local sample is never delivered a second time, and the process's own DDS
  // endpoints, matched by now, are not counted.
  EXPECT_EQ(take_n(reader, 1, 300ms).size(), 0u);
  EXPECT_EQ(writer.matched(), 1);
  EXPECT_EQ(reader.matched(), 1);
  // Three local readers are three matches (the robot waits for its clock's readers by count).
  Reader<Pose> second(*p, "suite/pose", qos::kState);
  Reader<Pose> third(*p, "suite/pose", qos::kState);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(writer.matched(), 3);
}

TEST(BusIntraProcess, OtherParticipantsReadAndWriteThroughDds) {
  auto composed = intra_participant(kSuiteIntraRemote, "composed");
  auto other = participant(kSuiteIntraRemote, "other");
  Writer<Pose> local_writer(*composed, "suite/pose", qos::kCommand);
  Reader<Pose> local_reader(*composed, "suite/pose", qos::kCommand);
  Reader<Pose> remote_reader(*other, "suite/pose", qos::kCommand);
  Writer<Pose> remote_writer(*other, "suite/pose", qos::kCommand);
  // Local 1 + remote 1 each way; the composed process's own DDS endpoints are not counted.
  ASSERT_TRUE(local_writer.wait_for_match(2, 5s)) << local_writer.matched();
  ASSERT_TRUE(local_reader.wait_for_match(2, 5s)) << local_reader.matched();
  ASSERT_TRUE(remote_reader.wait_for_match(1, 5s));
  ASSERT_TRUE(remote_writer.wait_for_match(1, 5s));
  ASSERT_EQ(local_writer.write(make_sample<Pose>(1)), WriteResult::kOk);
  ASSERT_EQ(remote_writer.write(make_sample<Pose>(2)), WriteResult::kOk);
  const auto remote_got = take_n(remote_reader, 2, 2s);
  const auto local_got = take_n(local_reader, 3, 1s);  // 2 expected: a third is a duplicate
  ASSERT_EQ(remote_got.size(), 2u);
  ASSERT_EQ(local_got.size(), 2u);
  std::vector<std::uint32_t> seqs{local_got[0].seq, local_got[1].seq};
  std::sort(seqs.begin(), seqs.end());
  EXPECT_EQ(seqs, (std::vector<std::uint32_t>{make_sample<Pose>(1).seq, make_sample<Pose>(2).seq}));
}

TEST(BusIntraProcess, KeptSamplesReachAReaderOfAnotherProcessThatComesLate) {
  // lockstep = keep all, transient local: written while no other participant reads them, they
  // are kept, and sent, in order, once one matches, without another write (as DDS sends its
  // history to a late reader).
  auto composed = intra_participant(kSuiteIntraLate, "composed");
  Writer<Pose> writer(*composed, "suite/pose", qos::kLockstep);
  for (int i = 1; i <= 3; ++i) ASSERT_EQ(writer.write(make_sample<Pose>(i)), WriteResult::kOk);
  auto other = participant(kSuiteIntraLate, "other");
  Reader<Pose> late(*other, "suite/pose", qos::kLockstep);
  const auto got = take_n(late, 3, 5s);
  ASSERT_EQ(got.size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(got[static_cast<std::size_t>(i)].seq, make_sample<Pose>(i + 1).seq);
  // Sent once: the next sample comes alone.
  ASSERT_EQ(writer.write(make_sample<Pose>(4)), WriteResult::kOk);
  const auto next = take_n(late, 2, 1s);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].seq, make_sample<Pose>(4).seq);

  // state = keep last 1, transient local: kept too (no DDS write while nobody else reads), and
  // a reader of another process that comes late gets the newest of each instance, and only that.
  Writer<Pose> latched(*composed, "suite/pose_state", qos::kState);
  Pose a = make_sample<Pose>(1);
  a.robot = "alpha";
  Pose b = make_sample<Pose>(2);
  b.robot = "beta";
  Pose a2 = make_sample<Pose>(3);
  a2.robot = "alpha";
  for (const Pose& m : {a, b, a2}) ASSERT_EQ(latched.write(m), WriteResult::kOk);
  Reader<Pose> late_state(*other, "suite/pose_state", qos::kState);
  const auto newest = take_n(late_state, 3, 2s);
  ASSERT_EQ(newest.size(), 2u);
  // Across instances DDS keeps no order (Fast DDS takes instance by instance).
  std::set<std::uint32_t> seqs{newest[0].seq, newest[1].seq};
  EXPECT_EQ(seqs, (std::set<std::uint32_t>{b.seq, a2.seq}));
}

TEST(BusIntraProcess, FollowsTheProfilesHistoryDurabilityAndReliability) {
  auto p = intra_participant(kSuiteIntraQos, "composed");
  // state = keep last 1 per instance, transient local: a late reader gets the newest of each
  // robot, and only that.
  Writer<Pose> writer(*p, "suite/pose", qos::kState);
  Pose a = make_sample<Pose>(1);
  a.robot = "alpha";
  Pose b = make_sample<Pose>(2);
  b.robot = "beta";
  Pose a2 = make_sample<Pose>(3);
  a2.robot = "alpha";
  for (const Pose& m : {a, b, a2}) ASSERT_EQ(writer.write(m), WriteResult::kOk);
  Reader<Pose> late(*p, "suite/pose", qos::kState);
  const auto got = take_all(late);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].seq, b.seq);
  EXPECT_EQ(got[1].seq, a2.seq);
  // A volatile reader gets no history; a reliable reader nothing of a best-effort writer (DDS's
  // request/offer rule); the best-effort `monitor` reader everything.
  Reader<Pose> volatile_reader(*p, "suite/pose", qos::kTelemetry);
  EXPECT_TRUE(take_all(volatile_reader).empty());
  Writer<WheelCommand> radio(*p, "suite/wheel_cmd", qos::kRadio);
  Reader<WheelCommand> reliable(*p, "suite/wheel_cmd", qos::kCommand);
  Reader<WheelCommand> monitor(*p, "suite/wheel_cmd", qos::kMonitor);
  EXPECT_EQ(radio.matched(), 1) << "the monitor only";
  ASSERT_EQ(radio.write(make_sample<WheelCommand>(1)), WriteResult::kOk);
  EXPECT_TRUE(take_all(reliable).empty());
  EXPECT_EQ(take_all(monitor).size(), 1u);
  // An over-long sequence is refused before anyone gets it.
  Writer<Task> tasks(*p, "suite/task", qos::kCommand);
  Reader<Task> task_reader(*p, "suite/task", qos::kCommand);
  Task t = make_sample<Task>(1);
  t.params.resize(Task::kParamsMax + 1);
  EXPECT_EQ(tasks.write(t), WriteResult::kInvalid);
  EXPECT_TRUE(take_all(task_reader).empty());
}

// ---- lifetimes ----

TEST(BusLifetime, WaitTimesOut) {
  auto p = participant(kSuiteWaitTimeout);
  Reader<Clock> r(*p, "suite/clock", qos::kCommand);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(r.wait(100ms));
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, 90ms);
  EXPECT_LT(waited, 1s);
}

TEST(BusLifetime, EndpointsKeepTheirParticipantAlive) {
  auto p = participant(kSuiteLifetime);
  EXPECT_EQ(p->backend(), backend_under_test());
  EXPECT_EQ(p->domain_id(), suite_domain(kSuiteLifetime));
  auto w = std::make_unique<Writer<Clock>>(*p, "suite/clock", qos::kCommand);
  auto r = std::make_unique<Reader<Clock>>(*p, "suite/clock", qos::kCommand);
  p.reset();  // the endpoints still hold it
  ASSERT_TRUE(w->wait_for_match(1, 5s));
  ASSERT_EQ(w->write(make_sample<Clock>(1)), WriteResult::kOk);
  EXPECT_EQ(take_n(*r, 1).size(), 1u);
  r.reset();
  w.reset();  // last one: the participant goes now
}

}  // namespace
}  // namespace wmr::bus::test
