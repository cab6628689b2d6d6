// wmr-board as a process, driven over its pty the way the robot's serial driver drives it: byte
// pacing, the report rate, the board watchdog, an unplugged pty, the faults, and lockstep against
// robot::EmulatorDriver run in-process with the same commands.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wmr/link/serial_frame.hpp"
#include "wmr/robot/emulator_driver.hpp"
#include "wmr/serial/tty.hpp"
#include "wmr/sim/runner.hpp"

#ifndef WMR_BOARD_BIN
#error "WMR_BOARD_BIN: the path of wmr-board"
#endif

namespace {

using nlohmann::json;
using wmr::link::CommandFrame;
using wmr::link::EncoderFrame;

constexpr double kByteS = 10.0 / 4800.0;

double now_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

int ms(double seconds) {
  return std::max(0, static_cast<int>(std::ceil(seconds * 1e3)));
}

/// A temporary directory, removed with what is in it (also when a test fails).
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/wmr-board-test-XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    if (d == nullptr) throw std::runtime_error("mkdtemp");
    path_ = d;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// wmr-board as a child process; stdout (and optionally stderr) read through pipes.
class Board {
 public:
  explicit Board(std::vector<std::string> args, bool capture_stderr = false) {
    int out[2];
    int err[2];
    if (::pipe(out) != 0 || ::pipe(err) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      if (capture_stderr) ::dup2(err[1], 2);
      ::close(out[0]);
      ::close(out[1]);
      ::close(err[0]);
      ::close(err[1]);
      std::vector<char*> argv;
      std::string bin = WMR_BOARD_BIN;
      argv.push_back(bin.data());
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(bin.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(out[1]);
    ::close(err[1]);
    out_ = out[0];
    err_ = err[0];
  }
  ~Board() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    ::close(out_);
    ::close(err_);
  }
  Board(const Board&) = delete;
  Board& operator=(const Board&) = delete;

  /// The next line on stdout, or nothing within `timeout_s`.
  std::optional<std::string> line(double timeout_s) {
    const double until = now_s() + timeout_s;
    for (;;) {
      const auto nl = out_buf_.find('\n');
      if (nl != std::string::npos) {
        std::string l = out_buf_.substr(0, nl);
        out_buf_.erase(0, nl + 1);
        return l;
      }
      pollfd p{out_, POLLIN, 0};
      if (::poll(&p, 1, ms(until - now_s())) <= 0) return std::nullopt;
      char buf[256];
      const ssize_t n = ::read(out_, buf, sizeof buf);
      if (n <= 0) return std::nullopt;
      out_buf_.append(buf, static_cast<std::size_t>(n));
    }
  }
  /// The slave path of the next `wmr-board: pty PATH` line.
  std::string pty(double timeout_s = 5.0) {
    const auto l = line(timeout_s);
    const std::string prefix = "wmr-board: pty ";
    if (!l || l->rfind(prefix, 0) != 0) return "";
    return l->substr(prefix.size());
  }
  /// Waits for the exit (SIGTERM first if `terminate`); the exit code, or -1 on a time-out.
  int wait(double timeout_s, bool terminate = false) {
    if (terminate) ::kill(pid_, SIGTERM);
    const double until = now_s() + timeout_s;
    while (now_s() < until) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      ::usleep(5000);
    }
    return -1;
  }
  std::string stderr_text() {
    std::string s;
    char buf[512];
    ssize_t n = 0;
    while ((n = ::read(err_, buf, sizeof buf)) > 0) s.append(buf, static_cast<std::size_t>(n));
    return s;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  int err_ = -1;
  bool exited_ = false;
  std::string out_buf_;
};

struct Stamped {
  std::uint8_t byte = 0;
  double t = 0.0;
};

struct Report {
  EncoderFrame frame;
  double first_byte_s = 0.0;
  double last_byte_s = 0.0;
};

/// The PC's end: the slave, decoded as the serial driver would, every byte timestamped.
class Pc {
 public:
  explicit Pc(const std::string& path) : fd_(wmr::serial::open_tty(path, 4800)) {}
  ~Pc() {
    if (fd_ >= 0) ::close(fd_);
  }
  Pc(const Pc&) = delete;
  Pc& operator=(const Pc&) = delete;

