#include "wmr/serial/serial_driver.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "wmr/odometry/odometry.hpp"
#include "wmr/serial/tty.hpp"
#include "wmr/util/format.hpp"

namespace wmr::serial {

namespace {

/// Reads per pump at most (a flooding device cannot keep a pump from returning).
constexpr int kMaxReadsPerPump = 64;
/// seq_distance() above this is an old frame.
constexpr std::uint8_t kMaxSeqAhead = 128;
/// The cycle byte wraps after this many T_c.
constexpr double kCycleWrap = 256.0;

bool finite_pos(double v) {
  return std::isfinite(v) && v > 0.0;
}

void require(bool ok, std::string_view field, double value, std::string_view rule) {
  if (!ok) {
    throw std::invalid_argument("SerialDriverConfig." + std::string(field) + " = " +
                                format_number(value) + ": expected " + std::string(rule));
  }
}

const char* errno_name(int err) {
  switch (err) {
    case EIO:
      return "EIO";
    case ENXIO:
      return "ENXIO";
    case ENODEV:
      return "ENODEV";
    default:
      return nullptr;
  }
}

/// Why a read or write error `err` on `device` takes the link down.
std::string error_reason(const std::string& device, const char* op, int err) {
  if (const char* name = errno_name(err)) {
    return "device " + device + ": hung up (" + name + "): the board or adapter is unplugged";
  }
  return "device " + device + ": " + op + " failed: " + std::generic_category().message(err);
}

}  // namespace

void SerialDriverConfig::validate() const {
  if (device.empty()) {
    throw std::invalid_argument(
        "SerialDriverConfig.device is empty: expected a tty path (e.g. /dev/ttyUSB0)");
  }
  (void)baud_constant(baud);  // names the value and lists the standard rates
  require(finite_pos(backoff_initial_s), "backoff_initial_s", backoff_initial_s,
          "a finite time > 0 s");
  require(finite_pos(backoff_max_s) && backoff_max_s >= backoff_initial_s, "backoff_max_s",
          backoff_max_s,
          "a finite time >= backoff_initial_s (" + format_number(backoff_initial_s) + " s)");
  require(finite_pos(silence_timeout_s), "silence_timeout_s", silence_timeout_s,
          "a finite time > 0 s");
  board.validate();
}

SerialDriver::SerialDriver(const SerialDriverConfig& config, double t_s)
    : config_((config.validate(), config)),
      rad_per_tick_(2.0 * std::numbers::pi / static_cast<double>(config.board.ticks_per_rev)),
      backoff_s_(config.backoff_initial_s) {
  last_rx_s_ = t_s;
  try {
    fd_ = open_tty(config_.device, config_.baud);
  } catch (const std::system_error& e) {
    if (!config_.reconnect) throw;
    status_.state = robot::LinkState::kDown;
    status_.reason = e.what();
    next_open_s_ = t_s + backoff_s_;
    return;
  }
  ever_opened_ = true;
}

SerialDriver::~SerialDriver() {
  close_fd();
}

void SerialDriver::close_fd() noexcept {
  if (fd_ < 0) return;
  // Unsent output would make close() wait for it to drain (up to 30 s on a serial port).
  (void)::tcflush(fd_, TCOFLUSH);
  (void)::close(fd_);
  fd_ = -1;
}

void SerialDriver::try_open(double t_s) {
  try {
    fd_ = open_tty(config_.device, config_.baud);
  } catch (...) {
    backoff_s_ = std::min(2.0 * backoff_s_, config_.backoff_max_s);
    next_open_s_ = t_s + backoff_s_;
    return;
  }
  decoder_.clear();
  last_frame_.reset();
  pending_.reset();
  outage_ = false;
  last_rx_s_ = t_s;  // silence counts from the reopen
  backoff_s_ = config_.backoff_initial_s;
  status_.reason = "device " + config_.device + (ever_opened_ ? ": reopened" : ": opened") +
                   ", waiting for a valid frame";
  if (ever_opened_) ++status_.counters.reconnects;
  ever_opened_ = true;
}

void SerialDriver::go_down(const std::string& why) {
  if (status_.state == robot::LinkState::kUp) ++status_.counters.link_downs;
  status_.state = robot::LinkState::kDown;
  status_.reason = why;
  pending_.reset();
  outage_ = true;
  supersede_unsent();
}

void SerialDriver::lose(const std::string& why, double t_s) {
  go_down(why);
  close_fd();
  out_.clear();  // the rest of a partly written frame
  out_frames_.clear();
  out_started_ = false;
  decoder_.clear();
  next_open_s_ = t_s + backoff_s_;
}

void SerialDriver::pump(double t_s) {
  if (fd_ < 0) {
    if (!config_.reconnect || t_s < next_open_s_) return;
    try_open(t_s);
    if (fd_ < 0) return;
  }
  read_input(t_s);
  if (fd_ >= 0) flush_output(t_s);
  supervise(t_s);
}

void SerialDriver::read_input(double t_s) {
  std::array<std::uint8_t, 256> buf{};
  for (int i = 0; i < kMaxReadsPerPump; ++i) {
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    if (n > 0) {
      const auto got = static_cast<std::size_t>(n);
      status_.counters.bytes_rx += got;
      decoder_.feed(std::span<const std::uint8_t>(buf.data(), got),
                    [&](const link::DecodeEvent& e) { on_event(e, t_s); });
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK) break;  // nothing (more) to read
    const int err = errno;
    status_.counters.resyncs = decoder_.stats().bytes_skipped;
    lose(error_reason(config_.device, "read", err), t_s);
    return;
  }
  status_.counters.resyncs = decoder_.stats().bytes_skipped;

  // A hung-up tty reads as empty (0 bytes): poll() tells the difference.
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return;
  if ((p.revents & POLLHUP) != 0) {
    lose("device " + config_.device + ": hung up (POLLHUP): the board or adapter is unplugged",
         t_s);
  } else if ((p.revents & POLLERR) != 0) {
    lose("device " + config_.device + ": error on the line (POLLERR)", t_s);
  } else if ((p.revents & POLLNVAL) != 0) {
    lose("device " + config_.device + ": descriptor not open (POLLNVAL)", t_s);
  }
}

void SerialDriver::supervise(double t_s) {
  if (fd_ < 0 || t_s - last_rx_s_ <= config_.silence_timeout_s) return;
  std::string why = "device " + config_.device + ": silent for " +
                    format_number(config_.silence_timeout_s) + " s (no valid frame)";
  if (status_.state == robot::LinkState::kUp) {
    go_down(why);
  } else if (status_.reason != why) {
    status_.reason = std::move(why);  // e.g. reopened, and still nothing valid
  }
}

void SerialDriver::on_event(const link::DecodeEvent& e, double t_s) {
  switch (e.status) {
    case link::DecodeStatus::kEncoders:
      on_frame(e.encoders, t_s);
      return;
    case link::DecodeStatus::kBadCrc:
      ++status_.counters.crc_errors;
      return;
    case link::DecodeStatus::kCommand:  // a good frame, but the wrong direction
    case link::DecodeStatus::kBadLength:
    case link::DecodeStatus::kUnknownType:
    case link::DecodeStatus::kBadPayload:
      ++status_.counters.bad_frames;
      return;
  }
}

void SerialDriver::on_frame(const link::EncoderFrame& f, double t_s) {
  const double tc = config_.board.inner_period_s;
  if (!last_frame_) {
    // First frame on this device: the baseline, and board time starts now.
    board_time_s_ = t_s;
    pending_ticks_right_ = 0;
    pending_ticks_left_ = 0;
  } else {
    const double dt = static_cast<double>(link::seq_distance(last_frame_->cycle, f.cycle)) * tc;
    if (outage_) {
      // First frame after a silent spell on the same device: a new baseline, whatever its seq
      // (a board that restarted its numbering is accepted again). The cycle byte is unambiguous
      // only if less than one wrap of it passed.
      board_time_s_ = t_s - last_rx_s_ < kCycleWrap * tc ? board_time_s_ + dt
                                                         : std::max(t_s, board_time_s_ + dt);
      pending_ticks_right_ = 0;
      pending_ticks_left_ = 0;
    } else {
      const std::uint8_t d = link::seq_distance(last_frame_->seq, f.seq);
      if (d == 0 || d > kMaxSeqAhead) {
        ++status_.counters.duplicates;
        return;
      }
      status_.counters.seq_gaps += d - 1U;
      board_time_s_ += dt;
      // Summed frame by frame: exact while each step is below 2^15 ticks.
      pending_ticks_right_ += odometry::counter_delta(last_frame_->ticks_right, f.ticks_right);
      pending_ticks_left_ += odometry::counter_delta(last_frame_->ticks_left, f.ticks_left);
    }
  }
  outage_ = false;
  last_frame_ = f;
  last_rx_s_ = t_s;
  ++status_.counters.frames_rx;
  if (status_.state == robot::LinkState::kDown) {
    status_.state = robot::LinkState::kUp;
    status_.reason.clear();
  }
  robot::DriverReport r;
  r.sample.seq = reports_++;
  r.sample.stamp_s = board_time_s_;
  r.sample.ticks_right = f.ticks_right;
  r.sample.ticks_left = f.ticks_left;
  r.sample.dphi_right_rad = static_cast<double>(pending_ticks_right_) * rad_per_tick_;
  r.sample.dphi_left_rad = static_cast<double>(pending_ticks_left_) * rad_per_tick_;
  r.delivered_at_s = t_s;
  pending_ = r;
}

bool SerialDriver::poll_input(double t_s) {
  pump(t_s);
  return pending_.has_value();
}

void SerialDriver::finish_period(double t_end_s) {
  pump(t_end_s);
}

std::optional<robot::DriverReport> SerialDriver::read(std::uint32_t period, double t_s) {
  (void)period;
  pump(t_s);
  if (!pending_) return std::nullopt;
  const robot::DriverReport r = *pending_;
  pending_.reset();
  pending_ticks_right_ = 0;  // the next report counts from this one
  pending_ticks_left_ = 0;
  return r;
}

void SerialDriver::write(const WheelSpeeds& wheels, double t_s) {
  link::CommandFrame f;
  f.seq = command_seq_++;
  f.level_right = static_cast<std::int16_t>(robot::command_level(config_.board, wheels.right));
  f.level_left = static_cast<std::int16_t>(robot::command_level(config_.board, wheels.left));
  if (fd_ < 0 || status_.state != robot::LinkState::kUp) {
    ++status_.counters.superseded;  // nobody listens: dropped, never queued
    return;
  }
  supersede_unsent();
  const link::EncodedFrame e = link::encode(f);
  const auto bytes = e.view();
  out_.insert(out_.end(), bytes.begin(), bytes.end());
  out_frames_.push_back(bytes.size());
  flush_output(t_s);
}

void SerialDriver::supersede_unsent() {
  const std::size_t keep = out_started_ ? 1 : 0;
  if (out_frames_.size() <= keep) return;
  std::size_t kept_bytes = 0;
  if (keep == 1) kept_bytes = out_frames_.front();
  status_.counters.superseded += out_frames_.size() - keep;
  out_frames_.resize(keep);
  out_.resize(kept_bytes);
}

void SerialDriver::consume_output(std::size_t n) {
  status_.counters.bytes_tx += n;
  out_.erase(out_.begin(), out_.begin() + static_cast<std::ptrdiff_t>(n));
  while (n > 0) {
    std::size_t& front = out_frames_.front();
    const std::size_t take = std::min(n, front);
    front -= take;
    n -= take;
    if (front == 0) {
      out_frames_.erase(out_frames_.begin());
      ++status_.counters.frames_tx;
      out_started_ = false;
    } else {
      out_started_ = true;
    }
  }
}

void SerialDriver::flush_output(double t_s) {
  while (!out_.empty()) {
    const ssize_t n = ::write(fd_, out_.data(), out_.size());
    if (n > 0) {
      consume_output(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK) return;  // the kernel is full
    const int err = errno;
    lose(error_reason(config_.device, "write", err), t_s);
    return;
  }
}

}  // namespace wmr::serial
