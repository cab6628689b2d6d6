// wmr-bench-serial (tools/wmr bench serial): the serial path measured through a pty against
// wmr-board, beside what the in-process radio model predicts for the same frames
// (docs/PERFORMANCE.md, "The serial link").
//
//   wmr-bench-serial [--periods N] [--baud B] [--period-s T] [--json]
//
// The serial driver (the robot process's own code, libs/serial) runs a 20 Hz loop against
// `wmr-board --trace`: it waits for each report, answers it at once with a command frame, and
// notes on the monotonic clock when each report was decoded and each command was written. The
// board's trace gives, on the same clock, when each report was latched and each command was
// released from the wire and applied at its inner step of T_c. Measured and modelled:
//  - report → server: decoded − latched; model: link::RadioLink's arrival (10 bytes at B bit/s);
//  - command → wheels applied: applied − written; model: RadioLink's arrival (8 bytes), then the
//    first inner step of the board at or after it (robot::EmulatorDriver's rule).
// Also the link's utilisation each way (of B/10 bytes/s), and CPU and peak RSS of the driver
// (this process) and the board.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "launch/launcher.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/link/radio_link.hpp"
#include "wmr/serial/serial_driver.hpp"
#include "wmr/serial/tty.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double mono_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Nearest-rank quantile of `v` (sorted copy).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(i, 1, v.size()) - 1];
}

json stats_ms(const std::vector<double>& s) {
  return {{"count", s.size()},
          {"median_ms", 1e3 * quantile(s, 0.5)},
          {"p99_ms", 1e3 * quantile(s, 0.99)},
          {"max_ms", 1e3 * quantile(s, 1.0)}};
}

struct Options {
  int periods = 400;
  int baud = 4800;
  double period_s = 0.05;
  bool json = false;
};

