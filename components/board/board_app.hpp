#pragma once
/// @file wmr-board: SuperMARIO's wheel boards and their radio modem as a program of its own,
/// speaking the frames of docs/PROTOCOL.md on a tty (a pty pair by default, or an existing
/// device). Not a DDS process: the robot process's serial driver talks to it as to the real boards.
///
/// Real time (default): robot::WheelBoard (the in-process emulator's physics and the board's own
/// watchdog) clocked by CLOCK_MONOTONIC absolute deadlines: one inner step every T_c, one encoder
/// report latched every period and sent byte by byte at the baud rate (a pty has no rate of its
/// own); received bytes are released to the decoder as if they had crossed the wire, a valid
/// command frame is applied at the next inner step. Faults for tests: lost bytes, flipped bits,
/// noise bursts, a dead radio, a reboot, an unplugged pty.
///
/// Lockstep (--lockstep): clocked by frames. The board runs robot::EmulatorDriver (the in-process
/// emulator's own code path with the profile's radio model, losses off): per period one report
/// frame out, then exactly one valid command frame in, so that a serial lockstep run equals the
/// in-process simulator bit for bit.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/kinematics/types.hpp"
#include "wmr/sim/runner.hpp"

namespace wmr::board_app {

/// Faults for tests; all off by default. Times are seconds since the start.
struct Faults {
  double drop_bytes = 0.0;    ///< probability that a byte sent or received is lost
  double flip_bits = 0.0;     ///< probability that a byte sent gets one random bit flipped
  double noise_bursts = 0.0;  ///< bursts a second of 3–12 random bytes in the outgoing stream
  std::optional<double> dead_at_s;    ///< the radio is dead from here ...
  double dead_for_s = 0.0;            ///< ... for this long: nothing sent, everything received lost
  std::optional<double> reboot_at_s;  ///< the board reboots (new board at the true pose)
  std::optional<double> unplug_at_s;  ///< pty mode: the master is closed from here ...
  double unplug_for_s = 0.0;          ///< ... for this long, then a new pty is made
  std::uint64_t seed = 1;
  [[nodiscard]] bool any() const {
    return drop_bytes > 0.0 || flip_bits > 0.0 || noise_bursts > 0.0 || dead_at_s || reboot_at_s ||
           unplug_at_s;
  }
};

struct BoardOptions {
  std::string link;    ///< pty mode: a symlink kept pointing at the slave ("" = none)
  std::string device;  ///< an existing tty instead of a pty ("" = make a pty)
  int baud = 4800;
  std::string profile = "supermario";
  std::uint64_t seed = 1;
  /// --set key=value: the run configuration of the components (config::build_run_config), so the
  /// board's model is the one the in-process emulator would run (robot.*, radio.*, period_s).
  std::vector<std::string> sets;
  Pose2 initial_pose;
  double watchdog_s = 0.15;  ///< the board's watchdog, 3 periods (0: off)
  double period_s = 0.0;     ///< control period, a multiple of T_c (0: the run config's, 0.05 s)
  bool lockstep = false;
  std::string trace;          ///< JSON Lines file, one object per period ("" = none)
  double exit_after_s = 0.0;  ///< 0: run until SIGINT/SIGTERM
  Faults faults;
};

/// The run configuration of `options` (profile, seed, --set), period_s filled in.
/// @throws std::invalid_argument naming the bad setting.
sim::RunConfig run_config(const BoardOptions& options);

/// @throws std::invalid_argument naming the option, the bad value and what was expected.
void validate(const BoardOptions& options);

/// Runs the board until --exit-after, SIGINT or SIGTERM; returns the exit code (0).
/// @throws std::invalid_argument for bad options, std::system_error when the tty cannot be made
///         or opened.
int run(const BoardOptions& options);

}  // namespace wmr::board_app
