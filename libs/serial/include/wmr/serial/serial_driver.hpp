#pragma once
/// @file The real wheel boards behind the WheelDriver seam (docs/DRIVERS.md): the frames of
/// docs/PROTOCOL.md over a tty (a USB serial adapter to the radio modem, or a pty to wmr-board).
///
/// One command frame per write(); encoder frames are read with link::FrameDecoder (resyncs after
/// garbage) and the newest one since the previous read() is the period's report, its increments
/// counted from the previous good report (16-bit wrap), its stamp from the board's T_c cycle
/// byte. Repeated and old frames (by seq) are refused, missing ones counted as gaps.
///
/// The link is down when the device is missing, hung up (POLLHUP / EIO: unplugged, the board
/// closed its end) or silent for `silence_timeout_s`; then read() gives nothing (the robot
/// process takes the wheels as stopped; the board's own watchdog stops them) and status() says
/// why, naming the device. With `reconnect`, a lost device is reopened with exponential backoff
/// and the link is up again at the next good frame (the first report after an outage counts
/// from itself: no increments across the gap). Never throws after construction.
///
/// Details: a report's increments cover every frame accepted since the report read() last
/// returned (summed frame by frame, so several frames between reads lose no motion);
/// EncoderSample::seq numbers the accepted frames from 0. A report still unread when the link
/// goes down is dropped. The first frame after an outage is accepted whatever its seq (no gaps
/// counted across it). Counters: frames_rx counts accepted frames (not the refused duplicates);
/// reconnects counts reopenings of a device that had been open (not the first open of one that
/// was missing at start); superseded also counts commands dropped while the link is down.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wmr/link/serial_frame.hpp"
#include "wmr/robot/emulator.hpp"
#include "wmr/robot/wheel_driver.hpp"

namespace wmr::serial {

struct SerialDriverConfig {
  std::string device;  ///< e.g. /dev/ttyUSB0, a pty slave, or a symlink to one
  int baud = 4800;     ///< a standard rate (serial::standard_bauds())
  bool reconnect = false;
  double backoff_initial_s = 0.1;   ///< first wait before reopening a lost device
  double backoff_max_s = 2.0;       ///< the wait doubles up to this
  double silence_timeout_s = 0.25;  ///< link down when no good frame arrived for this long
  /// The boards' units: command_level() for the 8-bit commands, ticks_per_rev for the increments,
  /// inner_period_s (T_c) for the cycle byte.
  robot::EmulatorConfig board = robot::make_profile("supermario");
  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

class SerialDriver final : public robot::WheelDriver {
 public:
  /// Opens the device. `t_s`: the caller's time now.
  /// @throws std::invalid_argument for a bad config; std::system_error naming the device when it
  ///         cannot be opened and `reconnect` is off (with `reconnect` the driver starts down).
  SerialDriver(const SerialDriverConfig& config, double t_s);
  ~SerialDriver() override;

  [[nodiscard]] std::string_view name() const override { return "serial"; }
  std::optional<robot::DriverReport> read(std::uint32_t period, double t_s) override;
  void write(const WheelSpeeds& wheels, double t_s) override;
  void finish_period(double t_end_s) override;
  bool poll_input(double t_s) override;
  [[nodiscard]] int wait_fd() const override { return fd_; }
  [[nodiscard]] robot::LinkStatus status() const override { return status_; }

  [[nodiscard]] const SerialDriverConfig& config() const { return config_; }

 private:
  void try_open(double t_s);
  /// Closes the device (unsent output discarded), goes down and schedules the reopen.
  void lose(const std::string& why, double t_s);
  /// Goes down (counting an up → down transition); the next good frame is a new baseline.
  void go_down(const std::string& why);
  void close_fd() noexcept;
  void pump(double t_s);
  void read_input(double t_s);
  void supervise(double t_s);
  void on_event(const link::DecodeEvent& e, double t_s);
  void on_frame(const link::EncoderFrame& f, double t_s);
  /// Discards the queued frames not yet started (superseded); keeps a partly written one.
  void supersede_unsent();
  void flush_output(double t_s);
  void consume_output(std::size_t n);

  SerialDriverConfig config_;
  double rad_per_tick_ = 0.0;
  int fd_ = -1;
  robot::LinkStatus status_;
  link::FrameDecoder decoder_;
  std::vector<std::uint8_t> out_;        ///< bytes not yet handed to the kernel
  std::vector<std::size_t> out_frames_;  ///< bytes of each frame in out_, oldest first
  bool out_started_ = false;             ///< the first frame in out_ is partly written
  std::uint8_t command_seq_ = 0;
  std::optional<link::EncoderFrame> last_frame_;  ///< the previous accepted frame
  bool outage_ = false;  ///< the link went down since last_frame_: the next frame is a baseline
  std::optional<robot::DriverReport> pending_;  ///< the newest report not yet read
  std::int64_t pending_ticks_right_ = 0;        ///< ticks since the report read() last returned
  std::int64_t pending_ticks_left_ = 0;
  std::uint32_t reports_ = 0;  ///< frames accepted (EncoderSample::seq)
  double board_time_s_ = 0.0;  ///< unwrapped from the cycle byte
  double last_rx_s_ = 0.0;     ///< time of the newest good frame (or of the open)
  double next_open_s_ = 0.0;
  double backoff_s_ = 0.0;
  bool ever_opened_ = false;
};

}  // namespace wmr::serial
