#pragma once
/// @file Conversion between the bus's plain structs (wmr::bus) and the C types idlc makes from
/// idl/ (wmr_msg_*). Internal to the Cyclone DDS backend; tested by test_convert_cyclonedds.cpp.
/// Writing a type with sequences points the C sequences at a Scratch owned by the writer (no
/// allocation once it has grown); to_cyclonedds returns false when a sequence exceeds its bound.
/// from_cyclonedds returns false for an enum value out of range.

#include <vector>

#include "clock.h"
#include "control_state.h"
#include "encoder_sample.h"
#include "ground_truth.h"
#include "pose.h"
#include "reference_sample.h"
#include "robot_status.h"
#include "task.h"
#include "task_status.h"
#include "wheel_command.h"
#include "wmr/bus/messages.hpp"

namespace wmr::bus::cyclonedds {

/// Storage a writer keeps for the sequences of one sample; empty for types without sequences.
template <class T>
struct Scratch {};
template <>
struct Scratch<Task> {
  std::vector<wmr_msg_TaskParam> params;
  std::vector<wmr_msg_TaskParam> trajectory_params;
  std::vector<wmr_msg_Pose2D> waypoints;
};

/// The generated C type and its topic descriptor for each plain struct.
template <class T>
struct Types;
#define WMR_BUS_CYCLONE_TYPES(Plain)                                                      \
  template <>                                                                             \
  struct Types<Plain> {                                                                   \
    using Gen = wmr_msg_##Plain;                                                          \
    static const dds_topic_descriptor_t* descriptor() { return &wmr_msg_##Plain##_desc; } \
  }
WMR_BUS_CYCLONE_TYPES(WheelCommand);
WMR_BUS_CYCLONE_TYPES(EncoderSample);
WMR_BUS_CYCLONE_TYPES(Pose);
WMR_BUS_CYCLONE_TYPES(GroundTruth);
WMR_BUS_CYCLONE_TYPES(ReferenceSample);
WMR_BUS_CYCLONE_TYPES(ControlState);
WMR_BUS_CYCLONE_TYPES(Task);
WMR_BUS_CYCLONE_TYPES(TaskStatus);
WMR_BUS_CYCLONE_TYPES(Clock);
WMR_BUS_CYCLONE_TYPES(RobotStatus);
#undef WMR_BUS_CYCLONE_TYPES

bool to_cyclonedds(const WheelCommand& in, wmr_msg_WheelCommand& out,
                   Scratch<WheelCommand>&) noexcept;
bool from_cyclonedds(const wmr_msg_WheelCommand& in, WheelCommand& out) noexcept;
bool to_cyclonedds(const EncoderSample& in, wmr_msg_EncoderSample& out,
                   Scratch<EncoderSample>&) noexcept;
bool from_cyclonedds(const wmr_msg_EncoderSample& in, EncoderSample& out) noexcept;
bool to_cyclonedds(const Pose& in, wmr_msg_Pose& out, Scratch<Pose>&) noexcept;
bool from_cyclonedds(const wmr_msg_Pose& in, Pose& out) noexcept;
bool to_cyclonedds(const GroundTruth& in, wmr_msg_GroundTruth& out, Scratch<GroundTruth>&) noexcept;
bool from_cyclonedds(const wmr_msg_GroundTruth& in, GroundTruth& out) noexcept;
bool to_cyclonedds(const ReferenceSample& in, wmr_msg_ReferenceSample& out,
                   Scratch<ReferenceSample>&) noexcept;
bool from_cyclonedds(const wmr_msg_ReferenceSample& in, ReferenceSample& out) noexcept;
bool to_cyclonedds(const ControlState& in, wmr_msg_ControlState& out,
                   Scratch<ControlState>&) noexcept;
bool from_cyclonedds(const wmr_msg_ControlState& in, ControlState& out) noexcept;
/// `out` points into `scratch` afterwards: keep both until the sample is written.
bool to_cyclonedds(const Task& in, wmr_msg_Task& out, Scratch<Task>& scratch) noexcept;
bool from_cyclonedds(const wmr_msg_Task& in, Task& out) noexcept;
bool to_cyclonedds(const TaskStatus& in, wmr_msg_TaskStatus& out, Scratch<TaskStatus>&) noexcept;
bool from_cyclonedds(const wmr_msg_TaskStatus& in, TaskStatus& out) noexcept;
bool to_cyclonedds(const Clock& in, wmr_msg_Clock& out, Scratch<Clock>&) noexcept;
bool from_cyclonedds(const wmr_msg_Clock& in, Clock& out) noexcept;
bool to_cyclonedds(const RobotStatus& in, wmr_msg_RobotStatus& out, Scratch<RobotStatus>&) noexcept;
bool from_cyclonedds(const wmr_msg_RobotStatus& in, RobotStatus& out) noexcept;

}  // namespace wmr::bus::cyclonedds
