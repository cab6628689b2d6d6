#pragma once
/// @file The robot side of the loop, as the robot process and the in-process runner both run it:
/// the command guard and the watchdog in front of a wheel driver (robot::WheelDriver: the
/// emulator behind its radio model, or the serial driver to real boards). The robot never trusts
/// the network: a command that is non-finite, out of range, out of sequence or too old is
/// refused, and the wheels are stopped when no valid command came for `watchdog_periods`.
///
/// One period k (t_k = k·T_s): begin_period() reads the driver's newest report;
/// receive_command() judges a command of the server and hands an accepted one to the driver at
/// once; end_period() sends the wheels one command if none was accepted in the period — the held
/// last command, or a stop once the watchdog has run out — so that the boards get one frame
/// every period (their own watchdog stops them when frames stop coming), then lets the driver
/// finish the period (the emulator runs its inner steps of T_c, applying each command at the
/// first inner step at or after its arrival).
///
/// Between the guard and the driver, a robot::WheelLimiter holds every command handed to the
/// driver to the configured wheel acceleration and jerk (counted in GuardCounters::limited when
/// it acts). In front of everything, the emergency stop: while engaged (set_emergency_stop(),
/// called at the start of a period, before begin_period()) the driver gets zero every period and
/// every command is refused as kEstopped; safety stops (emergency stop, watchdog) bypass the
/// limiter.

#include <cstdint>
#include <memory>
#include <optional>

#include "wmr/link/radio_link.hpp"
#include "wmr/robot/emulator.hpp"
#include "wmr/robot/wheel_driver.hpp"
#include "wmr/robot/wheel_limiter.hpp"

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
  kEstopped,       ///< the emergency stop is engaged: nothing moves the wheels
};
std::string_view to_string(CommandVerdict v);

struct GuardCounters {
  std::uint64_t accepted = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t out_of_sequence = 0;
  std::uint64_t stale = 0;
  std::uint64_t watchdog_stops = 0;  ///< periods in which the watchdog stopped the wheels
  std::uint64_t estopped = 0;        ///< commands refused while the emergency stop was engaged
  std::uint64_t limited = 0;         ///< periods in which the wheel limiter changed the command
};

struct RobotCoreConfig {
  /// The robot (emulator driver) or the boards' units (serial driver: command levels, ticks).
  EmulatorConfig emulator;
  double period_s = 0.05;
  std::optional<link::RadioLinkConfig> uplink;    ///< none: reports arrive at once
  std::optional<link::RadioLinkConfig> downlink;  ///< none: commands arrive at once
  std::size_t encoder_frame_bytes = 10;
  std::size_t command_frame_bytes = 8;
  /// The emulated boards' own watchdog (robot::WheelBoardConfig::watchdog_s), s.
  double board_watchdog_s = 0.15;
  CommandGuardConfig guard;
  /// Wheel acceleration and jerk limits between the guard and the driver.
  WheelLimiterConfig limiter;
  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

class RobotCore {
 public:
  /// @throws std::invalid_argument if `config` is invalid.
  /// `first_period`: the number of the first period (0 for a new run; a robot process that
  /// replaces another mid-deployment continues the period numbering of the system). The watchdog
  /// counts from its start, and commands are judged against these numbers.
  /// The emulator driver (robot::EmulatorDriver) built from `config`, starting at `initial_pose`.
  RobotCore(const RobotCoreConfig& config, const Pose2& initial_pose,
            std::uint32_t first_period = 0);
  /// Any driver (`config.emulator` gives the boards' units; its radio fields are unused).
  RobotCore(std::unique_ptr<WheelDriver> driver, const RobotCoreConfig& config,
            std::uint32_t first_period = 0);

