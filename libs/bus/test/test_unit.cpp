// Pure tests of libs/bus: no participant is created (no DDS traffic).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "internal.hpp"
#include "test_support.hpp"

namespace wmr::bus::test {
namespace {

TEST(BusMessages, BoundedStringEnforcesItsBound) {
  BoundedString<5> s = "mario";
  EXPECT_EQ(s, "mario");
  EXPECT_EQ(s.size(), 5u);
  EXPECT_THROW(s = "luigi!", std::length_error);
  EXPECT_EQ(s, "mario");  // unchanged
  EXPECT_FALSE(s.assign("toolong"));
  s.assign_truncated("toolong");
  EXPECT_EQ(s, "toolo");
  EXPECT_TRUE(s.assign("ab"));
  EXPECT_EQ(s, BoundedString<5>("ab"));  // rest zeroed: == compares the contents
  EXPECT_EQ(std::string(s.c_str()), "ab");
}

TEST(BusMessages, TopicNamesArePrefixedByAValidRobotName) {
  EXPECT_EQ(topic_name("mario", topics::kWheelCmd), "mario/wheel_cmd");
  EXPECT_THROW(topic_name("", topics::kPose), std::invalid_argument);
  EXPECT_THROW(topic_name("9lives", topics::kPose), std::invalid_argument);
  EXPECT_THROW(topic_name("ma/rio", topics::kPose), std::invalid_argument);
  EXPECT_THROW(topic_name(std::string(kRobotNameMax + 1, 'a'), topics::kPose),
               std::invalid_argument);
  EXPECT_THROW(topic_name("mario", "a/b"), std::invalid_argument);
  EXPECT_TRUE(is_valid_robot_name("super_mario2"));
}

TEST(BusMessages, TopicTableCoversEveryTypeWithAKnownProfile) {
  std::set<MessageKind> kinds;
  for (const auto& t : kTopicTable) {
    kinds.insert(t.kind);
    EXPECT_TRUE(t.profile == qos::kRadio || t.profile == qos::kState ||
                t.profile == qos::kCommand || t.profile == qos::kTelemetry)
        << t.suffix;
  }
  EXPECT_EQ(kinds.size(), std::tuple_size_v<AllMessages>);
}

TEST(BusMessages, TopicTableSaysWhichTopicsArePerPeriod) {
  std::set<std::string_view> per_period;
  for (const auto& t : kTopicTable) {
    if (t.per_period) per_period.insert(t.suffix);
    if (t.suffix == topics::kRobotStatus) {
      EXPECT_EQ(t.kind, MessageKind::kRobotStatus);
      EXPECT_EQ(t.profile, qos::kState);
    }
  }
  EXPECT_EQ(per_period,
            (std::set<std::string_view>{topics::kWheelCmd, topics::kEncoders, topics::kGroundTruth,
                                        topics::kPose, topics::kReference, topics::kControlState,
                                        topics::kClock}));
  EXPECT_EQ(type_name(MessageKind::kRobotStatus), "wmr::msg::RobotStatus");
  EXPECT_EQ(topic_name("mario", topics::kRobotStatus), "mario/robot_status");
}

TEST(BusMessages, TopicTableSaysWhichTopicsAreCommands) {
  std::set<std::string_view> commands;
  for (const auto& t : kTopicTable)
    if (t.command) commands.insert(t.suffix);
  EXPECT_EQ(commands, (std::set<std::string_view>{topics::kWheelCmd, topics::kTask, topics::kClock,
                                                  topics::kEmergencyStop}));
  const TopicInfo* estop = find_topic(topics::kEmergencyStop);
  ASSERT_NE(estop, nullptr);
  EXPECT_EQ(estop->kind, MessageKind::kEmergencyStop);
  EXPECT_EQ(estop->profile, qos::kState) << "latched: a late-joining robot gets it";
  EXPECT_FALSE(estop->per_period);
  EXPECT_EQ(find_topic("nope"), nullptr);
  EXPECT_EQ(type_name(MessageKind::kEmergencyStop), "wmr::msg::EmergencyStop");
}

TEST(BusMessages, DifferencesNameTheField) {
  const Task a = make_sample<Task>(1);
  Task b = a;
  EXPECT_TRUE(differences(a, b).empty());
  b.trajectory.params[1].value = 21.0;
  b.goal.theta = 0.5;
  const auto d = differences(a, b);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0], "goal.theta: 0.25 != 0.5");
  EXPECT_EQ(d[1], "trajectory.params[1].value: 20 != 21");
  EXPECT_NE(describe(a).find("kind: posture"), std::string::npos) << describe(a);
  EXPECT_NE(describe(make_sample<WheelCommand>(0)).find("robot: \"mario\""), std::string::npos);
}

TEST(BusMessages, WithinBoundsChecksEverySequence) {
  Task t = make_sample<Task>(0);
  EXPECT_TRUE(within_bounds(t));
  t.trajectory.waypoints.resize(kWaypointsMax + 1);
  EXPECT_FALSE(within_bounds(t));
  EXPECT_TRUE(within_bounds(make_sample<Pose>(0)));
}

