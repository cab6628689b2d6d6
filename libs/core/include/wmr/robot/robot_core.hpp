#pragma once
/// @file The robot side of the loop, as the robot process and the in-process runner both run it:
/// the emulator, the radio link both ways, and the command guard — the robot never trusts the
/// network: a command that is non-finite, out of range, out of sequence or too old is refused,
/// and the wheels stop when no valid command arrived for a few periods.
///
/// One period k (t_k = k·T_s): begin_period() reads the encoders and sends the report over the
/// uplink; receive_command() sends the server's answer over the downlink; end_period() runs the
/// inner steps of T_c, applying each command at the first inner step at or after its arrival.

#include <cstdint>
#include <deque>
#include <optional>

#include "wmr/link/radio_link.hpp"
#include "wmr/robot/emulator.hpp"

namespace wmr::robot {

struct CommandGuardConfig {
  double max_wheel_speed_radps = 20.0;  ///< Ω: a faster command is refused, not clamped
  std::uint32_t max_age_periods = 2;    ///< a command answering an older report is stale
  int watchdog_periods = 3;             ///< wheels stop after this many periods without a command
  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kNonFinite,
  kOutOfRange,
  kOutOfSequence,  ///< not newer than the last applied command (a replay)
  kStale,          ///< answers a report more than max_age_periods old
};
std::string_view to_string(CommandVerdict v);

struct GuardCounters {
  std::uint64_t accepted = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t out_of_sequence = 0;
  std::uint64_t stale = 0;
  std::uint64_t watchdog_stops = 0;  ///< periods in which the watchdog stopped the wheels
};

struct RobotCoreConfig {
  EmulatorConfig emulator;
  double period_s = 0.05;
  std::optional<link::RadioLinkConfig> uplink;    ///< none: reports arrive at once
  std::optional<link::RadioLinkConfig> downlink;  ///< none: commands arrive at once
  std::size_t encoder_frame_bytes = 10;
  std::size_t command_frame_bytes = 8;
  CommandGuardConfig guard;
  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

class RobotCore {
 public:
  /// @throws std::invalid_argument if `config` is invalid.
  /// `first_period`: the number of the first period (0 for a new run; a robot process that
  /// replaces another mid-deployment continues the period numbering of the system). The watchdog
  /// counts from its start, and commands are judged against these numbers.
  RobotCore(const RobotCoreConfig& config, const Pose2& initial_pose,
            std::uint32_t first_period = 0);

  /// The report of the period that begins now, and when it reaches the server (none: lost).
  struct Report {
    std::uint32_t period = 0;
    EncoderSample sample;
    std::optional<double> delivered_at_s;
  };
  Report begin_period();

  /// The server's command answering report `seq`, handed to the radio at `sent_at_s`.
  /// Returns false when the radio lost it.
  bool receive_command(std::uint32_t seq, const WheelSpeeds& wheels, double sent_at_s);

  /// The rest of the current period. Afterwards period() is the next one.
  void end_period();

  /// The guard's verdict on a command answering `seq` if it were applied now (pure).
  [[nodiscard]] CommandVerdict judge(std::uint32_t seq, const WheelSpeeds& wheels) const;

  [[nodiscard]] std::uint32_t period() const { return period_; }
  [[nodiscard]] std::uint32_t first_period() const { return first_period_; }
  [[nodiscard]] double time_s() const { return static_cast<double>(period_) * config_.period_s; }
  [[nodiscard]] const EncoderSample& baseline() const { return baseline_; }
  [[nodiscard]] const Emulator& emulator() const { return emulator_; }
  [[nodiscard]] const GuardCounters& counters() const { return counters_; }
  [[nodiscard]] std::uint64_t frames_lost() const;
  [[nodiscard]] const RobotCoreConfig& config() const { return config_; }

 private:
  struct InFlight {
    double arrival_s = 0.0;
    std::uint32_t seq = 0;
    WheelSpeeds wheels;
  };
  RobotCoreConfig config_;
  Emulator emulator_;
  EncoderSample baseline_;
  std::optional<link::RadioLink> uplink_;
  std::optional<link::RadioLink> downlink_;
  std::deque<InFlight> in_flight_;
  GuardCounters counters_;
  std::uint32_t first_period_ = 0;
  std::uint32_t period_ = 0;
  long inner_ = 10;
  double last_command_s_ = 0.0;
  std::optional<std::uint32_t> last_seq_;
};

}  // namespace wmr::robot
