#include "wmr/bus/messages.hpp"

#include "wmr/bus/topics.hpp"
#include "wmr/util/names.hpp"

namespace wmr::bus {

std::string_view monitor_profile(const TopicInfo& info) noexcept {
  return info.profile == qos::kState || info.profile == qos::kCommand ? qos::kMonitorLatched
                                                                      : qos::kMonitor;
}

bool is_valid_robot_name(std::string_view robot) noexcept {
  static_assert(kRobotNameMax == util::kRobotNameMax, "the IDL's robot bound is the name rule's");
  return util::is_valid_robot_name(robot);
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