// The fields of make_sample<T> left at their default, by name.
template <class T>
std::vector<std::string> fields_at_default(const T& m) {
  const T d{};
  std::vector<std::string> out;
  std::apply(
      [&](const auto&... f) {
        ((m.*(f.member) == d.*(f.member) ? void(out.emplace_back(f.name)) : void()), ...);
      },
      fields_of(static_cast<const T*>(nullptr)));
  return out;
}

// A field added to an IDL file (one change: the structs, field tables and converters are generated
// from it, docs/BUS.md) is tested by every conversion, interop and recording test once
// make_sample sets it: this is what fails until it does.
template <class T>
void expect_every_field_set() {
  EXPECT_EQ(fields_at_default(make_sample<T>(1)), std::vector<std::string>{})
      << T::kTypeName << ": set these fields in make_sample (test_support.cpp)";
}

TEST(BusMessages, EverySampleSetsEveryFieldAwayFromItsDefault) {
  std::apply([](auto... m) { (expect_every_field_set<decltype(m)>(), ...); }, AllMessages{});
}

TEST(BusBackends, UnknownBackendListsTheAvailableOnes) {
  const auto available = available_backends();
  ASSERT_EQ(available, (std::vector<std::string>{"fastdds", "cyclonedds"}));
  EXPECT_EQ(resolve_backend("cyclonedds"), "cyclonedds");
  try {
    resolve_backend("opendds");
    FAIL() << "no error for an unknown backend";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("opendds"), std::string::npos) << what;
    EXPECT_NE(what.find("fastdds, cyclonedds"), std::string::npos) << what;
  }
  ParticipantOptions o;
  o.backend = "zenoh";
  EXPECT_THROW(make_participant(o), std::invalid_argument);
}

TEST(BusBackends, EnvironmentVariableChoosesTheBackend) {
  const char* old = std::getenv("WMR_BACKEND");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("WMR_BACKEND", "cyclonedds", 1);
  EXPECT_EQ(resolve_backend(""), "cyclonedds");
  EXPECT_EQ(resolve_backend("fastdds"), "fastdds");  // the flag wins
  ::setenv("WMR_BACKEND", "bogus", 1);
  try {
    resolve_backend("");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("WMR_BACKEND"), std::string::npos) << e.what();
  }
  ::unsetenv("WMR_BACKEND");
  EXPECT_EQ(resolve_backend(""), "fastdds");
  if (old != nullptr) ::setenv("WMR_BACKEND", saved.c_str(), 1);
}

TEST(BusProfiles, LoopbackAddresses) {
  for (const char* a : {"127.0.0.1", "127.1.2.3", "lo", "localhost", "::1"}) {
    EXPECT_TRUE(internal::is_loopback(a)) << a;
  }
  for (const char* a : {"0.0.0.0", "10.0.0.1", "127.0.0", "eth0", "", "1270.0.0.1", "127.a.0.1"}) {
    EXPECT_FALSE(internal::is_loopback(a)) << a;
  }
}

TEST(BusAddressGuard, AllowListRules) {
  const internal::AddressPolicy lo_only;
  EXPECT_EQ(lo_only.check_peer("127.0.0.1"), "");
  EXPECT_NE(lo_only.check_peer("10.77.0.2").find("not allowed (allowed: loopback only)"),
            std::string::npos);
  const internal::AddressPolicy lan({"10.77.0.1", "10.77.0.2"},
                                    {{"lo", "127.0.0.1"}, {"eth0", "10.77.0.1"}});
  EXPECT_EQ(lan.check_peer("10.77.0.2"), "");
  EXPECT_EQ(lan.check_bind("10.77.0.1"), "");
  EXPECT_EQ(lan.check_interface("eth0"), "");
  // A peer of the deployment is not an address to bind to on this host.
  EXPECT_NE(lan.check_bind("10.77.0.2").find("not an address of this machine"), std::string::npos)
      << lan.check_bind("10.77.0.2");
  EXPECT_NE(lan.check_peer("10.77.0.9").find("'10.77.0.9' is not allowed"), std::string::npos);
  EXPECT_NE(lan.check_peer("0.0.0.0").find("wildcard"), std::string::npos);
  EXPECT_NE(lan.check_bind("0.0.0.0").find("wildcard"), std::string::npos);
  EXPECT_NE(lan.check_peer("239.255.0.1").find("multicast"), std::string::npos);
  EXPECT_NE(lan.check_peer("10.77.0.255x").find("not an IPv4 address"), std::string::npos);
  EXPECT_NE(lan.check_interface("wlan0").find("no interface 'wlan0'"), std::string::npos);
  EXPECT_EQ(lan.allowed_text(), "loopback, 10.77.0.1, 10.77.0.2");
}

