#include "board_app.hpp"

#include <poll.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <deque>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "wmr/config/run_settings.hpp"
#include "wmr/link/serial_frame.hpp"
#include "wmr/robot/emulator_driver.hpp"
#include "wmr/robot/wheel_board.hpp"
#include "wmr/serial/tty.hpp"
#include "wmr/sim/runner.hpp"

namespace wmr::board_app {

namespace {

using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Bytes the modem's receive buffer holds before it drops what arrives (about 0.5 s at 4800).
constexpr std::size_t kRxBufferBytes = 256;
/// A lost device (--device) is reopened this often.
constexpr double kReopenEveryS = 0.5;
/// With the watchdog off, the sequence history of the commands is forgotten after this silence.
constexpr double kSeqForgetDefaultS = 0.25;

// ---------------------------------------------------------------------------------------------
// Time, signals, logging

/// CLOCK_MONOTONIC in seconds (the same clock as std::chrono::steady_clock on Linux), so that
/// another process on the host can compare the trace's times with its own.
double now_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

timespec to_timespec(double seconds) {
  seconds = std::max(seconds, 0.0);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(seconds);
  ts.tv_nsec = static_cast<long>((seconds - static_cast<double>(ts.tv_sec)) * 1e9);
  if (ts.tv_nsec >= 1000000000L) ts.tv_nsec = 999999999L;
  return ts;
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) {
  g_stop = 1;
}

/// SIGINT and SIGTERM are blocked except inside ppoll(), so a signal can never slip in between
/// the check of the stop flag and the wait.
class Signals {
 public:
  Signals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    ::sigprocmask(SIG_BLOCK, &block, &old_);
    wait_mask_ = old_;
    sigdelset(&wait_mask_, SIGINT);
    sigdelset(&wait_mask_, SIGTERM);
  }
  ~Signals() { ::sigprocmask(SIG_SETMASK, &old_, nullptr); }
  Signals(const Signals&) = delete;
  Signals& operator=(const Signals&) = delete;
  [[nodiscard]] const sigset_t* wait_mask() const { return &wait_mask_; }

 private:
  sigset_t old_{};
  sigset_t wait_mask_{};
};

double g_log_t0 = 0.0;

void log(const std::string& line) {
  std::fprintf(stderr, "wmr-board [%8.3f s] %s\n", now_s() - g_log_t0, line.c_str());
  std::fflush(stderr);
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string pose_text(const Pose2& p) {
  return num(p.x) + "," + num(p.y) + "," + num(p.theta);
}

// ---------------------------------------------------------------------------------------------
// Fault randomness

/// splitmix64: small, seeded, deterministic.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  bool chance(double p) { return p > 0.0 && uniform() < p; }
  unsigned below(unsigned n) { return static_cast<unsigned>(next() % n); }
  double exponential(double rate) { return -std::log(1.0 - uniform()) / rate; }

 private:
  std::uint64_t state_;
};

// ---------------------------------------------------------------------------------------------
// The tty

/// The board's end of the line: the master of a pty pair (the driver opens the slave), or an
/// existing device. The pty's own slave descriptor is closed at once: whether a driver has the
/// slave open is then seen on the master (EIO / POLLHUP while nobody has it), so bytes are not
/// stored in the slave's buffer for a driver that comes later, and the driver's closing and
/// reopening are noticed.
class Endpoint {
 public:
  enum class Io { kOk, kFull, kHangup };

  explicit Endpoint(const BoardOptions& o) : o_(o) {}
  ~Endpoint() {
    close();
    if (link_made_) (void)::unlink(o_.link.c_str());
  }
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  [[nodiscard]] bool pty_mode() const { return o_.device.empty(); }
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  [[nodiscard]] int fd() const { return fd_; }
  /// A driver has the other end (always true for an open device).
  [[nodiscard]] bool peer() const { return fd_ >= 0 && peer_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  /// pty: a new pair, announced on stdout, the --link symlink pointed at it. device: opened.
  /// @throws std::system_error.
  void open() {
    if (pty_mode()) {
      serial::Pty p = serial::open_pty(o_.baud);
      ::close(p.slave_fd);
      fd_ = p.master_fd;
      path_ = p.slave_path;
      peer_ = false;
      if (!o_.link.empty()) {  // before the announcement: whoever reads it may use the link
        serial::replace_symlink(path_, o_.link);
        link_made_ = true;
      }
      std::printf("wmr-board: pty %s\n", path_.c_str());
      std::fflush(stdout);
    } else {
      fd_ = serial::open_tty(o_.device, o_.baud);
      path_ = o_.device;
      peer_ = true;
    }
  }

  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    peer_ = false;
  }

  /// What the last poll() said about the descriptor: POLLHUP / POLLERR mean the other end is
  /// gone (a device's read gives 0 then, just as when nothing is there: VMIN = VTIME = 0).
  void note_poll(short revents) { hup_ = (revents & (POLLHUP | POLLERR)) != 0; }

  /// Reads what is there into `out` (never blocks). pty: a read that does not fail with EIO
  /// means a driver has the slave open. kHangup: the other end is gone (a device is closed).
  Io read_some(std::vector<std::uint8_t>& out) {
    if (fd_ < 0) return Io::kHangup;
    std::uint8_t buf[256];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n > 0) {
        out.insert(out.end(), buf, buf + n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK) break;  // nothing more there
      return hangup();                                               // EIO: nobody at the other end
    }
    if (hup_) return hangup();
    peer_ = true;
    return Io::kOk;
  }

  Io write_byte(std::uint8_t b) {
    if (fd_ < 0) return Io::kHangup;
    for (;;) {
      const ssize_t n = ::write(fd_, &b, 1);
      if (n == 1) return Io::kOk;
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return Io::kFull;
      return hangup();
    }
  }

 private:
  Io hangup() {
    peer_ = false;
    hup_ = false;
    if (!pty_mode()) close();
    return Io::kHangup;
  }

