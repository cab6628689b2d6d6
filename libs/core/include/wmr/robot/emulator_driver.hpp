#pragma once
/// @file The emulator behind the WheelDriver seam: SuperMARIO's wheel boards (robot::WheelBoard)
/// behind a model of the 4800 bit/s radio in each direction (link::RadioLink). A report is
/// latched at the start of a period and reaches the robot process after the uplink's delay (or
/// is lost); a command is handed to the downlink and applied at the first inner step of T_c at
/// or after its arrival. The modem sends one frame at a time: a command handed over while the
/// previous one is still on the air waits, and a newer one replaces a waiting one (counted in
/// LinkCounters::superseded) — commands are never queued behind each other.

#include <deque>
#include <optional>

#include "wmr/link/radio_link.hpp"
#include "wmr/robot/wheel_board.hpp"
#include "wmr/robot/wheel_driver.hpp"

namespace wmr::robot {

struct EmulatorDriverConfig {
  WheelBoardConfig board;
  std::optional<link::RadioLinkConfig> uplink;    ///< none: reports arrive at once
  std::optional<link::RadioLinkConfig> downlink;  ///< none: commands arrive at once
  std::size_t encoder_frame_bytes = 10;
  std::size_t command_frame_bytes = 8;
  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

class EmulatorDriver final : public WheelDriver {
 public:
  /// @throws std::invalid_argument if `config` is invalid.
  EmulatorDriver(const EmulatorDriverConfig& config, const Pose2& initial_pose);

  [[nodiscard]] std::string_view name() const override { return "emulator"; }
  std::optional<DriverReport> read(std::uint32_t period, double t_s) override;
  void write(const WheelSpeeds& wheels, double t_s) override;
  void finish_period(double t_end_s) override;
  [[nodiscard]] LinkStatus status() const override;
  [[nodiscard]] const Emulator* emulator() const override { return &board_.emulator(); }

  /// The counters every report is counted from (before the first read()).
  [[nodiscard]] const EncoderSample& baseline() const { return baseline_; }
  [[nodiscard]] const WheelBoard& board() const { return board_; }

 private:
  struct InFlight {
    double arrival_s = 0.0;
    WheelSpeeds wheels;
  };
  struct Waiting {
    double handed_s = 0.0;
    WheelSpeeds wheels;
  };
  void send(const WheelSpeeds& wheels, double t_s);
  void flush_waiting(double t_s);

  EmulatorDriverConfig config_;
  WheelBoard board_;
  EncoderSample baseline_;
  std::optional<link::RadioLink> uplink_;
  std::optional<link::RadioLink> downlink_;
  std::deque<InFlight> in_flight_;
  std::optional<Waiting> waiting_;
  LinkCounters counters_;
  double period_start_s_ = 0.0;
};

}  // namespace wmr::robot
