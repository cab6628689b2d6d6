// Cyclone DDS backend specifics: conversions without DDS, the loopback guard on Cyclone XML,
// QoS from the YAML profiles, one configuration per domain and process.
#include <gtest/gtest.h>

#include <cstring>

#include "cyclonedds_backend.hpp"
#include "cyclonedds_convert.hpp"
#include "test_support.hpp"

namespace wmr::bus::test {
namespace {

template <class T>
void convert_round_trip() {
  SCOPED_TRACE(std::string(T::kTypeName));
  const T in = make_sample<T>(7);
  typename cyclonedds::Types<T>::Gen gen{};
  cyclonedds::Scratch<T> scratch;
  ASSERT_TRUE(cyclonedds::to_cyclonedds(in, gen, scratch));
  T out{};
  ASSERT_TRUE(cyclonedds::from_cyclonedds(gen, out));
  EXPECT_EQ(differences(in, out), std::vector<std::string>{});
  EXPECT_EQ(std::string(cyclonedds::Types<T>::descriptor()->m_typename), std::string(T::kTypeName));
}

TEST(CycloneddsConvert, EveryTypeRoundTripsWithoutDds) {
  std::apply([](auto... m) { (convert_round_trip<decltype(m)>(), ...); }, AllMessages{});
}

TEST(CycloneddsConvert, ShorterStringOverALongerOneInAReusedSample) {
  TaskStatus a = make_sample<TaskStatus>(1);
  a.message = "distance";
  TaskStatus b = a;
  b.message = "time";
  wmr_msg_TaskStatus gen{};
  cyclonedds::Scratch<TaskStatus> none;
  ASSERT_TRUE(cyclonedds::to_cyclonedds(a, gen, none));
  ASSERT_TRUE(cyclonedds::to_cyclonedds(b, gen, none));
  TaskStatus out;
  ASSERT_TRUE(cyclonedds::from_cyclonedds(gen, out));
  EXPECT_EQ(out.message, "time");
}

TEST(CycloneddsConvert, BoundsAndEnumsAreChecked) {
  Task t = make_sample<Task>(1);
  t.params.resize(kTaskParamsMax + 1);
  wmr_msg_Task gen{};
  cyclonedds::Scratch<Task> scratch;
  EXPECT_FALSE(cyclonedds::to_cyclonedds(t, gen, scratch));
  wmr_msg_TaskStatus status{};
  const int nine = 9;  // what a foreign writer could send
  static_assert(sizeof(status.state) == sizeof(nine));
  std::memcpy(&status.state, &nine, sizeof nine);
  TaskStatus out;
  EXPECT_FALSE(cyclonedds::from_cyclonedds(status, out));
  // A name at the bound survives; the C array has room for the NUL.
  WheelCommand c;
  c.robot = std::string(kRobotNameMax, 'r').c_str();
  wmr_msg_WheelCommand cg{};
  cyclonedds::Scratch<WheelCommand> none;
  ASSERT_TRUE(cyclonedds::to_cyclonedds(c, cg, none));
  WheelCommand back;
  ASSERT_TRUE(cyclonedds::from_cyclonedds(cg, back));
  EXPECT_EQ(back.robot, c.robot);
}

TEST(CycloneddsGuard, ShippedConfigIsLoopbackOnly) {
  const std::string path = deploy_dir() + "/dds/cyclonedds_loopback.xml";
  EXPECT_EQ(internal::cyclonedds_address_violations(internal::read_file(path, "x"), path),
            std::vector<std::string>{});
}

TEST(CycloneddsGuard, EachNonLoopbackSettingIsNamed) {
  const auto check = [](const std::string& xml, const std::string& expected) {
    const auto v = internal::cyclonedds_address_violations(xml, "test.xml");
    EXPECT_NE(internal::join(v).find(expected), std::string::npos)
        << "expected '" << expected << "' in: " << internal::join(v);
  };
  const std::string ok_general =
      "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast></General>";
  check(
      "<CycloneDDS><Domain Id=\"any\"><General><AllowMulticast>false</AllowMulticast>"
      "</General></Domain></CycloneDDS>",
      "no General/Interfaces/NetworkInterface");
  check(
      "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"eth0\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast></General></Domain></CycloneDDS>",
      "eth0");
  check(
      "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
      "</General></Domain></CycloneDDS>",
      "AllowMulticast");
  check("<CycloneDDS><Domain>" + ok_general +
            "<Discovery><Peers><Peer address=\"10.0.0.2\"/></Peers></Discovery></Domain>"
            "</CycloneDDS>",
        "10.0.0.2");
  check("<NotCyclone/>", "expected <CycloneDDS>");
  EXPECT_TRUE(internal::cyclonedds_address_violations(
                  "<CycloneDDS><Domain>" + ok_general +
                      "<Discovery><Peers><Peer address=\"127.0.0.1:7410\"/></Peers></Discovery>"
                      "</Domain></CycloneDDS>",
                  "t.xml")
                  .empty());
  EXPECT_THROW(internal::cyclonedds_address_violations("<CycloneDDS><Domain>", "bad.xml"),
               std::invalid_argument);
}

TEST(CycloneddsQos, ProfilesBecomeTheQosAsked) {
  const auto profiles = internal::load_qos_yaml(deploy_dir() + "/qos/cyclonedds_qos.yaml");
  for (const auto& p : profiles) {
    SCOPED_TRACE(p.name);
    dds_qos_t* q = cyclonedds::make_qos(p);
    dds_reliability_kind_t rel{};
    dds_duration_t blocking = 0;
    ASSERT_TRUE(dds_qget_reliability(q, &rel, &blocking));
    EXPECT_EQ(rel == DDS_RELIABILITY_RELIABLE,
              p.reliability == internal::QosProfile::Reliability::kReliable);
    dds_history_kind_t hist{};
    std::int32_t depth = 0;
    ASSERT_TRUE(dds_qget_history(q, &hist, &depth));
    EXPECT_EQ(depth, p.depth);
    dds_duration_t deadline = 0;
    ASSERT_TRUE(dds_qget_deadline(q, &deadline));
    EXPECT_EQ(deadline, p.deadline ? p.deadline->count() : DDS_INFINITY);
    dds_duration_t lifespan = 0;
    ASSERT_TRUE(dds_qget_lifespan(q, &lifespan));
    EXPECT_EQ(lifespan, p.lifespan ? p.lifespan->count() : DDS_INFINITY);
    dds_delete_qos(q);
  }
}

TEST(CycloneddsDomain, OneConfigurationPerDomainAndProcess) {
  auto a = make_participant(options(kCycloneTwoConfigs, "cyclonedds"));
  auto b = make_participant(options(kCycloneTwoConfigs, "cyclonedds"));  // same file: fine
  // Same content under another name is a different file for the guard, but the same XML.
  const std::string xml = internal::read_file(deploy_dir() + "/dds/cyclonedds_loopback.xml", "x");
  const TempFile other("other_cyclonedds.xml", xml.substr(0, xml.rfind("</CycloneDDS>")) +
                                                   "<!-- other -->\n</CycloneDDS>\n");
  auto o = options(kCycloneTwoConfigs, "cyclonedds");
  o.dds_profile_file = other.path();
  try {
    make_participant(o);
    FAIL() << "a second configuration for one domain was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("already runs in this process"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wmr::bus::test