  const BoardOptions& o_;
  int fd_ = -1;
  std::string path_;
  bool peer_ = false;
  bool hup_ = false;
  bool link_made_ = false;
};

// ---------------------------------------------------------------------------------------------
// The trace

class Trace {
 public:
  explicit Trace(const std::string& path) {
    if (path.empty()) return;
    f_ = std::fopen(path.c_str(), "w");
    if (f_ == nullptr) {
      const std::string why = std::generic_category().message(errno);
      throw std::invalid_argument("--trace " + path + ": expected a file that can be written (" +
                                  why + ")");
    }
  }
  ~Trace() {
    if (f_ != nullptr) std::fclose(f_);
  }
  Trace(const Trace&) = delete;
  Trace& operator=(const Trace&) = delete;
  [[nodiscard]] bool on() const { return f_ != nullptr; }
  void write(const json& j) {
    if (f_ == nullptr) return;
    const std::string line = j.dump() + "\n";
    std::fputs(line.c_str(), f_);
    std::fflush(f_);
  }

 private:
  std::FILE* f_ = nullptr;
};

json opt(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

// ---------------------------------------------------------------------------------------------
// Counting what crosses the line

struct Counters {
  // received
  std::uint64_t bytes_rx = 0;            ///< bytes read from the tty
  std::uint64_t rx_delivered = 0;        ///< bytes released to the decoder
  std::uint64_t rx_dropped = 0;          ///< lost (--drop-bytes)
  std::uint64_t rx_dead = 0;             ///< discarded by the dead radio
  std::uint64_t rx_overflow = 0;         ///< the modem's receive buffer was full
  std::uint64_t frames_rx_good = 0;      ///< command frames applied
  std::uint64_t refused_bad_crc = 0;     ///< decoder: CRC mismatch
  std::uint64_t refused_bad_length = 0;  ///< decoder: length nibble wrong for the type
  std::uint64_t refused_unknown_type = 0;
  std::uint64_t refused_bad_payload = 0;  ///< reserved flag bits set
  std::uint64_t refused_not_command = 0;  ///< a good encoder frame (the board takes commands)
  std::uint64_t refused_repeat = 0;       ///< seq distance 0
  std::uint64_t refused_old = 0;          ///< seq distance > 128
  // sent
  std::uint64_t bytes_tx = 0;      ///< bytes written to the tty
  std::uint64_t tx_dropped = 0;    ///< lost (--drop-bytes)
  std::uint64_t tx_flipped = 0;    ///< written with a bit flipped (--flip-bits)
  std::uint64_t tx_dead = 0;       ///< lost to the dead radio
  std::uint64_t tx_unplugged = 0;  ///< lost while unplugged
  std::uint64_t tx_no_peer = 0;    ///< lost: nobody had the pty's slave open
  std::uint64_t tx_overflow = 0;   ///< lost: the tty's buffer was full (nobody reading)
  std::uint64_t noise_bursts = 0;
  std::uint64_t noise_bytes = 0;  ///< random bytes put on the air (--noise-bursts)
  std::uint64_t reports_latched = 0;
  std::uint64_t reports_sent = 0;      ///< report frames whose every byte was written intact
  std::uint64_t reports_damaged = 0;   ///< report frames with a byte lost or flipped
  std::uint64_t reports_replaced = 0;  ///< waiting reports replaced by a newer one
  std::uint64_t watchdog_trips = 0;
  std::uint64_t reboots = 0;
  std::uint64_t peer_hangups = 0;  ///< the driver closed its end
};

json to_json(const Counters& c, const link::DecoderStats& d) {
  return json{{"bytes_rx", c.bytes_rx},
              {"rx_delivered", c.rx_delivered},
              {"rx_dropped", c.rx_dropped},
              {"rx_dead", c.rx_dead},
              {"rx_overflow", c.rx_overflow},
              {"rx_skipped", d.bytes_skipped},
              {"frames_rx_good", c.frames_rx_good},
              {"refused_bad_crc", c.refused_bad_crc},
              {"refused_bad_length", c.refused_bad_length},
              {"refused_unknown_type", c.refused_unknown_type},
              {"refused_bad_payload", c.refused_bad_payload},
              {"refused_not_command", c.refused_not_command},
              {"refused_repeat", c.refused_repeat},
              {"refused_old", c.refused_old},
              {"bytes_tx", c.bytes_tx},
              {"tx_dropped", c.tx_dropped},
              {"tx_flipped", c.tx_flipped},
              {"tx_dead", c.tx_dead},
              {"tx_unplugged", c.tx_unplugged},
              {"tx_no_peer", c.tx_no_peer},
              {"tx_overflow", c.tx_overflow},
              {"noise_bursts", c.noise_bursts},
              {"noise_bytes", c.noise_bytes},
              {"reports_latched", c.reports_latched},
              {"reports_sent", c.reports_sent},
              {"reports_damaged", c.reports_damaged},
              {"reports_replaced", c.reports_replaced},
              {"watchdog_trips", c.watchdog_trips},
              {"reboots", c.reboots},
              {"peer_hangups", c.peer_hangups}};
}

/// Counts a decoder rejection (or a good frame of the wrong kind) by reason.
void count_refusal(Counters& c, link::DecodeStatus s) {
  switch (s) {
    case link::DecodeStatus::kBadCrc:
      ++c.refused_bad_crc;
      break;
    case link::DecodeStatus::kBadLength:
      ++c.refused_bad_length;
      break;
    case link::DecodeStatus::kUnknownType:
      ++c.refused_unknown_type;
      break;
    case link::DecodeStatus::kBadPayload:
      ++c.refused_bad_payload;
      break;
    case link::DecodeStatus::kEncoders:
      ++c.refused_not_command;
      break;
    case link::DecodeStatus::kCommand:
      break;
  }
}

/// The board's sequence check: a repeat (distance 0) or an old frame (> 128) is refused. The
/// history is forgotten after `forget_s` without a valid command, so that a restarted driver
/// (whose numbering starts again at 0) is accepted once the wheels have stopped.
class SeqCheck {
 public:
  explicit SeqCheck(double forget_s) : forget_s_(forget_s) {}
  /// True if `seq` at time `t_s` is accepted (and then remembered); counts a refusal.
  bool accept(std::uint8_t seq, double t_s, Counters& c) {
    if (last_ && t_s - last_s_ >= forget_s_) last_.reset();
    if (last_) {
      const std::uint8_t d = link::seq_distance(*last_, seq);
      if (d == 0) {
        ++c.refused_repeat;
        return false;
      }
      if (d > 128) {
        ++c.refused_old;
        return false;
      }
    }
    last_ = seq;
    last_s_ = t_s;
    return true;
  }
  void forget() { last_.reset(); }

 private:
  double forget_s_;
  std::optional<std::uint8_t> last_;
  double last_s_ = 0.0;
};

robot::WheelBoardConfig board_config(const BoardOptions& o) {
  robot::WheelBoardConfig c;
  c.emulator = run_config(o).robot;
  c.watchdog_s = o.watchdog_s;
  return c;
}

int steps_per_period(const BoardOptions& o, const robot::EmulatorConfig& e) {
  return static_cast<int>(std::lround(run_config(o).period_s / e.inner_period_s));
}

void add_state(json& j, const robot::Emulator& e) {
  const WheelSpeeds cmd = e.quantised_command();
  const WheelSpeeds w = e.wheel_speeds();
  const Pose2& p = e.true_pose();
  const Twist2 tw = e.true_twist();
  j["cmd_right_radps"] = cmd.right;
  j["cmd_left_radps"] = cmd.left;
  j["wheel_right_radps"] = w.right;
  j["wheel_left_radps"] = w.left;
  j["x"] = p.x;
  j["y"] = p.y;
  j["theta"] = p.theta;
  j["v"] = tw.v;
  j["omega"] = tw.omega;
}

// ---------------------------------------------------------------------------------------------
// Real time

class Realtime {
 public:
  Realtime(const BoardOptions& o, const Signals& signals)
      : o_(o),
        signals_(signals),
        cfg_(board_config(o)),
        board_(std::make_unique<robot::WheelBoard>(cfg_, o.initial_pose)),
        ep_(o),
        trace_(o.trace),
        bt_(serial::byte_time_s(o.baud)),
        tc_(cfg_.emulator.inner_period_s),
        per_(steps_per_period(o, cfg_.emulator)),
        seq_(o.watchdog_s > 0.0 ? o.watchdog_s : kSeqForgetDefaultS),
        rng_drop_tx_(o.faults.seed * 8 + 1),
        rng_drop_rx_(o.faults.seed * 8 + 2),
        rng_flip_(o.faults.seed * 8 + 3),
        rng_noise_(o.faults.seed * 8 + 4) {}

  int run() {
    t0_ = now_s();
    g_log_t0 = t0_;
    ep_.open();
    log("real time: profile " + o_.profile + ", T_c " + num(tc_) + " s, period " +
        num(run_config(o_).period_s) + " s, " + std::to_string(o_.baud) + " bit/s (" +
        num(bt_ * 1e3) + " ms a byte), board watchdog " +
        (o_.watchdog_s > 0 ? num(o_.watchdog_s) + " s" : "off") + ", on " +
        (ep_.pty_mode() ? "pty " : "device ") + ep_.path());
    if (o_.faults.noise_bursts > 0.0) {
      next_burst_ = t0_ + rng_noise_.exponential(o_.faults.noise_bursts);
    }
    const double exit_at = o_.exit_after_s > 0.0 ? t0_ + o_.exit_after_s : kInf;
    while (g_stop == 0) {
      const double now = now_s();
      if (now >= exit_at) break;
      pump_input(now);
      run_due(now);
      wait(std::min(next_event(), exit_at));
    }
    if (steps_in_period_ == per_) close_period(t0_ + static_cast<double>(n_) * tc_, false);
    log(std::string(g_stop != 0 ? "stopped by a signal"
                                : "exit after " + num(o_.exit_after_s) + " s") +
        ": " + std::to_string(c_.frames_rx_good) + " commands applied, " +
        std::to_string(c_.reports_sent) + " reports sent intact (" +
        std::to_string(c_.reports_damaged) + " damaged or to nobody), " +
        std::to_string(c_.watchdog_trips) + " watchdog trips");
    return 0;
  }

 private:
  struct Report {
    std::uint8_t seq = 0;
    std::uint64_t period = 0;
    double latched_s = 0.0;
    std::optional<double> sent_s;
    const char* state = "waiting";
  };
  struct TxFrame {
    link::EncodedFrame bytes;
    std::size_t next = 0;
    bool damaged = false;
    Report report;
  };
  struct RxByte {
    std::uint8_t byte = 0;
    double read_s = 0.0;
    double release_s = 0.0;
  };
  struct Command {
    std::uint8_t seq = 0;
    int level_right = 0;
    int level_left = 0;
    double read_s = 0.0;
    double released_s = 0.0;
    double applied_s = 0.0;
  };

  [[nodiscard]] double abs_time(double since_start_s) const { return t0_ + since_start_s; }
  [[nodiscard]] bool dead(double t) const {
    const Faults& f = o_.faults;
    return f.dead_at_s && t >= abs_time(*f.dead_at_s) && t < abs_time(*f.dead_at_s + f.dead_for_s);
  }

  // --- waiting ---

  [[nodiscard]] double next_fault() const {
    const Faults& f = o_.faults;
    double t = next_burst_;
    if (f.unplug_at_s && !unplug_done_) {
      t = std::min(
          t, unplugged_ ? abs_time(*f.unplug_at_s + f.unplug_for_s) : abs_time(*f.unplug_at_s));
    }
    if (f.dead_at_s && dead_phase_ < 2) {
      t = std::min(t, abs_time(dead_phase_ == 0 ? *f.dead_at_s : *f.dead_at_s + f.dead_for_s));
    }
    if (!ep_.pty_mode() && !ep_.is_open()) t = std::min(t, reopen_at_);
    return t;
  }

  [[nodiscard]] double next_event() const {
    double t = std::min({t0_ + static_cast<double>(n_) * tc_, tx_due_, next_fault()});
    if (!rx_.empty()) t = std::min(t, rx_.front().release_s);
    return t;
  }

  void wait(double deadline) {
    pollfd pfd{};
    nfds_t nfds = 0;
    // While nobody has the pty's slave open the master reports POLLHUP at once: it is left out
    // and probed at every wake-up instead (at least every T_c, for the inner steps).
    if (ep_.peer()) {
      pfd.fd = ep_.fd();
      pfd.events = POLLIN;
      nfds = 1;
    }
    const timespec ts = to_timespec(deadline - now_s());
    if (::ppoll(&pfd, nfds, &ts, signals_.wait_mask()) > 0) ep_.note_poll(pfd.revents);
  }

  // --- input ---

  void pump_input(double now) {
    if (!ep_.is_open()) return;
    const bool had_peer = ep_.peer();
    rx_buf_.clear();
    const Endpoint::Io r = ep_.read_some(rx_buf_);
    for (const std::uint8_t b : rx_buf_) rx_in(b, now);
    if (r == Endpoint::Io::kHangup) {
      on_hangup(now, had_peer);
    } else if (!had_peer && ep_.pty_mode()) {
      log("a driver opened " + ep_.path());
    }
  }

  void on_hangup(double now, bool had_peer) {
    if (ep_.pty_mode()) {
      if (had_peer) {
        ++c_.peer_hangups;
        log("the driver closed " + ep_.path() + ": waiting for it to open it again");
      }
      return;
    }
    log("device " + o_.device + " hung up: reopening it every " + num(kReopenEveryS) + " s");
    ep_.close();
    reopen_at_ = now + kReopenEveryS;
  }

  void rx_in(std::uint8_t b, double read_s) {
    ++c_.bytes_rx;
    if (dead(read_s)) {
      ++c_.rx_dead;
      return;
    }
    if (rx_.size() >= kRxBufferBytes) {
      ++c_.rx_overflow;
      return;
    }
    // As if it had crossed the wire: one byte time after it, or after the previous byte.
    const double release = std::max(read_s, rx_last_release_) + bt_;
    rx_last_release_ = release;
    rx_.push_back({b, read_s, release});
  }

  void release_byte() {
    const RxByte b = rx_.front();
    rx_.pop_front();
    if (dead(b.release_s)) {
      ++c_.rx_dead;
      return;
    }
    if (rng_drop_rx_.chance(o_.faults.drop_bytes)) {
      ++c_.rx_dropped;
      return;
    }
    ++c_.rx_delivered;
    decoder_.push({&b.byte, 1});
    while (const auto e = decoder_.next()) {
      if (e->status == link::DecodeStatus::kCommand) {
        on_command(e->command, b.read_s, b.release_s);
      } else {
        count_refusal(c_, e->status);
      }
    }
  }

  void on_command(const link::CommandFrame& f, double read_s, double release_s) {
    if (!seq_.accept(f.seq, release_s, c_)) return;
    ++c_.frames_rx_good;
    board_->command(f);  // held from the next inner step on
    level_right_ = f.level_right;
    level_left_ = f.level_left;
    pending_.push_back({f.seq, f.level_right, f.level_left, read_s, release_s, 0.0});
    if (watchdog_logged_) {
      log("watchdog: commands resumed (seq " + std::to_string(f.seq) + ")");
      watchdog_logged_ = false;
    }
  }

  // --- output ---

  void schedule_tx(double t) {
    if (tx_due_ == kInf && (tx_cur_ || !noise_.empty())) tx_due_ = std::max(t, tx_end_) + bt_;
  }

  void queue_report(const link::EncoderFrame& f, double t) {
    TxFrame tx;
    tx.bytes = link::encode(f);
    tx.report = report_;
    if (!tx_cur_) {
      report_.state = "on_air";
      tx.report.state = report_.state;
      tx_cur_ = tx;
    } else {
      if (tx_wait_) ++c_.reports_replaced;  // one frame at a time: the newest report waits
      tx_wait_ = tx;
    }
    schedule_tx(t);
  }

  /// Puts one byte on the air at `t`; false if it did not reach the tty intact.
  bool transmit(std::uint8_t b, double t) {
    if (!ep_.is_open()) {
      ++c_.tx_unplugged;
      return false;
    }
    if (dead(t)) {
      ++c_.tx_dead;
      return false;
    }
    if (rng_drop_tx_.chance(o_.faults.drop_bytes)) {
      ++c_.tx_dropped;
      return false;
    }
    bool intact = true;
    if (rng_flip_.chance(o_.faults.flip_bits)) {
      b = static_cast<std::uint8_t>(b ^ (1U << rng_flip_.below(8)));
      ++c_.tx_flipped;
      intact = false;
    }
    if (!ep_.peer()) {
      ++c_.tx_no_peer;
      return false;
    }
    const bool had_peer = ep_.peer();
    switch (ep_.write_byte(b)) {
      case Endpoint::Io::kOk:
        ++c_.bytes_tx;
        return intact;
      case Endpoint::Io::kFull:
        ++c_.tx_overflow;
        return false;
      case Endpoint::Io::kHangup:
        ++c_.tx_no_peer;
        on_hangup(t, had_peer);
        return false;
    }
    return false;
  }

  void send_byte(double t) {
    tx_due_ = kInf;
    if (!noise_.empty()) {
      const std::uint8_t b = noise_.front();
      noise_.pop_front();
      (void)transmit(b, t);
    } else if (tx_cur_) {
      const std::uint8_t b = tx_cur_->bytes.bytes[tx_cur_->next++];
      if (!transmit(b, t)) tx_cur_->damaged = true;
    }
    // The wire runs on its own clock, as a UART's does: the next byte is due one byte time after
    // this one was due, however late the loop woke (a late byte is followed at once by those due
    // meanwhile). Restarting from "now" instead would add every late wake-up to the frame, and on
    // a loaded machine a 20.8 ms report took up to 33 ms (wmr bench serial). Only a loop late by
    // more than a whole frame (descheduled for long) restarts the wire from now.
    const double now = now_s();
    tx_end_ = now - t > 12.0 * bt_ ? now : t;
    if (tx_cur_ && tx_cur_->next == tx_cur_->bytes.size) finish_frame(now);
    schedule_tx(tx_end_);
  }

  /// The current frame's last byte was written at `written_s`.
  void finish_frame(double written_s) {
    Report r = tx_cur_->report;
    r.sent_s = written_s;
    r.state = tx_cur_->damaged ? "damaged" : "sent";
    ++(tx_cur_->damaged ? c_.reports_damaged : c_.reports_sent);
    if (r.period == report_.period) {
      report_ = r;
    } else {
      late_.push_back(r);
    }
    tx_cur_.reset();
    if (tx_wait_) {
      tx_cur_ = tx_wait_;
      tx_wait_.reset();
      tx_cur_->report.state = "on_air";
      if (tx_cur_->report.period == report_.period) report_.state = "on_air";
    }
  }

  // --- faults ---

  void fault_event(double t) {
    const Faults& f = o_.faults;
    if (t >= next_burst_) {
      const unsigned n = 3 + rng_noise_.below(10);
      for (unsigned i = 0; i < n; ++i)
        noise_.push_back(static_cast<std::uint8_t>(rng_noise_.next()));
      ++c_.noise_bursts;
      c_.noise_bytes += n;
      schedule_tx(t);
      next_burst_ = t + rng_noise_.exponential(f.noise_bursts);
    }
    if (f.dead_at_s && dead_phase_ == 0 && t >= abs_time(*f.dead_at_s)) {
      dead_phase_ = 1;
      log("fault: the radio is dead for " + num(f.dead_for_s) + " s");
    }
    if (f.dead_at_s && dead_phase_ == 1 && t >= abs_time(*f.dead_at_s + f.dead_for_s)) {
      dead_phase_ = 2;
      log("fault: the radio is back");
    }
    if (f.unplug_at_s && !unplug_done_ && !unplugged_ && t >= abs_time(*f.unplug_at_s)) {
      log("fault: unplugged: " + ep_.path() + " closed for " + num(f.unplug_for_s) + " s");
      ep_.close();
      unplugged_ = true;
    }
    if (unplugged_ && t >= abs_time(*f.unplug_at_s + f.unplug_for_s)) {
      ep_.open();
      unplugged_ = false;
      unplug_done_ = true;
      decoder_.clear();
      seq_.forget();
      log("fault: plugged in again: new pty " + ep_.path() +
          (o_.link.empty() ? "" : " (" + o_.link + " points at it)"));
    }
    if (!ep_.pty_mode() && !ep_.is_open() && t >= reopen_at_) {
      try {
        ep_.open();
        decoder_.clear();
        seq_.forget();
        log("device " + o_.device + " reopened");
      } catch (const std::system_error& e) {
        reopen_at_ = t + kReopenEveryS;
        if (!reopen_failed_) log(std::string("cannot reopen yet: ") + e.what());
        reopen_failed_ = true;
        return;
      }
      reopen_failed_ = false;
    }
  }

  void reboot(double t) {
    const Pose2 pose = board_->emulator().true_pose();
    c_.watchdog_trips = trips_before_ + board_->counters().watchdog_trips;
    trips_before_ = c_.watchdog_trips;
    board_ = std::make_unique<robot::WheelBoard>(cfg_, pose);
    decoder_.clear();
    seq_.forget();
    pending_.clear();
    level_right_ = 0;
    level_left_ = 0;
    watchdog_logged_ = false;
    ++c_.reboots;
    rebooted_ = true;
    (void)t;
    log("fault: the board reboots at pose " + pose_text(pose) +
        ": counters, cycles and frame seq from 0, commands forgotten");
  }

  // --- the board's clock ---

  void inner_step(double t) {
    const Faults& f = o_.faults;
    if (f.reboot_at_s && !rebooted_ && t >= abs_time(*f.reboot_at_s)) {
      if (steps_in_period_ > 0) close_period(t, steps_in_period_ < per_);
      reboot(t);
    } else if (steps_in_period_ == per_) {
      close_period(t, false);
    }
    if (steps_in_period_ == 0) {
      const link::EncoderFrame frame = board_->latch_frame();
      ++c_.reports_latched;
      report_ = Report{frame.seq, period_, t, std::nullopt, "waiting"};
      queue_report(frame, t);
    }
    board_->step_inner();
    ++steps_in_period_;
    ++n_;
    for (Command& c : pending_) {
      c.applied_s = t;
      applied_.push_back(c);
    }
    pending_.clear();
    if (board_->watchdog_stopped() && !watchdog_logged_) {
      watchdog_logged_ = true;
      level_right_ = 0;
      level_left_ = 0;
      log("watchdog: no valid command for " + num(o_.watchdog_s) + " s: wheels stopped");
    }
    c_.watchdog_trips = trips_before_ + board_->counters().watchdog_trips;
  }

  void close_period(double t, bool partial) {
    if (trace_.on()) {
      const robot::Emulator& e = board_->emulator();
      json j{{"t", board_->time_s()},
             {"mono_s", t},
             {"cycle", board_->cycles()},
             {"period", period_},
             {"boot", c_.reboots}};
      if (partial) j["partial"] = true;
      j["level_right"] = level_right_;
      j["level_left"] = level_left_;
      add_state(j, e);
      j["watchdog_stopped"] = board_->watchdog_stopped();
      j["report_seq"] = report_.seq;
      j["report_latched_s"] = report_.latched_s;
      j["report_sent_s"] = opt(report_.sent_s);
      j["report_state"] = report_.state;
      if (!late_.empty()) {
        json late = json::array();
        for (const Report& r : late_) {
          late.push_back({{"seq", r.seq},
                          {"period", r.period},
                          {"latched_s", r.latched_s},
                          {"sent_s", opt(r.sent_s)},
                          {"state", r.state}});
        }
        j["late_reports"] = late;
      }
      json cmds = json::array();
      for (const Command& c : applied_) {
        cmds.push_back({{"seq", c.seq},
                        {"level_right", c.level_right},
                        {"level_left", c.level_left},
                        {"read_s", c.read_s},
                        {"released_s", c.released_s},
                        {"applied_s", c.applied_s}});
      }
      if (applied_.empty()) {
        j["cmd_seq"] = nullptr;
        j["cmd_read_s"] = nullptr;
        j["cmd_released_s"] = nullptr;
        j["cmd_applied_s"] = nullptr;
      } else {
        const Command& c = applied_.back();
        j["cmd_seq"] = c.seq;
        j["cmd_read_s"] = c.read_s;
        j["cmd_released_s"] = c.released_s;
        j["cmd_applied_s"] = c.applied_s;
      }
      j["commands"] = cmds;
      j["counters"] = to_json(c_, decoder_.stats());
      trace_.write(j);
    }
    applied_.clear();
    late_.clear();
    ++period_;
    steps_in_period_ = 0;
  }

  /// Runs every event due by `now` in time order (received bytes first at equal times, so that a
  /// command released at an inner step's instant is applied by that step).
  void run_due(double now) {
    for (int guard = 0; guard < 100000 && g_stop == 0; ++guard) {
      const double t_step = t0_ + static_cast<double>(n_) * tc_;
      const double t_rx = rx_.empty() ? kInf : rx_.front().release_s;
      const double t_fault = next_fault();
      const double t = std::min({t_step, t_rx, tx_due_, t_fault});
      if (t > now) return;
      if (t_rx == t) {
        release_byte();
      } else if (t_fault == t) {
        fault_event(t);
      } else if (tx_due_ == t) {
        send_byte(t);
      } else {
        inner_step(t);
      }
    }
  }

  const BoardOptions& o_;
  const Signals& signals_;
  robot::WheelBoardConfig cfg_;
  std::unique_ptr<robot::WheelBoard> board_;
  Endpoint ep_;
  Trace trace_;
  Counters c_;
  double bt_;
  double tc_;
  int per_;
  double t0_ = 0.0;
  // the board's clock
  std::int64_t n_ = 0;  ///< the next inner step, at t0 + n·T_c
  int steps_in_period_ = 0;
  std::uint64_t period_ = 0;
  Report report_;             ///< the report latched at the current period's start
  std::vector<Report> late_;  ///< earlier reports whose last byte went out in this period
  // receiving
  std::vector<std::uint8_t> rx_buf_;
  std::deque<RxByte> rx_;
  double rx_last_release_ = -kInf;
  link::FrameDecoder decoder_;
  SeqCheck seq_;
  std::vector<Command> pending_;  ///< released, applied at the next inner step
  std::vector<Command> applied_;  ///< applied in the current period
  int level_right_ = 0;           ///< the held command (0 once the watchdog stopped the wheels)
  int level_left_ = 0;
  bool watchdog_logged_ = false;
  std::uint64_t trips_before_ = 0;  ///< watchdog trips of boards before a reboot
  // sending
  std::optional<TxFrame> tx_cur_;
  std::optional<TxFrame> tx_wait_;
  std::deque<std::uint8_t> noise_;
  double tx_due_ = kInf;   ///< when the next byte is written
  double tx_end_ = -kInf;  ///< when the previous byte was written
  // faults
  Rng rng_drop_tx_;
  Rng rng_drop_rx_;
  Rng rng_flip_;
  Rng rng_noise_;
  double next_burst_ = kInf;
  int dead_phase_ = 0;  ///< 0 before, 1 during, 2 after the dead radio
  bool unplugged_ = false;
  bool unplug_done_ = false;
  bool rebooted_ = false;
  double reopen_at_ = kInf;
  bool reopen_failed_ = false;
};

// ---------------------------------------------------------------------------------------------
// Lockstep

class Lockstep {
 public:
  Lockstep(const BoardOptions& o, const Signals& signals)
      : o_(o), signals_(signals), ep_(o), trace_(o.trace), seq_(kInf) {
    // The in-process simulator's configuration (config::build_run_config), radio losses off.
    const sim::RunConfig rc = run_config(o);
    cfg_.board.emulator = rc.robot;
    cfg_.board.watchdog_s = o.watchdog_s;
    cfg_.uplink = rc.uplink;
    cfg_.downlink = rc.downlink;
    if (cfg_.uplink) cfg_.uplink->loss = link::LossModel::kNone;
    if (cfg_.downlink) cfg_.downlink->loss = link::LossModel::kNone;
    cfg_.encoder_frame_bytes = rc.encoder_frame_bytes;
    cfg_.command_frame_bytes = rc.command_frame_bytes;
    per_ = steps_per_period(o, cfg_.board.emulator);
  }

  int run() {
    const double t0 = now_s();
    g_log_t0 = t0;
    exit_at_ = o_.exit_after_s > 0.0 ? t0 + o_.exit_after_s : kInf;
    robot::EmulatorDriver driver(cfg_, o_.initial_pose);
    ep_.open();
    log("lockstep: profile " + o_.profile + ", period " + num(run_config(o_).period_s) +
        " s, radio model " + (cfg_.uplink ? "on" : "off") + ", board watchdog " +
        (o_.watchdog_s > 0 ? num(o_.watchdog_s) + " s" : "off") + ", on " +
        (ep_.pty_mode() ? "pty " : "device ") + ep_.path() + ": one report per command frame");
    const double ts = run_config(o_).period_s;
    std::uint64_t k = 0;
    while (g_stop == 0) {
      const double t = static_cast<double>(k) * ts;
      const double latched_s = now_s();
      const std::optional<robot::DriverReport> report =
          driver.read(static_cast<std::uint32_t>(k), t);
      out_.reset();
      double sent_s = 0.0;
      if (report) {
        link::EncoderFrame f;
        f.seq = static_cast<std::uint8_t>(k & 0xFFU);
        f.ticks_right = report->sample.ticks_right;
        f.ticks_left = report->sample.ticks_left;
        f.cycle = static_cast<std::uint8_t>((k * static_cast<std::uint64_t>(per_)) & 0xFFU);
        out_ = link::encode(f);
        ++c_.reports_latched;
        if (!send_report()) break;
        sent_s = now_s();
        ++c_.reports_sent;
      }
      const std::optional<Received> cmd = wait_command();
      if (!cmd) break;
      const robot::EmulatorConfig& e = cfg_.board.emulator;
      driver.write({robot::level_speed(e, cmd->frame.level_right),
                    robot::level_speed(e, cmd->frame.level_left)},
                   report ? report->delivered_at_s : t);
      driver.finish_period(static_cast<double>(k + 1) * ts);
      if (trace_.on()) {
        const robot::WheelBoard& b = driver.board();
        json j{{"t", b.time_s()}, {"cycle", b.cycles()}, {"period", k}};
        j["level_right"] = cmd->frame.level_right;
        j["level_left"] = cmd->frame.level_left;
        add_state(j, b.emulator());
        j["watchdog_stopped"] = b.watchdog_stopped();
        if (report) {
          j["report_seq"] = static_cast<unsigned>(k & 0xFFU);
          j["report_latched_s"] = latched_s;
          j["report_sent_s"] = sent_s;
          j["report_ticks_right"] = report->sample.ticks_right;
          j["report_ticks_left"] = report->sample.ticks_left;
          j["report_delivered_model_s"] = report->delivered_at_s;
        } else {
          j["report_seq"] = nullptr;
        }
        j["cmd_seq"] = cmd->frame.seq;
        j["cmd_read_s"] = cmd->read_s;
        json counters = to_json(c_, decoder_.stats());
        counters["watchdog_trips"] = b.counters().watchdog_trips;
        counters["superseded"] = driver.status().counters.superseded;
        j["counters"] = counters;
        trace_.write(j);
      }
      ++k;
    }
    log(std::string(g_stop != 0 ? "stopped by a signal" : "stopped") + " after " +
        std::to_string(k) + " periods");
    return 0;
  }

 private:
  struct Received {
    link::CommandFrame frame;
    double read_s = 0.0;
  };

  /// Waits for input (or `timeout_s`, kInf: none). False when stopping.
  bool wait_input(double timeout_s) {
    const double now = now_s();
    if (g_stop != 0 || now >= exit_at_) return false;
    pollfd pfd{};
    nfds_t nfds = 0;
    if (ep_.peer()) {
      pfd.fd = ep_.fd();
      pfd.events = POLLIN;
      nfds = 1;
    }
    const double until = std::min(exit_at_, now + timeout_s);
    const timespec ts = to_timespec(until - now);
    if (::ppoll(&pfd, nfds, until == kInf ? nullptr : &ts, signals_.wait_mask()) > 0) {
      ep_.note_poll(pfd.revents);
    }
    return g_stop == 0 && now_s() < exit_at_;
  }

  /// Reads what is there; after a hang-up waits for the driver (pty) or reopens the device;
  /// when a driver (re)appears the period's report is sent (again). False when stopping.
  bool pump() {
    for (;;) {
      if (!ep_.is_open()) {  // a device that hung up
        try {
          ep_.open();
          decoder_.clear();
          pending_.clear();
          log("device " + o_.device + " reopened");
          if (!send_report()) return false;
          continue;
        } catch (const std::system_error&) {
          if (!wait_input(kReopenEveryS)) return false;
          continue;
        }
      }
      const bool had_peer = ep_.peer();
      buf_.clear();
      const Endpoint::Io r = ep_.read_some(buf_);
      const double t = now_s();
      for (const std::uint8_t b : buf_) pending_.push_back({b, t});
      c_.bytes_rx += buf_.size();
      if (r == Endpoint::Io::kHangup) {
        if (had_peer) {
          ++c_.peer_hangups;
          log((ep_.pty_mode() ? "the driver closed " + ep_.path()
                              : "device " + o_.device + " hung up") +
              ": waiting");
        }
        if (!wait_input(0.01)) return false;
        continue;
      }
      if (!had_peer && ep_.pty_mode()) {
        log("a driver opened " + ep_.path());
        decoder_.clear();
        if (!send_report()) return false;
      }
      return true;
    }
  }

  /// Writes the period's report whole (no pacing in lockstep). False when stopping.
  bool send_report() {
    if (!out_) return true;
    if (ep_.pty_mode() && !ep_.peer()) {
      // Nobody has the slave open yet: the report goes out when a driver opens it (pump()).
      buf_.clear();
      if (ep_.read_some(buf_) == Endpoint::Io::kHangup) return true;
      log("a driver opened " + ep_.path());
      const double t = now_s();
      for (const std::uint8_t b : buf_) pending_.push_back({b, t});
      c_.bytes_rx += buf_.size();
    }
    std::size_t i = 0;
    while (i < out_->size) {
      const Endpoint::Io r = ep_.write_byte(out_->bytes[i]);
      if (r == Endpoint::Io::kOk) {
        ++c_.bytes_tx;
        ++i;
      } else if (r == Endpoint::Io::kHangup) {
        return true;  // sent again when the driver is back (pump())
      } else {
        pollfd pfd{ep_.fd(), POLLOUT, 0};
        const timespec ts = to_timespec(0.1);
        (void)::ppoll(&pfd, 1, &ts, signals_.wait_mask());
        if (g_stop != 0 || now_s() >= exit_at_) return false;
      }
    }
    return true;
  }

  /// The next valid command frame (refused ones are counted and skipped). None when stopping.
  std::optional<Received> wait_command() {
    for (;;) {
      while (!pending_.empty()) {
        const auto [b, read_s] = pending_.front();
        pending_.pop_front();
        ++c_.rx_delivered;
        decoder_.push({&b, 1});
        while (const auto e = decoder_.next()) {
          if (e->status != link::DecodeStatus::kCommand) {
            count_refusal(c_, e->status);
            continue;
          }
          if (!seq_.accept(e->command.seq, 0.0, c_)) continue;
          ++c_.frames_rx_good;
          return Received{e->command, read_s};
        }
      }
      if (!pump()) return std::nullopt;
      if (pending_.empty() && !wait_input(ep_.peer() ? kInf : 0.01)) return std::nullopt;
    }
  }

  const BoardOptions& o_;
  const Signals& signals_;
  Endpoint ep_;
  Trace trace_;
  robot::EmulatorDriverConfig cfg_;
  int per_ = 10;
  double exit_at_ = kInf;
  Counters c_;
  link::FrameDecoder decoder_;
  SeqCheck seq_;
  std::optional<link::EncodedFrame> out_;  ///< the period's report
  std::vector<std::uint8_t> buf_;
  struct Pending {
    std::uint8_t byte;
    double read_s;
  };
  std::deque<Pending> pending_;
};

void require(bool ok, const std::string& what, const std::string& expected) {
  if (!ok) throw std::invalid_argument(what + ": expected " + expected);
}

}  // namespace

