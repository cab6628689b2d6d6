#pragma once
/// @file SuperMARIO's wheel boards as firmware (docs/PROTOCOL.md, "What the boards must do"): the
/// emulated wheels (robot::Emulator: PID at T_c, 8-bit commands, 16-bit counters) plus what a
/// board must do on its own — hold the last good command, stop the wheels when no valid command
/// came for `watchdog_s` (the board's watchdog, independent of the robot process's), count its
/// T_c cycles, and latch the encoder counters for a report. One copy of the physics: the
/// in-process emulator driver (robot::EmulatorDriver) and the `wmr-board` program both run this.
/// Board time is the emulator's (inner steps × T_c); nothing here reads a clock.

#include <cstdint>

#include "wmr/link/serial_frame.hpp"
#include "wmr/robot/emulator.hpp"

namespace wmr::robot {

struct WheelBoardConfig {
  EmulatorConfig emulator;
  /// The board stops its wheels when the last valid command is this old (0: no watchdog), s.
  double watchdog_s = 0.15;
  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

struct WheelBoardCounters {
  std::uint64_t commands = 0;        ///< commands applied
  std::uint64_t watchdog_trips = 0;  ///< times the watchdog stopped wheels that had a command
  std::uint64_t reports = 0;         ///< reports latched
};

class WheelBoard {
 public:
  /// @throws std::invalid_argument if `config` is invalid.
  WheelBoard(const WheelBoardConfig& config, const Pose2& initial_pose);

  /// A valid command arrived now (board time): held until the next one.
  void command(const WheelSpeeds& wheels) noexcept;
  /// A command frame's 8-bit levels (robot::level_speed) arrived now.
  void command(const link::CommandFrame& frame) noexcept;

  /// One inner step of T_c; first the watchdog stops the wheels if the last command is too old.
  void step_inner() noexcept;

  /// Latches the counters for a report (increments since the previous one; stamp = board time).
  EncoderSample latch() noexcept;
  /// The same report as the frame the board sends (`seq` is the board's own frame counter).
  link::EncoderFrame latch_frame() noexcept;

  /// T_c cycles since power-on.
  [[nodiscard]] std::uint64_t cycles() const { return cycles_; }
  [[nodiscard]] double time_s() const;
  [[nodiscard]] bool watchdog_stopped() const { return watchdog_stopped_; }
  [[nodiscard]] const WheelBoardCounters& counters() const { return counters_; }
  [[nodiscard]] const Emulator& emulator() const { return emulator_; }
  [[nodiscard]] const WheelBoardConfig& config() const { return config_; }

 private:
  WheelBoardConfig config_;
  Emulator emulator_;
  WheelBoardCounters counters_;
  std::uint64_t cycles_ = 0;
  std::uint64_t last_command_cycle_ = 0;
  std::uint64_t watchdog_cycles_ = 0;  ///< 0: off
  bool watchdog_stopped_ = false;
  std::uint8_t frame_seq_ = 0;
};

}  // namespace wmr::robot
