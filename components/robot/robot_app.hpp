#pragma once
/// @file wmr-robot: the robot side of the loop (robot::RobotCore: the command guard and watchdog in
/// front of a wheel driver — the emulator behind its radio model, or the serial driver to real
/// boards: docs/DRIVERS.md) on the bus.
///
/// @system
///   in:  <robot>/wheel_cmd  (WheelCommand; QoS `lockstep` in lockstep, `radio` in real time)
///        <robot>/task       (Task, QoS `command`: only to see the idle task that ends the run)
///        <robot>/emergency_stop (EmergencyStop, QoS `state`, latched: while engaged the wheels
///                              get zero and every command is refused, from the period it is
///                              seen in; checked at the start of every period and before every
///                              command)
///   out: <robot>/clock        (Clock, QoS `command`: the time source in lockstep)
///        <robot>/encoders     (EncoderSample; QoS `lockstep` / `radio`)
///        <robot>/ground_truth (GroundTruth, QoS `telemetry`; the emulator only)
///        <robot>/robot_status (RobotStatus, QoS `state`: the guard's and the link's counters,
///                              "link down" and why; about once a second and at each change)
/// @endsystem
///
/// Lockstep (docs/COMPONENTS.md): for k = 0, 1, …: begin_period(); publish clock{k, measured},
/// encoders{k} if delivered and ground_truth{k}; if delivered wait for wheel_cmd{k} and
/// receive_command(); end_period(). Stops at an idle task with start_period ≤ k, or on a signal.
/// Real time: the same at 20 Hz on absolute deadlines; every command that arrives within half a
/// period is handed to the core (the guard judges each), and the wait ends as soon as the answer
/// to the period's report (wheel_cmd{k}) is in. The robot measures, on its monotonic clock, the
/// sense-to-actuate latency (encoders{k} written → wheel_cmd{k} handed to the core; the emulated
/// radio's delay is not in it) and its wake-up jitter (wake-up − absolute deadline).
/// `--resume` (real time): a robot process that replaces another one continues the system's
/// period numbering after the last `pose` of the odometry. `--report FILE`: the counters and
/// those measurements as JSON at exit.

#include <cstdint>
#include <string>

#include "wmr/component/component.hpp"

namespace wmr::robot_app {

struct RobotOptions {
  std::string driver = "emulator";  ///< emulator, or serial (the boards on --device)
  std::string device;               ///< serial: the tty (e.g. /dev/ttyUSB0, a wmr-board pty)
  int baud = 4800;                  ///< serial: a standard rate
  bool reconnect = false;           ///< serial: reopen a lost device with backoff
  double silence_timeout_s = 0.25;  ///< serial: link down after this long without a frame
  Pose2 initial_pose;
  int wait_clock_readers = 3;  ///< clock readers matched before period 0 (lockstep, --wait-readers)
  int wait_encoder_readers =
      1;  ///< encoder readers matched before period 0 (lockstep, --wait-readers)
  /// Real time: wait for those readers and a wheel_cmd writer before period 0, as lockstep does
  /// (tests and deployments that must not lose the first periods to discovery).
  bool wait_readers = false;
  double match_timeout_s = 30.0;  ///< give up waiting for the readers after this
  /// Lockstep: give up when a wheel command does not come for this long (0: wait forever).
  double command_timeout_s = 10.0;
  std::uint32_t max_periods = 0;  ///< stop after this many periods (0: no limit)
  /// Real time: stop this many periods after the first accepted command (0: no limit).
  std::uint32_t max_served_periods = 0;
  /// Real time: continue after the newest `<robot>/pose` (a robot process replacing another).
  bool resume = false;
  std::string report_file;  ///< written at exit (JSON) when not empty
  /// Real time: also every this many seconds while it runs, with the latencies of that window
  /// (`window`), for long runs (tools/bench/soak.sh). 0: only at exit.
  double report_every_s = 0.0;
};

/// Empty if `driver` is available in this build, else why not (listing those that are).
std::string check_driver(const std::string& driver);

/// Runs the robot process. Returns the exit code.
/// @throws std::invalid_argument for an unknown driver or a bad configuration.
int run(component::Context& context, RobotOptions options);

/// The process's main (wmr-robot, or one thread of wmr-compose): parses `argv` and runs until
/// the end. Exit code as docs/COMPONENTS.md says.
int main(int argc, char** argv);

}  // namespace wmr::robot_app