  /// Reads for `seconds` (or until `max_reports` reports); false if the line hung up.
  bool read_for(double seconds, std::size_t max_reports = SIZE_MAX) {
    const double until = now_s() + seconds;
    const std::size_t goal = reports.size() + std::min(max_reports, SIZE_MAX - reports.size());
    while (reports.size() < goal) {
      const double left = until - now_s();
      if (left <= 0.0) return true;
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, ms(std::min(left, 0.01)));
      if (r < 0) continue;
      if (r == 0) continue;
      if ((p.revents & POLLIN) == 0 && (p.revents & (POLLHUP | POLLERR)) != 0) return false;
      std::uint8_t buf[64];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      const double t = now_s();
      if (n == 0 || (n < 0 && errno != EAGAIN)) return false;
      for (ssize_t i = 0; i < n; ++i) push({buf[i], t});
    }
    return true;
  }
  void send(const CommandFrame& f) {
    const auto e = wmr::link::encode(f);
    ASSERT_EQ(::write(fd_, e.bytes.data(), e.size), static_cast<ssize_t>(e.size));
  }
  void send_raw(const std::vector<std::uint8_t>& raw) {
    ASSERT_EQ(::write(fd_, raw.data(), raw.size()), static_cast<ssize_t>(raw.size()));
  }

  std::vector<Stamped> bytes;
  std::vector<Report> reports;
  wmr::link::FrameDecoder decoder;

 private:
  void push(const Stamped& s) {
    bytes.push_back(s);
    decoder.push({&s.byte, 1});
    while (const auto e = decoder.next()) {
      if (e->status != wmr::link::DecodeStatus::kEncoders) continue;
      const std::size_t n = bytes.size();
      const double first = n >= 10 ? bytes[n - 10].t : s.t;
      reports.push_back({e->encoders, first, s.t});
    }
  }
  int fd_;
};

std::vector<json> read_trace(const std::filesystem::path& p) {
  std::vector<json> lines;
  std::ifstream in(p);
  std::string l;
  while (std::getline(in, l)) {
    if (!l.empty()) lines.push_back(json::parse(l));
  }
  return lines;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// ---------------------------------------------------------------------------------------------

TEST(Board, BadOptionsExitWith2NamingTheOption) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--baud", "4801"}, "--baud 4801"},
      {{"--period-s", "0.052"}, "--period-s 0.052"},
      {{"--profile", "mars"}, "--profile"},
      {{"--watchdog-s", "-1"}, "--watchdog-s: '-1'"},
      {{"--drop-bytes", "1.5"}, "--drop-bytes: '1.5'"},
      {{"--dead-at", "1"}, "--dead-for"},
      {{"--initial-pose", "1,2"}, "--initial-pose '1,2'"},
      {{"--lockstep", "--noise-bursts", "2"}, "--lockstep"},
      {{"--device", "/dev/null", "--unplug-at", "1", "--unplug-for", "1"}, "--unplug-at"},
      {{"--seed", "x"}, "--seed"},
  };
  for (const auto& [args, expected] : cases) {
    Board b(args, true);
    EXPECT_EQ(b.wait(10.0), 2) << args.front();
    const std::string err = b.stderr_text();
    EXPECT_NE(err.find(expected), std::string::npos) << err;
    EXPECT_NE(err.find("expected"), std::string::npos) << err;
  }
}

