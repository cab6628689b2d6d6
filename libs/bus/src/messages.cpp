#include "wmr/bus/messages.hpp"

#include "wmr/bus/topics.hpp"

namespace wmr::bus {

std::string_view type_name(MessageKind kind) noexcept {
  switch (kind) {
    case MessageKind::kWheelCommand:
      return WheelCommand::kTypeName;
    case MessageKind::kEncoderSample:
      return EncoderSample::kTypeName;
    case MessageKind::kPose:
      return Pose::kTypeName;
    case MessageKind::kGroundTruth:
      return GroundTruth::kTypeName;
    case MessageKind::kReferenceSample:
      return ReferenceSample::kTypeName;
    case MessageKind::kControlState:
      return ControlState::kTypeName;
    case MessageKind::kTask:
      return Task::kTypeName;
    case MessageKind::kTaskStatus:
      return TaskStatus::kTypeName;
    case MessageKind::kClock:
      return Clock::kTypeName;
    case MessageKind::kRobotStatus:
      return RobotStatus::kTypeName;
  }
  return "?";
}

std::string_view to_string(TaskKind k) noexcept {
  switch (k) {
    case TaskKind::kIdle:
      return "idle";
    case TaskKind::kTrack:
      return "track";
    case TaskKind::kPosture:
      return "posture";
    case TaskKind::kWait:
      return "wait";
  }
  return "?";
}

std::string_view to_string(TaskState s) noexcept {
  switch (s) {
    case TaskState::kPending:
      return "pending";
    case TaskState::kRunning:
      return "running";
    case TaskState::kSucceeded:
      return "succeeded";
    case TaskState::kFailed:
      return "failed";
    case TaskState::kCancelled:
      return "cancelled";
  }
  return "?";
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
