#pragma once
/// @file Conversions between the core types (libs/core) and the bus messages (wmr/bus): plain
/// functions, no DDS. Every process converts through here, so that a lockstep run carries exactly
/// the doubles the in-process runner computes.

#include <cstdint>
#include <string_view>

#include "wmr/bus/messages.hpp"
#include "wmr/control/controller.hpp"
#include "wmr/kinematics/types.hpp"
#include "wmr/robot/encoder_sample.hpp"
#include "wmr/robot/robot_core.hpp"
#include "wmr/robot/wheel_driver.hpp"
#include "wmr/task/executor.hpp"
#include "wmr/task/plan.hpp"
#include "wmr/trajectory/reference.hpp"

namespace wmr::component {

/// Where a task message comes from and where it sits in its plan.
struct TaskHeader {
  std::string_view robot = "mario";
  std::uint32_t task_id = 1;
  std::uint32_t step = 0;
  std::uint32_t steps_total = 1;
  std::uint32_t start_period = 0;
};

/// A plan step as a task message. on_failure is the supervisor's and is not sent.
/// @throws std::invalid_argument for a name longer than 32 characters (law, label, parameter,
///         path, timing), more than 32 law parameters, more than 16 trajectory parameters or more
///         than 64 way points.
bus::Task to_message(const task::PlanStep& step, const TaskHeader& header);

/// An idle task (the end of a plan): the controller stops, the robot stops at start_period.
bus::Task idle_task(const TaskHeader& header);

/// A task message as a plan step (kind track, posture or wait).
/// @throws std::invalid_argument for an idle task or a kind out of range, too many parameters,
///         a duplicate parameter name or a non-positive timeout_s.
task::PlanStep to_plan_step(const bus::Task& message);

/// An encoder report as a message; stamp_ns = round(stamp_s · 1e9).
bus::EncoderSample to_message(const robot::EncoderSample& sample, std::string_view robot);

/// A message as an encoder report. `tick_s` > 0: the stamps lie on the grid of the emulator's
/// inner period T_c (lockstep), and stamp_s = round(stamp_ns / T_c) · T_c gives back exactly the
/// emulator's double; `tick_s` = 0: stamp_s = stamp_ns · 1e-9 (real time).
robot::EncoderSample from_message(const bus::EncoderSample& message, double tick_s);

/// The odometry estimate as a pose message.
bus::Pose to_pose_message(std::string_view robot, std::uint32_t seq, std::int64_t stamp_ns,
                          const Pose2& pose, const Twist2& velocity);
Pose2 pose_of(const bus::Pose& message);
Twist2 velocity_of(const bus::Pose& message);

/// The emulator's true pose and twist as a ground-truth message.
bus::GroundTruth to_ground_truth(std::string_view robot, std::uint32_t seq, std::int64_t stamp_ns,
                                 const Pose2& pose, const Twist2& twist);

/// The robot's status: the guard's counters and the driver's link (a reason longer than the
/// message's 128 characters is cut; so is a device path beyond 64). The emergency stop's fields
/// (estop_engaged, estop_period, estop_source) are the robot process's to fill.
bus::RobotStatus to_status(std::string_view robot, std::uint32_t seq, std::uint32_t period,
                           std::int64_t stamp_ns, std::string_view driver, std::string_view device,
                           const robot::GuardCounters& guard, const robot::LinkStatus& link);

/// A reference sample as a message and back (every double kept).
bus::ReferenceSample to_message(const ReferenceSample& reference, std::string_view robot,
                                std::uint32_t seq, std::int64_t stamp_ns, std::uint32_t task_id);
ReferenceSample from_message(const bus::ReferenceSample& message);

/// The wheel speeds of a controller output as a wheel command.
bus::WheelCommand to_wheel_command(std::string_view robot, std::uint32_t seq, std::int64_t stamp_ns,
                                   const WheelSpeeds& wheels);
WheelSpeeds wheels_of(const bus::WheelCommand& message);

/// A controller step as telemetry: law internals, nominal command, σ and the saturation flags, the
/// command after σ-scaling and after the filter (the one sent), and the reference the law was
/// given with its task time — everything `wmr run`'s report is built from.
bus::ControlState to_control_state(std::string_view robot, std::uint32_t seq, std::int64_t stamp_ns,
                                   std::uint32_t task_id, std::string_view law,
                                   const task::PeriodOutput& period, std::uint32_t overruns);

/// k · T_s in ns (lockstep stamps).
std::int64_t period_stamp_ns(std::uint64_t period, double period_s);

}  // namespace wmr::component