TEST(Board, ReportsAt20HzPacedAtTheBaud) {
  const TempDir dir;
  Board b({"--exit-after", "5", "--trace", (dir / "trace.jsonl").string()});
  const std::string path = b.pty();
  ASSERT_FALSE(path.empty());
  Pc pc(path);
  ASSERT_TRUE(pc.read_for(1.6));
  ASSERT_GE(pc.reports.size(), 25U);
  std::vector<double> spread;
  std::vector<double> gaps;
  for (std::size_t i = 0; i < pc.reports.size(); ++i) {
    const Report& r = pc.reports[i];
    spread.push_back(r.last_byte_s - r.first_byte_s);
    if (i == 0) continue;
    const Report& p = pc.reports[i - 1];
    // Consecutive reports: seq + 1, ten inner steps of T_c between their latches.
    EXPECT_EQ(wmr::link::seq_distance(p.frame.seq, r.frame.seq), 1);
    EXPECT_EQ(static_cast<std::uint8_t>(r.frame.cycle - p.frame.cycle), 10);
    gaps.push_back(r.last_byte_s - p.last_byte_s);
  }
  // A 10-byte frame takes 9 byte times from its first byte to its last: 18.75 ms at 4800. A PC
  // side that was descheduled reads the bytes that piled up at once, which only shortens what it
  // sees (a loaded 2-core machine gave a median of 3.7 ms): so at least one report must show the
  // pacing (unpaced, every frame arrives in one read), and the typical one no more than it.
  EXPECT_GE(*std::max_element(spread.begin(), spread.end()), 18e-3);
  EXPECT_LE(median(spread), 25e-3);
  EXPECT_NEAR(median(gaps), 0.05, 0.003);
  // Absolute deadlines: no drift over the run.
  const double mean = (pc.reports.back().last_byte_s - pc.reports.front().last_byte_s) /
                      static_cast<double>(pc.reports.size() - 1);
  EXPECT_NEAR(mean, 0.05, 0.002);
  EXPECT_EQ(b.wait(5.0, true), 0);
  const auto trace = read_trace(dir / "trace.jsonl");
  ASSERT_GE(trace.size(), 25U);
  for (const json& l : trace) {
    if (l["report_sent_s"].is_null()) continue;
    const double on_air = l["report_sent_s"].get<double>() - l["report_latched_s"].get<double>();
    EXPECT_GE(on_air, 10 * kByteS - 1e-6);  // never faster than the wire
  }
}

TEST(Board, WatchdogStopsTheWheelsAfterSilence) {
  const TempDir dir;
  const auto trace_file = dir / "trace.jsonl";
  Board b({"--exit-after", "5", "--trace", trace_file.string(), "--watchdog-s", "0.25"});
  const std::string path = b.pty();
  ASSERT_FALSE(path.empty());
  Pc pc(path);
  for (std::uint8_t k = 0; k < 12; ++k) {
    pc.send({k, 60, 60});
    ASSERT_TRUE(pc.read_for(0.05));
  }
  ASSERT_TRUE(pc.read_for(0.8));
  EXPECT_EQ(b.wait(5.0, true), 0);
  const auto trace = read_trace(trace_file);
  double last_applied = 0.0;
  std::size_t commands = 0;
  int trips_while_driven = 0;
  bool moved = false;
  const json* stop = nullptr;
  for (const json& l : trace) {
    for (const json& c : l["commands"]) {
      ++commands;
      last_applied = c["applied_s"].get<double>();
      trips_while_driven = l["counters"]["watchdog_trips"].get<int>();
      // 8 bytes on the wire: released 16.7 ms after the write (or later), applied at the next
      // inner step of 5 ms.
      EXPECT_GE(c["released_s"].get<double>() - c["read_s"].get<double>(), 8 * kByteS - 1e-6);
      EXPECT_GE(c["applied_s"].get<double>(), c["released_s"].get<double>());
      EXPECT_LE(c["applied_s"].get<double>() - c["released_s"].get<double>(), 0.005 + 1e-6);
    }
    if (l["wheel_right_radps"].get<double>() > 3.0) moved = true;
    if (commands > 0 && l["watchdog_stopped"].get<bool>()) {
      stop = &l;
      break;
    }
  }
  EXPECT_EQ(commands, 12U);
  EXPECT_TRUE(moved);
  ASSERT_NE(stop, nullptr);
  const double t_stop = (*stop)["mono_s"].get<double>();
  EXPECT_GE(t_stop - last_applied, 0.25 - 1e-6);
  EXPECT_LE(t_stop - last_applied, 0.25 + 0.05 + 1e-6);
  EXPECT_EQ((*stop)["level_right"], 0);
  EXPECT_EQ((*stop)["cmd_right_radps"].get<double>(), 0.0);
  EXPECT_EQ((*stop)["counters"]["watchdog_trips"].get<int>(), trips_while_driven + 1);
  EXPECT_EQ((*stop)["counters"]["frames_rx_good"], 12);
}

