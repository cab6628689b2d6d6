// Deployment files (tools/launch/deployment.cpp): every shipped file loads, and hostile or
// ambiguous ones are refused with file:line and the reason.
#include <gtest/gtest.h>

#include <filesystem>

#include "launch/deployment.hpp"

namespace wmr::launch {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_deployment(yaml, "d.yaml");
  } catch (const DeploymentError& e) {
    return e.what();
  }
  return "accepted";
}

constexpr const char* kOne = "components:\n  - {name: a, executable: /bin/true}\n";

TEST(Deployment, EveryShippedFileLoads) {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(std::filesystem::path(WMR_SOURCE_DIR) /
                                                           "deploy" / "deployments")) {
    if (f.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW((void)load_deployment(f.path())) << f.path();
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(Deployment, DuplicateKeysAreRefusedWithBothLines) {
  EXPECT_EQ(error_of(std::string("domain: 5\ndomain: 6\n") + kOne),
            "d.yaml:2: duplicate key 'domain' (first at line 1, again at line 2)");
  EXPECT_EQ(error_of("env:\n  A: x\n  A: y\ncomponents:\n  - {name: a, executable: /bin/true}\n"),
            "d.yaml:3: duplicate key 'A' (first at line 2, again at line 3)");
  EXPECT_EQ(
      error_of("components:\n  - name: a\n    executable: /bin/true\n    env: {B: 1, B: 2}\n"),
      "d.yaml:4: duplicate key 'B' (first at line 4, again at line 4)");
}

TEST(Deployment, SecurityNamesAFolderAndSurvivesTheRoundTrip) {
  const auto d = parse_deployment(std::string("name: s\nsecurity: sec/lab\n") + kOne, "d.yaml");
  EXPECT_EQ(d.security, "sec/lab");
  EXPECT_EQ(parse_deployment(to_yaml(d), "again.yaml").security, "sec/lab") << to_yaml(d);
  EXPECT_EQ(parse_deployment(kOne, "d.yaml").security, "");
  const auto empty = error_of(std::string("security: ''\n") + kOne);
  EXPECT_NE(empty.find("d.yaml:1: security: give the folder, or remove the key"), std::string::npos)
      << empty;
}

TEST(Deployment, DomainIsDecimalOrRefused) {
  EXPECT_EQ(parse_deployment(std::string("domain: 10\n") + kOne, "d.yaml").domain, 10u);
  const auto octal = error_of(std::string("domain: 010\n") + kOne);
  EXPECT_NE(octal.find("d.yaml:1: domain (a DDS domain id) = '010': a leading zero is refused"),
            std::string::npos)
      << octal;
  EXPECT_NE(octal.find("octal"), std::string::npos) << octal;
  for (const char* bad : {"0x10", "1e1", "10.0", "233", "-1", "4294967301", "ten", "[1]"}) {
    const auto e = error_of(std::string("domain: ") + bad + "\n" + kOne);
    EXPECT_NE(e.find("d.yaml:1: domain"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("0..232"), std::string::npos) << bad << ": " << e;
  }
  EXPECT_NE(
      error_of("components:\n  - {name: a, executable: x, ok_exit: [01]}\n").find("leading zero"),
      std::string::npos);
}

TEST(Deployment, RestartPoliciesParseRoundTripAndBadOnesAreNamed) {
  const auto d = parse_deployment(
      "components:\n"
      "  - {name: a, executable: x, restart: on-failure}\n"
      "  - {name: b, executable: x, restart: {policy: on-failure, max_tries: 5, backoff_s: 0.5, "
      "max_backoff_s: 2}}\n"
      "  - {name: c, executable: x}\n",
      "d.yaml");
  ASSERT_EQ(d.components.size(), 3u);
  EXPECT_EQ(d.components[0].restart.mode, RestartPolicy::Mode::kOnFailure);
  EXPECT_EQ(d.components[0].restart.max_tries, 3);
  EXPECT_EQ(d.components[1].restart.max_tries, 5);
  EXPECT_EQ(d.components[2].restart.mode, RestartPolicy::Mode::kNever);
  // 0.5, 1, 2, then capped at 2.
  EXPECT_DOUBLE_EQ(d.components[1].restart.backoff_before(1), 0.5);
  EXPECT_DOUBLE_EQ(d.components[1].restart.backoff_before(2), 1.0);
  EXPECT_DOUBLE_EQ(d.components[1].restart.backoff_before(3), 2.0);
  EXPECT_DOUBLE_EQ(d.components[1].restart.backoff_before(9), 2.0);
  const auto again = parse_deployment(to_yaml(d), "again.yaml");
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(again.components[i].restart, d.components[i].restart);

  EXPECT_NE(error_of("components:\n  - {name: a, executable: x, restart: always}\n")
                .find("d.yaml:2: a.restart = 'always': expected never or on-failure"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, executable: x, restart: {max_tries: 2}}\n")
                .find("a.restart: 'policy' is required"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, executable: x, restart: {policy: on-failure, "
                     "max_tries: 0}}\n")
                .find("a.restart.max_tries"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, executable: x, restart: {policy: on-failure, "
                     "backoff_s: -1}}\n")
                .find("a.restart.backoff_s = -1: expected 0 to 3600 s"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, executable: x, restart: {policy: on-failure, "
                     "backoff_s: 3, max_backoff_s: 1}}\n")
                .find("max_backoff_s 1 < backoff_s 3"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, executable: x, restart: {policy: on-failure, "
                     "tries: 2}}\n")
                .find("tries"),
            std::string::npos);
}

TEST(Deployment, ProcessGroupsBecomeOneComposedProcess) {
  const Deployment d = parse_deployment(R"(components:
  - {name: recorder, executable: wmr-recorder, args: [--out, r.db]}
  - {name: odometry, executable: wmr-odometry, args: [--mode, lockstep], process: control}
  - name: controller
    executable: wmr-controller
    args: [--mode, lockstep]
    process: control
    ok_exit: [0, 1]
    env: {A: "1"}
  - {name: supervisor, executable: wmr-supervisor, args: [t.yaml], exit_with: true,
     realtime: {sched_fifo: 20, cpus: [0, 1], mlockall: true}}
)",
                                        "d.yaml");
  ASSERT_EQ(d.components.size(), 3u);
  const ComponentSpec& c = d.components[1];
  EXPECT_EQ(c.name, "control");
  EXPECT_EQ(c.executable, "wmr-compose");
  EXPECT_EQ(c.args, (std::vector<std::string>{"odometry", "--mode", "lockstep", "--", "controller",
                                              "--mode", "lockstep"}));
  EXPECT_EQ(c.ok_exit, (std::vector<int>{0, 1}));
  EXPECT_EQ(c.env.at("A"), "1");
  const RealtimeSpec& rt = d.components[2].realtime;
  EXPECT_EQ(rt.sched_fifo, 20);
  EXPECT_EQ(rt.cpus, (std::vector<int>{0, 1}));
  EXPECT_TRUE(rt.mlockall);
  // The written file reads back the same.
  const Deployment again = parse_deployment(to_yaml(d), "again.yaml");
  EXPECT_EQ(again.components[1].args, c.args);
  EXPECT_EQ(again.components[2].realtime, rt);

  EXPECT_NE(error_of("components:\n  - {name: a, executable: /bin/true, process: p}\n")
                .find("(/bin/true) cannot share a process: wmr-compose hosts robot, odometry"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, executable: wmr-robot, process: p, backend: "
                     "cyclonedds}\n  - {name: b, executable: wmr-planner, process: p}\n")
                .find("process 'p': b's backend differs"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, executable: wmr-robot, realtime: {sched_fifo: "
                     "100}}\n")
                .find("sched_fifo"),
            std::string::npos);

  Deployment e = parse_deployment(kOne, "d.yaml");
  EXPECT_THROW(compose(e, {"g=nobody"}), std::invalid_argument);
  EXPECT_THROW(compose(e, {"=a"}), std::invalid_argument);
  EXPECT_THROW(set_realtime(e, {"a:sched_fifo=0"}), std::invalid_argument);
  EXPECT_THROW(set_realtime(e, {"a:cpus=x"}), std::invalid_argument);
  set_realtime(e, {"a:sched_fifo=5,cpus=0+1,mlockall"});
  EXPECT_EQ(e.components[0].realtime, (RealtimeSpec{5, {0, 1}, true}));
}

TEST(Deployment, StructuredKeysAndAliasBombsAreRefused) {
  EXPECT_NE(error_of("{[a]: 1}\n").find("a key must be a plain name"), std::string::npos);
  // Each level doubles the aliased nodes: 2^30 nodes if walked naively.
  std::string bomb = "a0: &a0 [x, x]\n";
  for (int i = 1; i < 30; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [*a" + std::to_string(i - 1) +
            ", *a" + std::to_string(i - 1) + "]\n";
  }
  EXPECT_NE(error_of(bomb).find("more than 100000 nodes"), std::string::npos);
}

}  // namespace
}  // namespace wmr::launch