sim::RunConfig run_config(const BoardOptions& o) {
  sim::RunConfig rc = config::build_run_config(o.profile, o.seed, o.sets);
  if (o.period_s != 0.0) rc.period_s = o.period_s;
  return rc;
}

void validate(const BoardOptions& o) {
  try {
    (void)serial::baud_constant(o.baud);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--") + e.what());
  }
  robot::EmulatorConfig e;
  double period_s = 0.0;
  try {
    const sim::RunConfig rc = config::build_run_config(o.profile, o.seed, o.sets);
    e = rc.robot;
    period_s = o.period_s != 0.0 ? o.period_s : rc.period_s;
  } catch (const std::invalid_argument& ex) {
    throw std::invalid_argument(std::string("--profile/--set: ") + ex.what());
  }
  const double tc = e.inner_period_s;
  const double ratio = period_s / tc;
  require(std::isfinite(period_s) && ratio >= 1.0 && std::abs(ratio - std::round(ratio)) < 1e-9,
          "--period-s " + num(period_s), "a whole multiple of T_c = " + num(tc) + " s (e.g. 0.05)");
  require(std::isfinite(o.watchdog_s) && o.watchdog_s >= 0.0, "--watchdog-s " + num(o.watchdog_s),
          "a time >= 0 s (0: no board watchdog)");
  require(std::isfinite(o.exit_after_s) && o.exit_after_s >= 0.0,
          "--exit-after " + num(o.exit_after_s), "a time >= 0 s (0: run until a signal)");
  require(o.link.empty() || o.device.empty(), "--link " + o.link,
          "no --link with --device (the symlink names a pty this program makes)");
  const Faults& f = o.faults;
  const auto probability = [](double p, const std::string& name) {
    require(std::isfinite(p) && p >= 0.0 && p <= 1.0, name + " " + num(p),
            "a probability in [0, 1]");
  };
  probability(f.drop_bytes, "--drop-bytes");
  probability(f.flip_bits, "--flip-bits");
  require(std::isfinite(f.noise_bursts) && f.noise_bursts >= 0.0 && f.noise_bursts <= 1000.0,
          "--noise-bursts " + num(f.noise_bursts), "a rate in [0, 1000] bursts/s");
  const auto when = [](const std::optional<double>& t, const std::string& name) {
    if (t) require(std::isfinite(*t) && *t >= 0.0, name + " " + num(*t), "a time >= 0 s");
  };
  when(f.dead_at_s, "--dead-at");
  when(f.reboot_at_s, "--reboot-at");
  when(f.unplug_at_s, "--unplug-at");
  const auto span = [](const std::optional<double>& at, double d, const std::string& name,
                       const std::string& at_name) {
    if (at) {
      require(std::isfinite(d) && d > 0.0, name + " " + num(d), "a duration > 0 s with " + at_name);
    } else {
      require(d == 0.0, name + " " + num(d), at_name + " T with it (when it begins)");
    }
  };
  span(f.dead_at_s, f.dead_for_s, "--dead-for", "--dead-at");
  span(f.unplug_at_s, f.unplug_for_s, "--unplug-for", "--unplug-at");
  require(!f.unplug_at_s || o.device.empty(), "--unplug-at " + num(f.unplug_at_s.value_or(0.0)),
          "a pty (not --device: an existing device cannot be unplugged from here)");
  require(!o.lockstep || !f.any(), "--lockstep",
          "no faults (--drop-bytes, --flip-bits, --noise-bursts, --dead-at, --reboot-at, "
          "--unplug-at): lockstep must equal the in-process simulator");
  robot::WheelBoardConfig c;
  c.emulator = e;
  c.emulator.seed = o.seed;
  c.watchdog_s = o.watchdog_s;
  c.validate();
}

int run(const BoardOptions& o) {
  validate(o);
  // Wake-ups within microseconds of the deadlines (the default slack is 50 us): the bytes are
  // paced by them.
  (void)::prctl(PR_SET_TIMERSLACK, 1000UL, 0UL, 0UL, 0UL);
  const Signals signals;
  if (o.lockstep) return Lockstep(o, signals).run();
  return Realtime(o, signals).run();
}

}  // namespace wmr::board_app
