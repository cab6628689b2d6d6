#pragma once
/// @file wmr-planner: the reference trajectory of the current track step
/// (trajectory::make_trajectory) on the bus.
///
/// @system
///   in:  <robot>/task      (Task, QoS `command`)
///        <robot>/clock     (Clock, QoS `command`)
///   out: <robot>/reference (ReferenceSample, QoS `state`)
/// @endsystem
///
/// Lockstep: for each clock{k}, the step in force is the task with the largest start_period ≤ k;
/// if it is a track step, publish reference{seq = k, t = (k − start_period)·T_s} =
/// trajectory->sample(t), tagged with the task's task_id and step. A task that arrives after its
/// clock gets its reference then, so the controller (which waits for the reference of its own
/// step) never uses another step's. Real time: the same on each clock the robot publishes.
/// Ends on an idle task in force, on a signal, or when the clock's writer leaves.

#include "wmr/component/component.hpp"

namespace wmr::planner_app {

int run(component::Context& context);

/// The process's main (wmr-planner, or one thread of wmr-compose): parses `argv` and runs until
/// the end. Exit code as docs/COMPONENTS.md says.
int main(int argc, char** argv);

}  // namespace wmr::planner_app