TEST(Board, UnplugHangsUpThenANewPtyAndTheLinkFollow) {
  const TempDir dir;
  const auto link = dir / "board.tty";
  Board b(
      {"--exit-after", "5", "--link", link.string(), "--unplug-at", "0.5", "--unplug-for", "0.4"});
  const std::string first = b.pty();
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(std::filesystem::read_symlink(link), first);
  {
    Pc pc(link.string());
    const double t0 = now_s();
    EXPECT_FALSE(pc.read_for(2.0));  // hung up
    EXPECT_NEAR(now_s() - t0, 0.5, 0.15);
    EXPECT_GE(pc.reports.size(), 7U);
  }
  const std::string second = b.pty(2.0);
  ASSERT_FALSE(second.empty());
  EXPECT_EQ(std::filesystem::read_symlink(link), second);
  {
    Pc pc(link.string());
    ASSERT_TRUE(pc.read_for(1.0, 3));
    EXPECT_EQ(pc.reports.size(), 3U);
  }
  EXPECT_EQ(b.wait(5.0, true), 0);
  EXPECT_FALSE(std::filesystem::is_symlink(link));  // removed at exit
}

TEST(Board, DeadRadioThenReboot) {
  const TempDir dir;
  const auto trace_file = dir / "trace.jsonl";
  Board b({"--exit-after", "5", "--trace", trace_file.string(), "--dead-at", "0.4", "--dead-for",
           "0.5", "--reboot-at", "1.2"});
  const std::string path = b.pty();
  ASSERT_FALSE(path.empty());
  Pc pc(path);
  for (std::uint8_t k = 0; k < 32; ++k) {
    pc.send({k, 40, 40});
    ASSERT_TRUE(pc.read_for(0.05));
  }
  EXPECT_EQ(b.wait(5.0, true), 0);
  // The dead radio: a hole of about 0.5 s in the reports.
  double hole = 0.0;
  std::size_t reboot_at = 0;
  for (std::size_t i = 1; i < pc.reports.size(); ++i) {
    hole = std::max(hole, pc.reports[i].last_byte_s - pc.reports[i - 1].last_byte_s);
    if (pc.reports[i].frame.seq == 0 && reboot_at == 0) reboot_at = i;
  }
  EXPECT_NEAR(hole, 0.55, 0.06);
  // The reboot: frame seq, cycle and counters start again from 0.
  ASSERT_GT(reboot_at, 0U);
  EXPECT_EQ(pc.reports[reboot_at].frame.cycle, 0);
  EXPECT_EQ(pc.reports[reboot_at].frame.ticks_right, 0);
  EXPECT_GT(pc.reports[reboot_at - 1].frame.ticks_right, 1000);
  const auto trace = read_trace(trace_file);
  ASSERT_FALSE(trace.empty());
  const json& c = trace.back()["counters"];
  EXPECT_GT(c["rx_dead"].get<int>(), 50);
  EXPECT_GE(c["tx_dead"].get<int>(), 90);
  EXPECT_EQ(c["reboots"], 1);
  EXPECT_GE(c["watchdog_trips"].get<int>(), 1);  // 0.5 s without commands
  // The pose survives the reboot (the new board starts where the robot is).
  for (std::size_t i = 1; i < trace.size(); ++i) {
    if (trace[i]["boot"] == 1 && trace[i - 1]["boot"] == 0) {
      EXPECT_NEAR(trace[i]["x"].get<double>(), trace[i - 1]["x"].get<double>(), 0.02);
      EXPECT_LE(trace[i]["cycle"].get<int>(), 10);
    }
  }
}

/// A frame as sent, with the CRC computed over what is given (flags may be invalid).
std::vector<std::uint8_t> raw_command(std::uint8_t seq, std::uint8_t flags, std::uint8_t right,
                                      std::uint8_t left) {
  std::vector<std::uint8_t> f{0xA5, 0x13, seq, flags, right, left};
  const std::uint16_t crc = wmr::link::crc16_ccitt_false({f.data() + 1, f.size() - 1});
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  return f;
}

