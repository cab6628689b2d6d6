// The command-line checks (libs/config cli_checks.hpp) as CLI11 applies them: option, value and
// range in the message; decimal, never octal; NaN, infinities, negatives and huge values refused.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "wmr/config/cli_checks.hpp"

namespace wmr::config {
namespace {

std::string parse(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());  // CLI11 takes them last to first
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(CliChecks, IntegersAreDecimalAndInRange) {
  CLI::App app;
  unsigned domain = 0;
  app.add_option("--domain", domain)->transform(cli::integer(0, 232));
  EXPECT_EQ(parse(app, {"--domain", "010"}), "");
  EXPECT_EQ(domain, 10u) << "CLI11 alone reads 010 as octal 8";
  for (const char* bad : {"0x10", "-1", "233", "4294967301", "1e2", " 5", "", "nan"}) {
    const std::string m = parse(app, {"--domain", bad});
    EXPECT_NE(m.find("--domain"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find("0..232"), std::string::npos) << bad << ": " << m;
  }
}

TEST(CliChecks, SecondsAreFiniteAndInRange) {
  CLI::App app;
  double grace = 3.0;
  app.add_option("--grace-s", grace)->check(cli::number(0, 60, "s"));
  EXPECT_EQ(parse(app, {"--grace-s", "2.5"}), "");
  EXPECT_EQ(grace, 2.5);
  for (const char* bad : {"nan", "-nan", "inf", "-1", "60.5", "1e300", "3s", "0x1p3"}) {
    const std::string m = parse(app, {"--grace-s", bad});
    EXPECT_NE(m.find("--grace-s"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find("[0, 60] s"), std::string::npos) << bad << ": " << m;
  }
}

TEST(CliChecks, TheEnvironmentIsParsedTheSameWay) {
  EXPECT_EQ(parse_decimal("17", "WMR_DOMAIN", 0, 232), 17u);
  try {
    (void)parse_decimal("4294967301", "WMR_DOMAIN", 0, 232);  // wrapped to 5 with stoul+cast
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "WMR_DOMAIN = '4294967301': expected an integer 0..232 in decimal digits");
  }
  EXPECT_THROW((void)parse_decimal("99999999999999999999999", "X", 0, UINT64_MAX),
               std::invalid_argument);
}

}  // namespace
}  // namespace wmr::config