TEST(BusAddressGuard, CycloneConfigOfAHostPassesOnlyThere) {
  const std::string xml =
      "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface "
      "address=\"10.77.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
      "<Discovery><Peers><Peer address=\"10.77.0.1\"/><Peer address=\"10.77.0.2\"/></Peers>"
      "</Discovery></Domain></CycloneDDS>";
  const internal::AddressPolicy here({"10.77.0.1", "10.77.0.2"},
                                     {{"lo", "127.0.0.1"}, {"eth0", "10.77.0.1"}});
  EXPECT_EQ(internal::cyclonedds_address_violations(xml, "h.xml", here),
            std::vector<std::string>{});
  // The same file on a machine without 10.77.0.1, and with loopback only allowed.
  const internal::AddressPolicy elsewhere({"10.77.0.1", "10.77.0.2"}, {{"lo", "127.0.0.1"}});
  EXPECT_NE(internal::join(internal::cyclonedds_address_violations(xml, "h.xml", elsewhere))
                .find("'10.77.0.1' is not an address of this machine"),
            std::string::npos);
  EXPECT_EQ(internal::cyclonedds_address_violations(xml, "h.xml").size(), 3u);
}

TEST(BusProfiles, CycloneYamlParsesTheShippedProfiles) {
  const auto p = internal::load_qos_yaml(deploy_dir() + "/qos/cyclonedds_qos.yaml");
  ASSERT_GE(p.size(), 5u);
  std::vector<std::string> names;
  for (const auto& q : p) names.push_back(q.name);
  for (const char* required : {"radio", "radio_flow", "state", "command", "telemetry"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  EXPECT_EQ(p[0].name, "radio");
  EXPECT_EQ(p[0].reliability, internal::QosProfile::Reliability::kBestEffort);
  EXPECT_EQ(p[0].deadline, std::chrono::milliseconds(75));
  EXPECT_EQ(p[0].lifespan, std::chrono::milliseconds(100));
  EXPECT_FALSE(p[0].lease.has_value());
  ASSERT_TRUE(p[1].flow.has_value());
  EXPECT_EQ(p[1].flow->bytes_per_period, 240u);
}

/// The error of loading `text` as a QoS YAML file ("no error" if it loads).
std::string qos_yaml_error(const std::string& text) {
  const TempFile f("q.yaml", text);
  try {
    internal::load_qos_yaml(f.path());
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

TEST(BusProfiles, BadYamlValuesAreNamed) {
  const auto error_of = qos_yaml_error;
  EXPECT_NE(error_of("version: 1\nprofiles:\n  r: {reliability: sometimes}\n").find("sometimes"),
            std::string::npos);
  EXPECT_NE(error_of("version: 1\nprofiles:\n  r: {deadline_ms: -3}\n").find("deadline_ms"),
            std::string::npos);
  EXPECT_NE(error_of("version: 1\nprofiles:\n  r: {depth: 0}\n").find("depth"), std::string::npos);
  EXPECT_NE(error_of("profiles:\n  r: {depth: 1}\n").find("version"), std::string::npos);
  EXPECT_NE(error_of("version: 1\nprofiles: [\n").find("malformed"), std::string::npos);
  EXPECT_NE(error_of("version: 1\nprofiles:\n  r: {flow_controller: {bytes_per_period: 5}}\n")
                .find("period_ms"),
            std::string::npos);
}

TEST(BusProfiles, DuplicateYamlKeysAreRefusedWithBothLines) {
  const auto error_of = qos_yaml_error;
  // A policy given twice: the loop over the map would apply both, the last winning.
  const auto policy = error_of("version: 1\nprofiles:\n  r:\n    depth: 1\n    depth: 5\n");
  EXPECT_NE(policy.find(":5: duplicate key 'depth' (first at line 4, again at line 5)"),
            std::string::npos)
      << policy;
  // A profile given twice: both would be returned, and which one a participant uses is luck.
  const auto profile = error_of("version: 1\nprofiles:\n  r: {depth: 1}\n  r: {depth: 2}\n");
  EXPECT_NE(profile.find("duplicate key 'r' (first at line 3, again at line 4)"), std::string::npos)
      << profile;
}

TEST(BusProfiles, MalformedXmlNamesTheLine) {
  try {
    internal::check_xml_well_formed("<dds>\n<profiles>\n</dds>\n", "f.xml", "QoS profile file");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("f.xml"), std::string::npos) << what;
    EXPECT_NE(what.find("line 2"), std::string::npos) << what;  // <profiles> never closed
  }
}

TEST(BusProfiles, DeployDirHoldsTheDefaultFiles) {
  for (const char* f : {"/dds/fastdds_loopback.xml", "/dds/cyclonedds_loopback.xml",
                        "/qos/fastdds_profiles.xml", "/qos/cyclonedds_qos.yaml"}) {
    EXPECT_NO_THROW(internal::read_file(deploy_dir() + f, "deploy file")) << f;
  }
  EXPECT_NO_THROW(internal::check_xml_well_formed(
      internal::read_file(deploy_dir() + "/qos/fastdds_profiles.xml", "x"), "x", "x"));
}

}  // namespace
}  // namespace wmr::bus::test