TEST(Board, RefusesWhatIsNotANewValidCommand) {
  const TempDir dir;
  const auto trace_file = dir / "trace.jsonl";
  Board b({"--exit-after", "5", "--trace", trace_file.string()});
  const std::string path = b.pty();
  ASSERT_FALSE(path.empty());
  Pc pc(path);
  pc.send({0, 10, 10});
  pc.send({0, 20, 20});                     // a repeat
  pc.send_raw(raw_command(1, 0x04, 5, 5));  // a reserved flag bit: bad payload
  auto bad_crc = raw_command(1, 0, 5, 5);
  bad_crc.back() ^= 0x01;
  pc.send_raw(bad_crc);
  pc.send_raw({0xA5, 0x17, 0x00});  // a command type with a wrong length
  const auto enc = wmr::link::encode(EncoderFrame{3, 100, 200, 7});
  pc.send_raw({enc.bytes.begin(), enc.bytes.begin() + static_cast<long>(enc.size)});
  pc.send({200, 40, 40});  // old: 200 frames behind
  pc.send({1, 30, -30});
  ASSERT_TRUE(pc.read_for(0.5));
  EXPECT_EQ(b.wait(5.0, true), 0);
  const auto trace = read_trace(trace_file);
  ASSERT_FALSE(trace.empty());
  std::vector<std::pair<int, int>> applied;
  for (const json& l : trace) {
    for (const json& c : l["commands"]) {
      applied.emplace_back(c["level_right"].get<int>(), c["level_left"].get<int>());
    }
  }
  EXPECT_EQ(applied, (std::vector<std::pair<int, int>>{{10, 10}, {30, -30}}));
  const json& c = trace.back()["counters"];
  EXPECT_EQ(c["frames_rx_good"], 2);
  EXPECT_EQ(c["refused_repeat"], 1);
  EXPECT_EQ(c["refused_bad_payload"], 1);
  EXPECT_EQ(c["refused_bad_crc"], 1);
  EXPECT_EQ(c["refused_bad_length"], 1);
  EXPECT_EQ(c["refused_not_command"], 1);
  EXPECT_EQ(c["refused_old"], 1);
}

TEST(Board, GarbledLinkIsRefusedNotApplied) {
  const TempDir dir;
  const auto trace_file = dir / "trace.jsonl";
  Board b({"--exit-after", "5", "--trace", trace_file.string(), "--drop-bytes", "0.03",
           "--flip-bits", "0.03", "--noise-bursts", "4", "--fault-seed", "7"});
  const std::string path = b.pty();
  ASSERT_FALSE(path.empty());
  Pc pc(path);
  for (std::uint8_t k = 0; k < 40; ++k) {
    pc.send({k, 30, -30});
    ASSERT_TRUE(pc.read_for(0.05));
  }
  EXPECT_EQ(b.wait(5.0, true), 0);
  // The PC's decoder refuses garbled reports and resynchronises; many still arrive.
  EXPECT_GT(pc.decoder.stats().rejected + pc.decoder.stats().bytes_skipped, 0U);
  EXPECT_GT(pc.reports.size(), 8U);
  EXPECT_LT(pc.reports.size(), 38U);
  const auto trace = read_trace(trace_file);
  ASSERT_FALSE(trace.empty());
  const json& c = trace.back()["counters"];
  EXPECT_GT(c["rx_dropped"].get<int>(), 0);
  EXPECT_GT(c["tx_dropped"].get<int>(), 0);
  EXPECT_GT(c["tx_flipped"].get<int>(), 0);
  EXPECT_GT(c["noise_bytes"].get<int>(), 0);
  EXPECT_GT(c["reports_damaged"].get<int>(), 0);
  EXPECT_LT(c["frames_rx_good"].get<int>(), 40);
  EXPECT_GT(c["frames_rx_good"].get<int>(), 20);
  // Only whole, valid commands were applied: every applied level is the one sent.
  for (const json& l : trace) {
    for (const json& cmd : l["commands"]) {
      EXPECT_EQ(cmd["level_right"], 30);
      EXPECT_EQ(cmd["level_left"], -30);
    }
  }
}

