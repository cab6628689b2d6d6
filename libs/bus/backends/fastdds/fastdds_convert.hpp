#pragma once
/// @file Conversion between the bus's plain structs (wmr::bus) and the types fastddsgen makes
/// from idl/ (wmr::msg). Internal to the Fast DDS backend; tested by test_convert_fastdds.cpp.
/// to_fastdds returns false when a sequence exceeds its IDL bound; from_fastdds returns false for
/// an enum value out of range. Neither allocates for types without sequences.

#include "clockPubSubTypes.h"
#include "control_statePubSubTypes.h"
#include "encoder_samplePubSubTypes.h"
#include "ground_truthPubSubTypes.h"
#include "posePubSubTypes.h"
#include "reference_samplePubSubTypes.h"
#include "robot_statusPubSubTypes.h"
#include "taskPubSubTypes.h"
#include "task_statusPubSubTypes.h"
#include "wheel_commandPubSubTypes.h"
#include "wmr/bus/messages.hpp"

namespace wmr::bus::fastdds {

/// The generated type and its TopicDataType for each plain struct.
template <class T>
struct Types;
template <>
struct Types<WheelCommand> {
  using Gen = wmr::msg::WheelCommand;
  using PubSub = wmr::msg::WheelCommandPubSubType;
};
template <>
struct Types<EncoderSample> {
  using Gen = wmr::msg::EncoderSample;
  using PubSub = wmr::msg::EncoderSamplePubSubType;
};
template <>
struct Types<Pose> {
  using Gen = wmr::msg::Pose;
  using PubSub = wmr::msg::PosePubSubType;
};
template <>
struct Types<GroundTruth> {
  using Gen = wmr::msg::GroundTruth;
  using PubSub = wmr::msg::GroundTruthPubSubType;
};
template <>
struct Types<ReferenceSample> {
  using Gen = wmr::msg::ReferenceSample;
  using PubSub = wmr::msg::ReferenceSamplePubSubType;
};
template <>
struct Types<ControlState> {
  using Gen = wmr::msg::ControlState;
  using PubSub = wmr::msg::ControlStatePubSubType;
};
template <>
struct Types<Task> {
  using Gen = wmr::msg::Task;
  using PubSub = wmr::msg::TaskPubSubType;
};
template <>
struct Types<TaskStatus> {
  using Gen = wmr::msg::TaskStatus;
  using PubSub = wmr::msg::TaskStatusPubSubType;
};
template <>
struct Types<Clock> {
  using Gen = wmr::msg::Clock;
  using PubSub = wmr::msg::ClockPubSubType;
};
template <>
struct Types<RobotStatus> {
  using Gen = wmr::msg::RobotStatus;
  using PubSub = wmr::msg::RobotStatusPubSubType;
};

bool to_fastdds(const WheelCommand& in, wmr::msg::WheelCommand& out) noexcept;
bool from_fastdds(const wmr::msg::WheelCommand& in, WheelCommand& out) noexcept;
bool to_fastdds(const EncoderSample& in, wmr::msg::EncoderSample& out) noexcept;
bool from_fastdds(const wmr::msg::EncoderSample& in, EncoderSample& out) noexcept;
bool to_fastdds(const Pose& in, wmr::msg::Pose& out) noexcept;
bool from_fastdds(const wmr::msg::Pose& in, Pose& out) noexcept;
bool to_fastdds(const GroundTruth& in, wmr::msg::GroundTruth& out) noexcept;
bool from_fastdds(const wmr::msg::GroundTruth& in, GroundTruth& out) noexcept;
bool to_fastdds(const ReferenceSample& in, wmr::msg::ReferenceSample& out) noexcept;
bool from_fastdds(const wmr::msg::ReferenceSample& in, ReferenceSample& out) noexcept;
bool to_fastdds(const ControlState& in, wmr::msg::ControlState& out) noexcept;
bool from_fastdds(const wmr::msg::ControlState& in, ControlState& out) noexcept;
/// May allocate (sequences).
bool to_fastdds(const Task& in, wmr::msg::Task& out) noexcept;
bool from_fastdds(const wmr::msg::Task& in, Task& out) noexcept;
bool to_fastdds(const TaskStatus& in, wmr::msg::TaskStatus& out) noexcept;
bool from_fastdds(const wmr::msg::TaskStatus& in, TaskStatus& out) noexcept;
bool to_fastdds(const Clock& in, wmr::msg::Clock& out) noexcept;
bool from_fastdds(const wmr::msg::Clock& in, Clock& out) noexcept;
bool to_fastdds(const RobotStatus& in, wmr::msg::RobotStatus& out) noexcept;
bool from_fastdds(const wmr::msg::RobotStatus& in, RobotStatus& out) noexcept;

}  // namespace wmr::bus::fastdds