  /// The report of the period that begins now, and when it reaches the server (none: lost or,
  /// with a real driver, not arrived).
  struct Report {
    std::uint32_t period = 0;
    EncoderSample sample;
    std::optional<double> delivered_at_s;
  };
  /// `now_s`: the driver's time base (default: the period's time k·T_s, as the emulator runs;
  /// a hardware driver is given the caller's monotonic clock).
  /// The boards' clock sets the period: a report stamped n periods after the previous report
  /// belongs to that report's period + n. When the caller fell behind (the boards latched
  /// reports it never read, e.g. the process was descheduled), the periods in between are
  /// skipped — no frame is sent for them, the watchdog counts them, periods_skipped() too — so the
  /// system's period number k keeps naming the same instant as the boards' (the emulator's
  /// stamps are k·T_s: it never skips).
  Report begin_period(std::optional<double> now_s = std::nullopt);

  /// The server's command answering report `seq`, received at `sent_at_s`: judged by the guard
  /// now, and if accepted handed to the driver at once.
  CommandVerdict receive_command(std::uint32_t seq, const WheelSpeeds& wheels, double sent_at_s);

  /// The rest of the current period (see the file comment). Afterwards period() is the next one.
  /// `now_s`: as in begin_period() (default: the next period's time).
  void end_period(std::optional<double> now_s = std::nullopt);

  /// The emergency stop. Engaged: from this period on (call it before begin_period()) the driver
  /// gets zero each period and every command is refused (kEstopped, counted in `estopped`).
  /// Released: commands are judged again; the watchdog counts from this period and the limiter
  /// starts from rest, so the wheels speed up from zero within its limits.
  void set_emergency_stop(bool engaged);
  [[nodiscard]] bool emergency_stopped() const { return estop_.has_value(); }
  /// The period from which the current emergency stop holds (none: not engaged).
  [[nodiscard]] std::optional<std::uint32_t> emergency_stop_period() const { return estop_; }

  /// The guard's verdict on a command answering `seq` if it were applied now (pure).
  [[nodiscard]] CommandVerdict judge(std::uint32_t seq, const WheelSpeeds& wheels) const;

  [[nodiscard]] std::uint32_t period() const { return period_; }
  [[nodiscard]] std::uint32_t first_period() const { return first_period_; }
  [[nodiscard]] double time_s() const { return static_cast<double>(period_) * config_.period_s; }
  /// The emulator driver's first reading (what odometry starts from); zero for other drivers.
  [[nodiscard]] const EncoderSample& baseline() const { return baseline_; }
  /// The emulated robot. @throws std::logic_error when the driver is real hardware.
  [[nodiscard]] const Emulator& emulator() const;
  [[nodiscard]] const WheelDriver& driver() const { return *driver_; }
  [[nodiscard]] WheelDriver& driver() { return *driver_; }
  [[nodiscard]] const GuardCounters& counters() const { return counters_; }
  [[nodiscard]] const WheelLimiter& limiter() const { return limiter_; }
  [[nodiscard]] std::uint64_t frames_lost() const;
  /// Periods skipped to follow the boards' clock (see begin_period()).
  [[nodiscard]] std::uint64_t periods_skipped() const { return skipped_; }
  /// True when the watchdog stopped the wheels in the last period.
  [[nodiscard]] bool watchdog_stopped() const { return watchdog_stopped_; }
  [[nodiscard]] const RobotCoreConfig& config() const { return config_; }

 private:
  /// The limiter's command for `wheels`, written to the driver at `at_s`.
  void hand_to_driver(const WheelSpeeds& wheels, double at_s);

  RobotCoreConfig config_;
  std::unique_ptr<WheelDriver> driver_;
  EncoderSample baseline_;
  GuardCounters counters_;
  WheelLimiter limiter_;
  std::optional<std::uint32_t> estop_;  ///< engaged since this period
  std::uint32_t first_period_ = 0;
  std::uint32_t period_ = 0;
  std::optional<std::uint32_t> last_seq_;
  std::uint32_t last_accepted_period_ = 0;  ///< the watchdog counts from here
  WheelSpeeds held_;                        ///< the last accepted command
  bool commanded_ = false;                  ///< a command was handed over this period
  bool watchdog_stopped_ = false;
  double hand_over_s_ = 0.0;  ///< when this period's report reached the server
  struct LastReport {
    std::uint32_t period = 0;
    double stamp_s = 0.0;
  };
  std::optional<LastReport> last_report_;
  std::uint64_t skipped_ = 0;
};

}  // namespace wmr::robot
