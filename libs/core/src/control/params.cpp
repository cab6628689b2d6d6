#include "wmr/control/params.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace wmr::control {

void throw_bad_param(std::string_view law, std::string_view name, double value,
                     std::string_view rule) {
  throw std::invalid_argument("law '" + std::string(law) + "': parameter '" + std::string(name) +
                              "' = " + format_number(value) + ": expected " + std::string(rule));
}

void check_rule(std::string_view law, std::string_view name, double value, Rule rule,
                std::string_view doc) {
  const std::string n(name);
  std::string expected;
  if (!std::isfinite(value)) {
    expected = "a finite number";
  } else if (rule == Rule::kPositive && !(value > 0.0)) {
    expected = n + " > 0";
  } else if (rule == Rule::kFraction && !(value > 0.0 && value < 1.0)) {
    expected = "0 < " + n + " < 1";
  } else if (rule == Rule::kFlag && value != 0.0 && value != 1.0) {
    expected = "0 or 1";
  } else if (rule == Rule::kNonZero && value == 0.0) {
    expected = "a finite " + n + " != 0";
  }
  if (!expected.empty())
    throw_bad_param(law, name, value, expected + " (" + std::string(doc) + ")");
}

void throw_unknown_param(std::string_view law, std::string_view key,
                         const std::vector<std::string_view>& known) {
  std::string list;
  for (const auto& k : known) {
    if (!list.empty()) list += ", ";
    list += k;
  }
  throw std::invalid_argument("law '" + std::string(law) + "': unknown parameter '" +
                              std::string(key) + "'; expected one of: " + list);
}

}  // namespace wmr::control
