#pragma once
/// @file The rule for a robot's (or a fleet's) name, the first part of its topics `<name>/<suffix>`
/// and the key of its instances: 1..kRobotNameMax characters of [A-Za-z0-9_], starting with a
/// letter. bus::is_valid_robot_name and the fleet files (libs/config) both apply it.

#include <cstddef>
#include <string_view>

namespace wmr::util {

inline constexpr std::size_t kRobotNameMax = 32;  ///< the bound of the messages' `string<32> robot`

constexpr bool is_valid_robot_name(std::string_view name) noexcept {
  if (name.empty() || name.size() > kRobotNameMax) return false;
  const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!alpha(name.front())) return false;
  for (const char c : name) {
    if (!alpha(c) && !(c >= '0' && c <= '9') && c != '_') return false;
  }
  return true;
}

/// What a valid name is, for messages.
inline constexpr std::string_view kRobotNameRule =
    "1-32 characters of [A-Za-z0-9_], starting with a letter";

}  // namespace wmr::util
