// The common options' own parsing: DDS domain ids (--domain, $WMR_DOMAIN) and log levels. Each is
// refused with a message naming the option, the value and what is expected; nothing wraps.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "wmr/component/component.hpp"

namespace wmr::component {
namespace {

std::string domain_error(const std::string& text, const std::string& what) {
  try {
    (void)parse_domain(text, what);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ParseDomain, TakesDecimalIdsUpToTheDdsMaximum) {
  EXPECT_EQ(parse_domain("0", "--domain"), 0u);
  EXPECT_EQ(parse_domain("5", "--domain"), 5u);
  EXPECT_EQ(parse_domain("150", "WMR_DOMAIN"), 150u);
  EXPECT_EQ(parse_domain("232", "WMR_DOMAIN"), 232u);
  EXPECT_EQ(parse_domain("007", "WMR_DOMAIN"), 7u);
}

TEST(ParseDomain, RefusesWhatWouldWrapOrIsNotDecimalDigits) {
  for (const std::string bad : {"233", "4294967301", "4294967296", "18446744073709551621", "-1",
                                "+5", " 5", "5 ", "0x10", "1e2", "5.0", "", "five", "12a"}) {
    const std::string what = domain_error(bad, "WMR_DOMAIN");
    if (what.empty()) {
      ADD_FAILURE() << "'" << bad << "' was taken";
      continue;
    }
    EXPECT_NE(what.find("WMR_DOMAIN = '" + bad + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("0..232"), std::string::npos) << what;
  }
  EXPECT_NE(domain_error("4294967301", "--domain").find("--domain"), std::string::npos);
}

TEST(CheckLogLevel, TakesTheSpdlogLevelsAndListsThemOtherwise) {
  for (const auto level : kLogLevels) EXPECT_NO_THROW(check_log_level(level)) << level;
  for (const std::string bad : {"inf", "INFO", "", "warning ", "verbose"}) {
    try {
      check_log_level(bad);
      ADD_FAILURE() << "'" << bad << "' was taken";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'" + bad + "'"), std::string::npos) << what;
      EXPECT_NE(what.find("trace|debug|info|warn|error|critical|off"), std::string::npos) << what;
    }
  }
}

// The options as a process sees them: run_main refuses them before anything starts (exit 2).
class RunMainRefuses : public ::testing::Test {
 protected:
  void TearDown() override { ::unsetenv("WMR_DOMAIN"); }
  int run_main_with(std::vector<std::string> args) {
    args.insert(args.begin(), "wmr-test");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    // One logger name per test: a run that gets as far as the logger (the bug) must not make
    // the next test fail for another reason.
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    ::testing::internal::CaptureStderr();
    const int rc =
        run_main(name, static_cast<int>(argv.size()), argv.data(), nullptr, [this](Context&) {
          ran_ = true;
          return 0;
        });
    err_ = ::testing::internal::GetCapturedStderr();
    return rc;
  }
  bool ran_ = false;
  std::string err_;
};

TEST_F(RunMainRefuses, AWmrDomainThatWouldWrap) {
  ::setenv("WMR_DOMAIN", "4294967301", 1);  // was domain 5 (modulo 2^32)
  EXPECT_EQ(run_main_with({}), 2);
  EXPECT_FALSE(ran_);
  EXPECT_NE(err_.find("WMR_DOMAIN = '4294967301'"), std::string::npos) << err_;
  EXPECT_NE(err_.find("0..232"), std::string::npos) << err_;
}

TEST_F(RunMainRefuses, ADomainOptionThatIsNotDecimal) {
  EXPECT_EQ(run_main_with({"--domain", "0x10"}), 2);
  EXPECT_FALSE(ran_);
  EXPECT_NE(err_.find("--domain = '0x10'"), std::string::npos) << err_;
}

TEST_F(RunMainRefuses, ALogLevelTypo) {
  EXPECT_EQ(run_main_with({"--log-level", "inf"}), 2);  // was: logging silently off
  EXPECT_FALSE(ran_);
  EXPECT_NE(err_.find("'inf'"), std::string::npos) << err_;
  EXPECT_NE(err_.find("trace|debug|info|warn|error|critical|off"), std::string::npos) << err_;
}

}  // namespace
}  // namespace wmr::component

namespace wmr::component {
TEST(RobotParticipant, NamesOfRobotProcessesOnly) {
  EXPECT_TRUE(is_robot_participant("wmr-robot"));
  EXPECT_TRUE(is_robot_participant("robot@robot_pc"));
  EXPECT_FALSE(is_robot_participant("wmr-robot-probe"));
  EXPECT_FALSE(is_robot_participant("controller@desk"));
  EXPECT_FALSE(is_robot_participant("wmr-replay"));
  EXPECT_FALSE(is_robot_participant("robotics@lab"));
  EXPECT_TRUE(is_estop_participant("wmr-estop"));
  EXPECT_TRUE(is_estop_participant("estop@console"));
  EXPECT_FALSE(is_estop_participant("wmr-robot"));
}
}  // namespace wmr::component
