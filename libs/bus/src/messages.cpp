#include "wmr/bus/messages.hpp"

#include "wmr/bus/topics.hpp"

namespace wmr::bus {

std::string_view monitor_profile(const TopicInfo& info) noexcept {
  return info.profile == qos::kState || info.profile == qos::kCommand ? qos::kMonitorLatched
                                                                      : qos::kMonitor;
}

bool is_valid_robot_name(std::string_view robot) noexcept {
  if (robot.empty() || robot.size() > kRobotNameMax) return false;
  const auto is_alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!is_alpha(robot.front())) return false;
  for (const char c : robot) {
    if (!is_alpha(c) && !(c >= '0' && c <= '9') && c != '_') return false;
  }
  return true;
}

std::string topic_name(std::string_view robot, std::string_view suffix) {
  if (!is_valid_robot_name(robot)) {
    throw std::invalid_argument("robot name '" + std::string(robot) + "': expected 1.." +
                                std::to_string(kRobotNameMax) +
                                " characters [A-Za-z0-9_] starting with a letter");
  }
  if (suffix.empty() || suffix.find('/') != std::string_view::npos) {
    throw std::invalid_argument("topic suffix '" + std::string(suffix) +
                                "': expected a non-empty name without '/'");
  }
  std::string out;
  out.reserve(robot.size() + 1 + suffix.size());
  out.append(robot).append("/").append(suffix);
  return out;
}

}  // namespace wmr::bus
