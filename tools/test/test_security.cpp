// The permissions wmr security init writes follow kTopicTable: each kind may publish exactly its
// topics, replay nothing that commands the robot, the tools nothing; identities come from a
// deployment's components (docs/SECURITY.md). No openssl, no DDS.
#include <gtest/gtest.h>

#include <algorithm>

#include "launch/deployment.hpp"
#include "security/security_init.hpp"
#include "wmr/bus/topics.hpp"

namespace {

using wmr::security::publish_topics;

std::vector<std::string> sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(SecurityPermissions, OnlyTheControllerPublishesWheelCommands) {
  EXPECT_EQ(sorted(publish_topics("controller")),
            (std::vector<std::string>{"*/control_state", "*/task_status", "*/wheel_cmd"}));
  for (const char* kind :
       {"robot", "odometry", "planner", "supervisor", "recorder", "replay", "estop", "monitor"}) {
    const auto t = publish_topics(kind);
    EXPECT_EQ(std::count(t.begin(), t.end(), "*/wheel_cmd"), 0) << kind;
  }
}

TEST(SecurityPermissions, EachKindPublishesItsOwnTopics) {
  EXPECT_EQ(
      sorted(publish_topics("robot")),
      (std::vector<std::string>{"*/clock", "*/encoders", "*/ground_truth", "*/robot_status"}));
  EXPECT_EQ(publish_topics("odometry"), (std::vector<std::string>{"*/pose"}));
  EXPECT_EQ(publish_topics("planner"), (std::vector<std::string>{"*/reference"}));
  EXPECT_EQ(sorted(publish_topics("supervisor")),
            (std::vector<std::string>{"*/task", "*/task_status"}));
  EXPECT_EQ(publish_topics("estop"), (std::vector<std::string>{"*/emergency_stop"}));
  EXPECT_TRUE(publish_topics("recorder").empty());
  EXPECT_TRUE(publish_topics("monitor").empty());
}

TEST(SecurityPermissions, ReplayPublishesNoCommandTopic) {
  const auto t = publish_topics("replay");
  for (const auto& info : wmr::bus::kTopicTable) {
    const bool listed = std::count(t.begin(), t.end(), "*/" + std::string(info.suffix)) == 1;
    EXPECT_EQ(listed, !info.command) << info.suffix;
  }
}

TEST(SecurityPermissions, EveryTopicHasAPublisher) {
  for (const auto& info : wmr::bus::kTopicTable) {
    EXPECT_FALSE(info.publishers[0].empty()) << info.suffix;
  }
}

TEST(SecurityPermissions, AnUnknownKindIsRefusedByName) {
  try {
    (void)publish_topics("mallory");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("identity kind 'mallory': expected one of robot,"),
              std::string::npos)
        << e.what();
  }
}

TEST(SecurityPermissions, ThePermissionsDocumentNamesTheSubjectAndDeniesTheRest) {
  const std::string xml = wmr::security::permissions_xml({"controller", "controller"}, 0, 86400);
  EXPECT_NE(xml.find("<subject_name>CN=controller,O=wmr</subject_name>"), std::string::npos);
  EXPECT_NE(xml.find("<not_before>1970-01-01T00:00:00</not_before>"), std::string::npos);
  EXPECT_NE(xml.find("<not_after>1970-01-02T00:00:00</not_after>"), std::string::npos);
  EXPECT_NE(xml.find("<topic>*/wheel_cmd</topic>"), std::string::npos);
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
  EXPECT_NE(xml.find("<max>230</max>"), std::string::npos);
}

TEST(SecurityGovernance, UnauthenticatedRefusedTaskAndStopEncryptedTheRestSigned) {
  const std::string g = wmr::security::governance_xml();
  EXPECT_NE(g.find("<allow_unauthenticated_participants>false<"), std::string::npos);
  EXPECT_NE(g.find("<enable_join_access_control>true<"), std::string::npos);
  const auto task = g.find("<topic_expression>*/task</topic_expression>");
  const auto estop = g.find("<topic_expression>*/emergency_stop</topic_expression>");
  const auto rest = g.find("<topic_expression>*</topic_expression>");
  ASSERT_NE(task, std::string::npos);
  ASSERT_NE(estop, std::string::npos);
  ASSERT_NE(rest, std::string::npos);
  EXPECT_LT(task, rest);  // the first matching rule applies
  EXPECT_LT(estop, rest);
  EXPECT_NE(g.find("<data_protection_kind>ENCRYPT<", task), std::string::npos);
  EXPECT_NE(g.find("<metadata_protection_kind>SIGN</metadata_protection_kind>"
                   "<data_protection_kind>NONE</data_protection_kind>",
                   rest),
            std::string::npos);
}

TEST(SecurityIdentities, OnePerComponentOfTheDeploymentPlusTheTools) {
  const auto d = wmr::launch::parse_deployment(
      "name: two\ncomponents:\n"
      "  - {name: robot_a, executable: wmr-robot}\n"
      "  - {name: ctl, executable: wmr-controller}\n"
      "  - {name: board, executable: wmr-board, participant: false}\n"
      "  - {name: fox, executable: wmr-bridge}\n",
      "two.yaml");
  const auto ids = wmr::security::identities_of(&d);
  std::vector<std::string> names;
  for (const auto& i : ids) names.push_back(i.name + ":" + i.kind);
  // wmr-bridge only watches: a `monitor` identity.
  EXPECT_EQ(names, (std::vector<std::string>{"robot_a:robot", "ctl:controller", "fox:monitor",
                                             "replay:replay", "estop:estop", "monitor:monitor"}));
}

TEST(SecurityIdentities, AComponentOfNoKnownKindIsRefused) {
  const auto d = wmr::launch::parse_deployment(
      "name: odd\ncomponents:\n  - {name: x, executable: /usr/bin/sleep}\n", "odd.yaml");
  try {
    (void)wmr::security::identities_of(&d);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("component 'x': executable '/usr/bin/sleep' is of no "
                                         "identity kind"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
