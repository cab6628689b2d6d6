#pragma once
/// @file wmr-odometry: dead reckoning (odometry::Odometry, Sec. 4.3) on the bus.
///
/// @system
///   in:  <robot>/encoders (EncoderSample; QoS `lockstep` in lockstep, `radio` in real time)
///   out: <robot>/pose     (Pose, QoS `state`: x, y, θ and the estimated v, ω)
/// @endsystem
///
/// The first sample is the baseline (reset(initial_pose, sample), no update); each later one is
/// update(sample, dt = stamp difference); every sample k gives pose{seq = k}. Runs until a signal,
/// or until the robot's encoder writer leaves.

#include <string>

#include "wmr/component/component.hpp"
#include "wmr/robot/encoder_sample.hpp"

namespace wmr::odometry_app {

struct OdometryOptions {
  Pose2 initial_pose;
  /// --state-file PATH: the newest estimate and its encoder sample, replaced (write + rename) at
  /// every pose. A restarted odometry (WMR_RESTART, real time) goes on from it: the encoder ticks
  /// since that sample are integrated, nothing is lost (docs/RELIABILITY.md).
  std::string state_file;
};

/// The state a restarted odometry goes on from (OdometryOptions::state_file).
struct OdometryState {
  robot::EncoderSample sample;
  Pose2 pose;
};
/// One line: "wmr-odometry-state/1 seq stamp_s ticks_right ticks_left x y theta".
std::string to_text(const OdometryState& s);
/// @throws std::invalid_argument naming `what` and the expected format.
OdometryState parse_state(const std::string& text, const std::string& what);

int run(component::Context& context, const OdometryOptions& options);

/// The process's main (wmr-odometry, or one thread of wmr-compose): parses `argv` and runs until
/// the end. Exit code as docs/COMPONENTS.md says.
int main(int argc, char** argv);

}  // namespace wmr::odometry_app
