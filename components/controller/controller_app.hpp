#pragma once
/// @file wmr-controller: the controller server — one task::StepExecutor (law + command path +
/// end condition) per robot; `--robot` may repeat, each robot with its own topics and thread.
///
/// @system  (per robot)
///   in:  <robot>/task      (Task, QoS `command`)
///        <robot>/clock     (Clock, QoS `command`)
///        <robot>/pose      (Pose, QoS `state`)
///        <robot>/reference (ReferenceSample, QoS `state`)
///   out: <robot>/wheel_cmd     (WheelCommand; QoS `lockstep` in lockstep, `radio` in real time)
///        <robot>/control_state (ControlState, QoS `telemetry`)
///        <robot>/task_status   (TaskStatus, QoS `command`, source "controller")
/// @endsystem
///
/// Lockstep (docs/COMPONENTS.md), clocks strictly in order; for clock{k}: if no step runs (none
/// yet, or the last ended at e < k), wait for the task with start_period = k — an idle one ends
/// the run — and start it on the last pose and velocity (a refusal → task_status FAILED with the
/// law's message, zero commands). If measured, wait for pose{k} (and, for a track step, the
/// planner's reference{k} of this step), run executor.period() and publish wheel_cmd{k} and
/// control_state{k}; an unmeasured period runs executor.period() without a command. When the
/// period ends the step: task_status{SUCCEEDED|FAILED, period = k, message = ended_by}.
/// Real time: a step on each new pose with the newest reference; overruns counted.

#include <string>

#include "wmr/component/component.hpp"

namespace wmr::controller_app {

struct ControllerOptions {
  Pose2 initial_pose;             ///< the start pose if no pose arrived before the first step
  double input_timeout_s = 10.0;  ///< lockstep: give up when an input does not come (0: never)
};

int run(component::Context& context, const ControllerOptions& options);

/// The process's main (wmr-controller, or one thread of wmr-compose): parses `argv` and runs until
/// the end. Exit code as docs/COMPONENTS.md says.
int main(int argc, char** argv);

}  // namespace wmr::controller_app
