#pragma once
/// @file The seam between the robot process and the wheels (docs/DRIVERS.md): the robot process
/// drives a WheelDriver once a control period — read the newest encoder report, hand over the
/// guard's command, let the period pass — and never knows which driver it has. Implementations:
/// robot::EmulatorDriver (the SuperMARIO model behind the radio model, this library) and
/// serial::SerialDriver (the real wheel boards over a tty, libs/serial). The command guard, the
/// watchdog and the period loop stay in front of every driver (robot::RobotCore).
///
/// No clock of its own: every call is given the caller's time, in seconds on the caller's time
/// base (simulated time in lockstep, the monotonic clock in real time). No call throws.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "wmr/kinematics/types.hpp"
#include "wmr/robot/encoder_sample.hpp"

namespace wmr::robot {

class Emulator;

enum class LinkState : std::uint8_t {
  kUp,    ///< reports arrive
  kDown,  ///< device missing, unplugged or silent: the wheels are taken as stopped
};
std::string_view to_string(LinkState s);

/// What a driver counts about its link. The emulator fills what its radio model knows.
struct LinkCounters {
  std::uint64_t frames_rx = 0;    ///< good encoder frames received
  std::uint64_t frames_tx = 0;    ///< command frames handed to the link
  std::uint64_t bytes_rx = 0;     ///< bytes read from the link
  std::uint64_t bytes_tx = 0;     ///< bytes written to the link
  std::uint64_t crc_errors = 0;   ///< candidates refused for their CRC
  std::uint64_t bad_frames = 0;   ///< candidates refused otherwise (type, length, payload, kind)
  std::uint64_t resyncs = 0;      ///< bytes skipped while looking for a sync byte
  std::uint64_t seq_gaps = 0;     ///< encoder frames missing, by their sequence numbers
  std::uint64_t duplicates = 0;   ///< repeated or old encoder frames refused
  std::uint64_t frames_lost = 0;  ///< frames the radio model lost, both ways (emulator only)
  std::uint64_t superseded = 0;   ///< command frames replaced by a newer one before sending
  std::uint64_t link_downs = 0;   ///< transitions up → down
  std::uint64_t reconnects = 0;   ///< device reopened after it was lost
};

struct LinkStatus {
  LinkState state = LinkState::kUp;
  std::string reason;  ///< why the link is down, naming the device ("" while up)
  LinkCounters counters;
};

/// One encoder report as the robot process receives it.
struct DriverReport {
  EncoderSample sample;         ///< raw counters, increments since the previous report, stamp
  double delivered_at_s = 0.0;  ///< when it reached the robot process (caller's time base)
};

class WheelDriver {
 public:
  virtual ~WheelDriver() = default;
  WheelDriver() = default;
  WheelDriver(const WheelDriver&) = delete;
  WheelDriver& operator=(const WheelDriver&) = delete;

  /// "emulator" or "serial".
  [[nodiscard]] virtual std::string_view name() const = 0;

  /// Period `period` begins at `t_s`: the newest encoder report received since the previous
  /// call, or nothing (lost on the radio, not yet arrived, link down).
  virtual std::optional<DriverReport> read(std::uint32_t period, double t_s) = 0;

  /// Hands the wheels one command at `t_s` (wheel speeds in rad/s, already judged by the guard).
  virtual void write(const WheelSpeeds& wheels, double t_s) = 0;

  /// The rest of the period passes, up to `t_end_s` (the emulator runs its inner steps; a
  /// serial driver moves pending bytes and watches its link).
  virtual void finish_period(double t_end_s) = 0;

  /// Real time, hardware-timed drivers: takes the bytes that arrived by `t_s` and says whether a
  /// report is waiting for read(). The emulator's report is always there (true).
  virtual bool poll_input(double t_s) {
    (void)t_s;
    return true;
  }
  /// A file descriptor that becomes readable when input arrives (for poll()), or −1.
  [[nodiscard]] virtual int wait_fd() const { return -1; }

  [[nodiscard]] virtual LinkStatus status() const = 0;

  /// The emulated robot behind the driver (its true pose), or nullptr for real hardware.
  [[nodiscard]] virtual const Emulator* emulator() const { return nullptr; }
};

}  // namespace wmr::robot