int run(const Options& o) {
  std::string tmpl = (fs::temp_directory_path() / "wmr-bench-serial-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  const fs::path dir = tmpl;
  const fs::path link = dir / "board.tty";
  const fs::path trace = dir / "board.jsonl";
  const std::string board = (wmr::launch::self_dir() / "wmr-board").string();
  const std::string baud = std::to_string(o.baud);
  const std::string period = std::to_string(o.period_s);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(board.c_str(), board.c_str(), "--link", link.c_str(), "--trace", trace.c_str(),
            "--baud", baud.c_str(), "--period-s", period.c_str(), "--profile", "supermario",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  struct Cleanup {
    pid_t pid;
    fs::path dir;
    ~Cleanup() {
      if (pid > 0) {
        ::kill(pid, SIGTERM);
        ::waitpid(pid, nullptr, 0);
      }
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{pid, dir};
  for (int i = 0; i < 200 && !fs::exists(link); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!fs::exists(link)) throw std::runtime_error(board + " made no pty (" + link.string() + ")");

  wmr::serial::SerialDriverConfig c;
  c.device = link.string();
  c.baud = o.baud;
  wmr::serial::SerialDriver driver(c, mono_s());
  std::vector<double> decoded;  // when each report was complete at the driver
  std::vector<double> written;  // when each command frame was handed to the tty
  rusage ru0{};
  ::getrusage(RUSAGE_SELF, &ru0);
  const double t0 = mono_s();
  double board_user0 = 0.0;
  double board_sys0 = 0.0;
  wmr::launch::read_cpu_times(pid, board_user0, board_sys0);
  for (int k = 0; k < o.periods;) {
    if (!driver.poll_input(mono_s())) {
      pollfd p{driver.wait_fd(), POLLIN, 0};
      (void)::poll(&p, 1, 200);
      if (mono_s() - t0 > 5.0 + 2.0 * o.periods * o.period_s) {
        throw std::runtime_error("the board stopped reporting");
      }
      continue;
    }
    const auto r = driver.read(static_cast<std::uint32_t>(k), mono_s());
    if (!r) continue;
    decoded.push_back(r->delivered_at_s);
    // A slow sine on both wheels, answered at once (the controller's compute is not measured).
    const double w = 3.0 * std::sin(0.05 * k);
    driver.write({w, -w}, mono_s());
    written.push_back(mono_s());
    driver.finish_period(mono_s());
    ++k;
  }
  // The last command must reach the board: let a period pass.
  std::this_thread::sleep_for(std::chrono::duration<double>(2 * o.period_s));
  const double wall = mono_s() - t0;
  rusage ru1{};
  ::getrusage(RUSAGE_SELF, &ru1);
  auto tv = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  const double self_cpu = tv(ru1.ru_utime) - tv(ru0.ru_utime) + tv(ru1.ru_stime) - tv(ru0.ru_stime);
  double bu = 0.0;
  double bs = 0.0;
  wmr::launch::read_cpu_times(pid, bu, bs);
  const double board_cpu = bu + bs - board_user0 - board_sys0;
  const long board_rss = wmr::launch::read_vm_hwm_kib(pid);
  const long self_rss = ru1.ru_maxrss;
  const wmr::robot::LinkStatus link_status = driver.status();
  ::kill(pid, SIGTERM);
  ::waitpid(pid, nullptr, 0);
  cleanup.pid = -1;

  // The board's side of the same frames.
  std::vector<double> latched;       // reports sent whole, in order
  std::map<double, double> sent_of;  // latch time → when the board wrote the report's last byte
  std::vector<double> released;      // commands, in order
  std::vector<double> applied;
  std::vector<double> steps;  // inner step times seen (for the grid's phase)
  std::uint64_t bytes_rx = 0;
  std::uint64_t bytes_tx = 0;
  std::ifstream f(trace);
  for (std::string line; std::getline(f, line);) {
    const json j = json::parse(line, nullptr, false);
    if (!j.is_object()) continue;
    if (j.value("report_state", "") == "sent" && j["report_latched_s"].is_number()) {
      latched.push_back(j["report_latched_s"].get<double>());
      if (j["report_sent_s"].is_number()) {
        sent_of[latched.back()] = j["report_sent_s"].get<double>();
      }
    }
    if (j.contains("commands") && j["commands"].is_array()) {
      for (const auto& cmd : j["commands"]) {
        released.push_back(cmd["released_s"].get<double>());
        applied.push_back(cmd["applied_s"].get<double>());
      }
    }
    if (j.contains("counters")) {
      bytes_rx = j["counters"].value("bytes_rx", bytes_rx);
      bytes_tx = j["counters"].value("bytes_tx", bytes_tx);
    }
  }
  // Reports: each decoded report is the board's newest latched before it (the latency, about
  // 21 ms, is less than a period).
  wmr::link::RadioLinkConfig radio;
  radio.bit_rate_bps = o.baud;
  wmr::link::RadioLink up(radio);
  wmr::link::RadioLink down(radio);
  std::sort(latched.begin(), latched.end());
  std::vector<double> report_measured;
  std::vector<double> report_model;
  std::vector<double> board_measured;  // latched → the board wrote the last byte (its pacing)
  std::vector<double> board_model;
  std::vector<double> pickup;  // the board wrote the last byte → the driver decoded the frame
  std::vector<double> pickup_model;
  for (const double d : decoded) {
    const auto it = std::lower_bound(latched.begin(), latched.end(), d);
    if (it == latched.begin()) continue;
    const double l = *std::prev(it);
    report_measured.push_back(d - l);
    const double model = *up.transmit(l, 10) - l;
    report_model.push_back(model);
    if (const auto s_it = sent_of.find(l); s_it != sent_of.end()) {
      board_measured.push_back(s_it->second - l);
      board_model.push_back(model);
      pickup.push_back(d - s_it->second);
      pickup_model.push_back(0.0);
    }
  }
  // Commands: every one written was applied, in order. The board's inner steps lie on a 5 ms
  // grid; its phase is that of the applied times.
  const double tc = 0.005;
  std::vector<double> phases;
  for (const double a : applied) phases.push_back(std::fmod(a, tc));
  const double phase = quantile(phases, 0.5);
  std::vector<double> cmd_measured;
  std::vector<double> cmd_model;
  std::vector<double> wire_measured;
  std::vector<double> wire_model;
  for (std::size_t i = 0; i < written.size() && i < applied.size(); ++i) {
    const double arrival = *down.transmit(written[i], 8);
    const double step = phase + tc * std::ceil((arrival - phase) / tc - 1e-9);
    cmd_measured.push_back(applied[i] - written[i]);
    cmd_model.push_back(step - written[i]);
    wire_measured.push_back(released[i] - written[i]);
    wire_model.push_back(arrival - written[i]);
  }
  const double budget = o.baud / 10.0;
  json out;
  out["periods"] = o.periods;
  out["baud"] = o.baud;
  out["period_s"] = o.period_s;
  out["wall_s"] = wall;
  auto pair = [](const std::vector<double>& m, const std::vector<double>& p) {
    json j;
    j["measured"] = stats_ms(m);
    j["model"] = stats_ms(p);
    j["median_diff_percent"] = 100.0 * (quantile(m, 0.5) - quantile(p, 0.5)) / quantile(p, 0.5);
    j["p99_diff_percent"] = 100.0 * (quantile(m, 0.99) - quantile(p, 0.99)) / quantile(p, 0.99);
    return j;
  };
  out["report_to_server"] = pair(report_measured, report_model);
  out["report_board_write_end"] = pair(board_measured, board_model);
  out["report_driver_pickup"] = {{"measured", stats_ms(pickup)}};
  out["command_to_wire_end"] = pair(wire_measured, wire_model);
  out["command_to_applied"] = pair(cmd_measured, cmd_model);
  out["link"] = {{"uplink_bytes_per_s", static_cast<double>(bytes_tx) / wall},
                 {"downlink_bytes_per_s", static_cast<double>(bytes_rx) / wall},
                 {"budget_bytes_per_s", budget},
                 {"uplink_utilisation", static_cast<double>(bytes_tx) / wall / budget},
                 {"downlink_utilisation", static_cast<double>(bytes_rx) / wall / budget},
                 {"driver_crc_errors", link_status.counters.crc_errors},
                 {"driver_seq_gaps", link_status.counters.seq_gaps},
                 {"driver_superseded", link_status.counters.superseded}};
  out["cpu_percent"] = {{"driver", 100.0 * self_cpu / wall}, {"board", 100.0 * board_cpu / wall}};
  out["peak_rss_kib"] = {{"driver", self_rss}, {"board", board_rss}};
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("serial link through a pty at %d bit/s, %d periods of %.3f s (%.1f s wall)\n", o.baud,
              o.periods, o.period_s, wall);
  std::printf("%-22s %10s %10s %10s %10s %8s %8s\n", "ms", "median", "p99", "model med",
              "model p99", "diff med", "diff p99");
  for (const char* k : {"report_to_server", "command_to_wire_end", "command_to_applied"}) {
    const json& j = out[k];
    std::printf("%-22s %10.3f %10.3f %10.3f %10.3f %7.1f%% %7.1f%%\n", k,
                j["measured"]["median_ms"].get<double>(), j["measured"]["p99_ms"].get<double>(),
                j["model"]["median_ms"].get<double>(), j["model"]["p99_ms"].get<double>(),
                j["median_diff_percent"].get<double>(), j["p99_diff_percent"].get<double>());
  }
  const json& pk = out["report_driver_pickup"]["measured"];
  std::printf("%-22s %10.3f %10.3f  (the board's pacing: latched -> last byte written)\n",
              "  of which board",
              out["report_board_write_end"]["measured"]["median_ms"].get<double>(),
              out["report_board_write_end"]["measured"]["p99_ms"].get<double>());
  std::printf("%-22s %10.3f %10.3f  (last byte written -> frame decoded by the driver)\n",
              "  of which pickup", pk["median_ms"].get<double>(), pk["p99_ms"].get<double>());
  std::printf("link: up %.1f B/s (%.1f %% of %.0f), down %.1f B/s (%.1f %%)\n",
              out["link"]["uplink_bytes_per_s"].get<double>(),
              100 * out["link"]["uplink_utilisation"].get<double>(), budget,
              out["link"]["downlink_bytes_per_s"].get<double>(),
              100 * out["link"]["downlink_utilisation"].get<double>());
  std::printf("cpu: driver %.2f %%, board %.2f %%; peak RSS: driver %ld KiB, board %ld KiB\n",
              out["cpu_percent"]["driver"].get<double>(), out["cpu_percent"]["board"].get<double>(),
              self_rss, board_rss);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmr-bench-serial: the serial path through a pty against wmr-board, vs the model"};
  Options o;
  app.add_option("--periods", o.periods, "periods to measure")
      ->capture_default_str()
      ->check(CLI::Range(10, 1000000))
      ->transform(wmr::config::cli::integer(1, 10000000));
  app.add_option("--baud", o.baud, "bit/s of the line")
      ->capture_default_str()
      ->transform(wmr::config::cli::integer(1, 4000000));
  app.add_option("--period-s", o.period_s, "control period, s")
      ->capture_default_str()
      ->check(CLI::Range(0.005, 1.0))
      ->check(wmr::config::cli::number(0.005, 1, "s"));
  app.add_flag("--json", o.json, "print JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    (void)wmr::serial::baud_constant(o.baud);
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "wmr-bench-serial: " << e.what() << "\n";
    return 1;
  }
}