/// The commands of the lockstep runs: a drive with turns, a reversal and a stop.
CommandFrame lockstep_command(std::uint32_t k) {
  CommandFrame f;
  f.seq = static_cast<std::uint8_t>(k);
  const double s = std::sin(0.07 * static_cast<double>(k));
  f.level_right = static_cast<std::int16_t>(std::lround(120.0 + 90.0 * s));
  f.level_left = static_cast<std::int16_t>(std::lround(120.0 - 90.0 * s));
  if (k >= 150) f.level_left = static_cast<std::int16_t>(-f.level_left);
  if (k >= 250) f = {f.seq, 0, 0};
  return f;
}

void lockstep_equals_in_process(const std::string& profile) {
  constexpr std::uint32_t kPeriods = 300;
  constexpr std::uint64_t kSeed = 3;
  const wmr::Pose2 start{-1.0, 0.5, 0.3};
  const TempDir dir;
  const auto trace_file = dir / "trace.jsonl";
  Board b({"--lockstep", "--profile", profile, "--seed", std::to_string(kSeed), "--initial-pose",
           "-1,0.5,0.3", "--trace", trace_file.string()});
  const std::string path = b.pty();
  ASSERT_FALSE(path.empty());

  // The in-process twin: the simulator's configuration of the profile, radio losses off.
  const wmr::sim::RunConfig rc = wmr::sim::make_run_config(profile, kSeed);
  wmr::robot::EmulatorDriverConfig cfg;
  cfg.board.emulator = rc.robot;
  cfg.board.watchdog_s = 0.25;
  cfg.uplink = rc.uplink;
  cfg.downlink = rc.downlink;
  wmr::robot::EmulatorDriver twin(cfg, start);

  Pc pc(path);
  for (std::uint32_t k = 0; k < kPeriods; ++k) {
    // Exactly one report a period, and nothing more until the command is sent.
    ASSERT_TRUE(pc.read_for(2.0, 1));
    ASSERT_EQ(pc.reports.size(), k + 1) << "period " << k;
    if (k < 5) {
      ASSERT_TRUE(pc.read_for(0.03));
      EXPECT_EQ(pc.bytes.size(), 10U * (k + 1)) << "period " << k;
    }
    const double t = static_cast<double>(k) * rc.period_s;
    const auto report = twin.read(k, t);
    ASSERT_TRUE(report.has_value());
    const EncoderFrame& got = pc.reports.back().frame;
    EXPECT_EQ(got.seq, static_cast<std::uint8_t>(k));
    EXPECT_EQ(got.cycle, static_cast<std::uint8_t>(k * 10));
    ASSERT_EQ(got.ticks_right, report->sample.ticks_right) << "period " << k;
    ASSERT_EQ(got.ticks_left, report->sample.ticks_left) << "period " << k;
    const CommandFrame cmd = lockstep_command(k);
    pc.send(cmd);
    twin.write({wmr::robot::level_speed(cfg.board.emulator, cmd.level_right),
                wmr::robot::level_speed(cfg.board.emulator, cmd.level_left)},
               report->delivered_at_s);
    twin.finish_period(static_cast<double>(k + 1) * rc.period_s);
  }
  ASSERT_TRUE(pc.read_for(2.0, 1));  // the report of period kPeriods
  EXPECT_EQ(b.wait(5.0, true), 0);
  const auto trace = read_trace(trace_file);
  ASSERT_EQ(trace.size(), kPeriods);
  const wmr::Pose2& p = twin.emulator()->true_pose();
  EXPECT_EQ(trace.back()["x"].get<double>(), p.x);  // bit for bit
  EXPECT_EQ(trace.back()["y"].get<double>(), p.y);
  EXPECT_EQ(trace.back()["theta"].get<double>(), p.theta);
  EXPECT_EQ(trace.back()["cycle"], twin.board().cycles());
  EXPECT_EQ(trace.back()["counters"]["frames_rx_good"], kPeriods);
  EXPECT_EQ(trace.back()["counters"]["superseded"], twin.status().counters.superseded);
  EXPECT_GT(std::hypot(p.x - start.x, p.y - start.y), 1.0);  // it did drive
}

TEST(Board, LockstepSupermarioEqualsTheInProcessEmulator) {
  lockstep_equals_in_process("supermario");
}

TEST(Board, LockstepIdealEqualsTheInProcessEmulator) {
  lockstep_equals_in_process("ideal");
}

}  // namespace
