// wmr-bench-latency: round-trip latency of a wheel command between two processes, through the
// bus and straight on each vendor's API (the baseline), plus Cyclone's own `ddsperf ping/pong`.
// The pong side is this program again (--role pong), spawned and stopped by PID.
//
//   wmr-bench-latency [--samples 10000] [--warmup 1000] [--cases a,b,...] [--domain 110]
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pingpong.hpp"
#include "wmr/bus/participant.hpp"
#include "wmr/config/cli_checks.hpp"

extern char** environ;

namespace wmr::bus::bench {
namespace {

using Clock = std::chrono::steady_clock;
std::atomic<bool> g_stop{false};

void on_signal(int) {
  g_stop = true;
}

// ---- child processes, by PID ----

class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::vector<std::string>& env_overrides,
        int stdout_fd = -1) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::vector<std::string> env_storage;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string kv = *e;
      bool overridden = false;
      for (const auto& o : env_overrides) {
        if (kv.substr(0, kv.find('=') + 1) == o.substr(0, o.find('=') + 1)) overridden = true;
      }
      if (!overridden) env_storage.push_back(kv);
    }
    for (const auto& o : env_overrides) env_storage.push_back(o);
    std::vector<char*> envp;
    for (auto& e : env_storage) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (stdout_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stdout_fd, STDOUT_FILENO);
    const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  ~Child() { stop(std::chrono::seconds(5)); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  /// Waits up to `grace` for the child to exit, then SIGTERM, then SIGKILL. Returns its status.
  int stop(std::chrono::milliseconds grace) {
    if (pid_ <= 0) return status_;
    const auto reap = [&](std::chrono::milliseconds t) {
      const auto deadline = Clock::now() + t;
      while (Clock::now() < deadline) {
        if (::waitpid(pid_, &status_, WNOHANG) == pid_) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      return false;
    };
    if (!reap(grace)) {
      ::kill(pid_, SIGTERM);
      if (!reap(std::chrono::seconds(3))) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status_, 0);
      }
    }
    pid_ = -1;
    return status_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
};

std::string self_exe() {
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) throw std::runtime_error("cannot find /proc/self/exe");
  return std::string(buf.data(), static_cast<std::size_t>(n));
}

// ---- statistics ----

struct Stats {
  std::size_t n = 0;
  double median_us = NAN;
  double p99_us = NAN;
  double max_us = NAN;
  std::size_t timeouts = 0;
  bool halved_source = false;  ///< ddsperf: the tool reports half round trips
};

Stats stats_of(std::vector<std::int64_t> rtt_ns) {
  Stats s;
  s.n = rtt_ns.size();
  if (rtt_ns.empty()) return s;
  std::sort(rtt_ns.begin(), rtt_ns.end());
  const auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(rtt_ns.size()))) - 1;
    return static_cast<double>(rtt_ns[std::min(i, rtt_ns.size() - 1)]) / 1e3;
  };
  s.median_us = at(0.5);
  s.p99_us = at(0.99);
  s.max_us = static_cast<double>(rtt_ns.back()) / 1e3;
  return s;
}

// ---- cases ----

struct Case {
  std::string name;
  EndpointSpec ping;
  EndpointSpec pong;
  std::string baseline;  ///< the raw case this bus case is compared with
};

std::vector<Case> all_cases(std::uint32_t domain) {
  const auto spec = [&](const char* impl, const char* backend, const char* transport) {
    return EndpointSpec{impl, backend, transport, domain};
  };
  return {
      {"raw/fastdds-shm", spec("raw", "fastdds", "shm"), spec("raw", "fastdds", "shm"), ""},
      {"bus/fastdds-shm", spec("bus", "fastdds", "shm"), spec("bus", "fastdds", "shm"),
       "raw/fastdds-shm"},
      {"raw/fastdds-udp", spec("raw", "fastdds", "udp"), spec("raw", "fastdds", "udp"), ""},
      {"bus/fastdds-udp", spec("bus", "fastdds", "udp"), spec("bus", "fastdds", "udp"),
       "raw/fastdds-udp"},
      {"raw/cyclonedds", spec("raw", "cyclonedds", "udp"), spec("raw", "cyclonedds", "udp"), ""},
      {"bus/cyclonedds", spec("bus", "cyclonedds", "udp"), spec("bus", "cyclonedds", "udp"),
       "raw/cyclonedds"},
      {"ddsperf", {}, {}, ""},
      {"bus/fastdds>cyclonedds", spec("bus", "fastdds", "udp"), spec("bus", "cyclonedds", "udp"),
       ""},
      {"bus/cyclonedds>fastdds", spec("bus", "cyclonedds", "udp"), spec("bus", "fastdds", "udp"),
       ""},
  };
}

std::vector<std::string> pong_args(const EndpointSpec& s) {
  return {self_exe(),
          "--role",
          "pong",
          "--impl",
          s.impl,
          "--backend",
          s.backend,
          "--transport",
          s.transport,
          "--domain",
          std::to_string(s.domain),
          "--parent-pid",
          std::to_string(::getpid())};
}

/// Round trips of one run, ns; `timeouts` counts pings without an echo within 1 s.
std::vector<std::int64_t> run_pingpong(const Case& c, std::size_t samples, std::size_t warmup,
                                       std::size_t& timeouts) {
  Child pong(pong_args(c.pong), {});
  auto ping = make_endpoint(Role::kPing, c.ping);
  if (!ping->wait_matched(std::chrono::seconds(15))) {
    throw std::runtime_error(c.name + ": the pong side did not match within 15 s");
  }
  std::vector<std::int64_t> rtt;
  rtt.reserve(samples);
  std::uint32_t seq = 0;
  for (std::size_t i = 0; i < warmup + samples && !g_stop; ++i) {
    ++seq;
    const auto t0 = Clock::now();
    ping->send(seq);
    if (!ping->wait_for(seq, std::chrono::seconds(1))) {
      ++timeouts;
      continue;
    }
    const auto dt = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0);
    if (i >= warmup) rtt.push_back(dt.count());
  }
  ping->send(kStopSeq);
  pong.stop(std::chrono::seconds(5));
  return rtt;
}

/// Cyclone's own tool. ddsperf prints, once a second, statistics of half the round trip; the
/// table shows them doubled (round trip). Median: count-weighted mean of the per-second medians;
/// p99: the largest per-second p99; max: the largest max. The first second is warm-up.
Stats run_ddsperf(std::uint32_t domain, std::size_t samples) {
  const std::string uri = "CYCLONEDDS_URI=file://" + deploy_dir() + "/dds/cyclonedds_loopback.xml";
  const int seconds = static_cast<int>(std::max<std::size_t>(3, samples / 10000 + 3));
  const std::string d = std::to_string(domain);
  const int devnull = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  Child pong({"ddsperf", "-D", std::to_string(seconds + 2), "-i", d, "pong", "waitset"}, {uri},
             devnull);
  ::close(devnull);
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe");
  std::string out;
  {
    Child ping({"ddsperf", "-D", std::to_string(seconds), "-i", d, "ping", "waitset"}, {uri},
               fds[1]);
    ::close(fds[1]);
    char buf[4096];
    ssize_t n = 0;
    while ((n = ::read(fds[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    ::close(fds[0]);
    ping.stop(std::chrono::seconds(seconds + 5));
  }
  pong.stop(std::chrono::seconds(5));
  static const std::regex line(
      R"(mean ([0-9.]+)us min ([0-9.]+)us 50% ([0-9.]+)us 90% ([0-9.]+)us 99% ([0-9.]+)us max ([0-9.]+)us cnt ([0-9]+))");
  Stats s;
  s.halved_source = true;
  double weighted = 0.0;
  double p99 = 0.0;
  double mx = 0.0;
  bool first = true;
  std::istringstream lines(out);
  std::string l;
  while (std::getline(lines, l)) {
    std::smatch m;
    if (!std::regex_search(l, m, line)) continue;
    if (first) {
      first = false;
      continue;
    }
    const auto cnt = std::stoul(m[7]);
    s.n += cnt;
    weighted += 2.0 * std::stod(m[3]) * static_cast<double>(cnt);
    p99 = std::max(p99, 2.0 * std::stod(m[5]));
    mx = std::max(mx, 2.0 * std::stod(m[6]));
  }
  if (s.n > 0) {
    s.median_us = weighted / static_cast<double>(s.n);
    s.p99_us = p99;
    s.max_us = mx;
  }
  return s;
}

// ---- the pong side ----

int run_pong(const EndpointSpec& spec, pid_t parent) {
  auto pong = make_endpoint(Role::kPong, spec);
  bool stop = false;
  auto last = Clock::now();
  while (!stop && !g_stop) {
    if (pong->serve(std::chrono::milliseconds(100), stop)) {
      last = Clock::now();
    } else if (::getppid() != parent || Clock::now() - last > std::chrono::seconds(60)) {
      break;  // orphaned or idle: leave cleanly
    }
  }
  return 0;
}

std::string fmt(double v) {
  if (std::isnan(v)) return "–";
  std::ostringstream os;
  os << std::fixed << std::setprecision(v < 100 ? 1 : 0) << v;
  return os.str();
}

std::string describe_case(const Case& c) {
  if (c.name == "ddsperf") return "ddsperf ping ↔ ddsperf pong (Cyclone, waitset)";
  const auto side = [](const EndpointSpec& s) {
    return s.impl + " " + s.backend + (s.backend == "fastdds" ? "/" + s.transport : "");
  };
  return side(c.ping) + " ↔ " + side(c.pong);
}

}  // namespace
}  // namespace wmr::bus::bench

int main(int argc, char** argv) {
  using namespace wmr::bus::bench;
  CLI::App app{"Round-trip latency of a wheel command between two processes (loopback only)"};
  std::size_t samples = 10000;
  std::size_t warmup = 1000;
  std::uint32_t domain = 110;
  std::string cases_csv;
  std::size_t rounds = 1;
  std::vector<std::string> backends{"fastdds", "cyclonedds"};
  std::string role = "ping";
  EndpointSpec pong_spec;
  int parent = 0;
  app.add_option("--samples", samples, "measured round trips per case (after warm-up)")
      ->transform(wmr::config::cli::integer(1, 100000000));
  app.add_option("--warmup", warmup, "round trips before measuring")
      ->transform(wmr::config::cli::integer(0, 100000000));
  app.add_option("--rounds", rounds,
                 "run the list of cases this many times, interleaved, pooling the round trips "
                 "(spreads a passing load evenly over bus and raw cases)")
      ->check(CLI::Range(1, 20))
      ->transform(wmr::config::cli::integer(1, 1000));
  app.add_option("--domain", domain, "first DDS domain id; case i uses domain + i")
      ->transform(wmr::config::cli::integer(0, wmr::bus::kMaxDomainId - 9u));
  app.add_option("--cases", cases_csv,
                 "comma-separated cases (default: all): raw/fastdds-shm, bus/fastdds-shm, "
                 "raw/fastdds-udp, bus/fastdds-udp, raw/cyclonedds, bus/cyclonedds, ddsperf, "
                 "bus/fastdds>cyclonedds, bus/cyclonedds>fastdds");
  app.add_option("--backends", backends,
                 "only cases whose both sides use these backends (ddsperf counts as cyclonedds)")
      ->delimiter(',')
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  auto* internal = app.add_option_group("internal", "the spawned pong side");
  internal->add_option("--role", role)->check(CLI::IsMember({"ping", "pong"}));
  internal->add_option("--impl", pong_spec.impl)->check(CLI::IsMember({"bus", "raw"}));
  internal->add_option("--backend", pong_spec.backend)
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  internal->add_option("--transport", pong_spec.transport)->check(CLI::IsMember({"shm", "udp"}));
  internal->add_option("--parent-pid", parent);
  CLI11_PARSE(app, argc, argv);

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  try {
    if (role == "pong") {
      pong_spec.domain = domain;
      return run_pong(pong_spec, static_cast<pid_t>(parent));
    }
    auto cases = all_cases(domain);
    if (!cases_csv.empty()) {
      std::vector<Case> chosen;
      std::stringstream ss(cases_csv);
      std::string name;
      while (std::getline(ss, name, ',')) {
        auto it =
            std::find_if(cases.begin(), cases.end(), [&](const Case& c) { return c.name == name; });
        if (it == cases.end()) {
          std::cerr << "unknown case '" << name << "'; see --help\n";
          return 2;
        }
        chosen.push_back(*it);
      }
      cases = chosen;
    }
    const auto allowed = [&](const std::string& b) {
      return std::find(backends.begin(), backends.end(), b) != backends.end();
    };
    std::erase_if(cases, [&](const Case& c) {
      if (c.name == "ddsperf") return !allowed("cyclonedds");
      return !allowed(c.ping.backend) || !allowed(c.pong.backend);
    });
    std::map<std::string, Stats> results;
    std::map<std::string, std::vector<std::int64_t>> pooled;
    std::map<std::string, std::size_t> lost;
    std::map<std::string, std::vector<Stats>> ddsperf_runs;
    for (std::size_t round = 0; round < rounds && !g_stop; ++round) {
      std::uint32_t index = 0;
      for (auto& c : cases) {
        if (g_stop) break;
        const std::uint32_t d = domain + index++;
        c.ping.domain = d;
        c.pong.domain = d;
        std::cerr << "round " << round + 1 << "/" << rounds << ": " << c.name << " on domain " << d
                  << " ..." << std::endl;
        if (c.name == "ddsperf") {
          ddsperf_runs[c.name].push_back(run_ddsperf(d, samples));
        } else {
          auto r = run_pingpong(c, samples, warmup, lost[c.name]);
          auto& all = pooled[c.name];
          all.insert(all.end(), r.begin(), r.end());
        }
      }
    }
    for (auto& [name, rtt] : pooled) {
      results[name] = stats_of(std::move(rtt));
      results[name].timeouts = lost[name];
    }
    for (const auto& [name, runs] : ddsperf_runs) {
      // Pooled like the others: count-weighted median, worst p99 and max.
      Stats s = runs.front();
      double weighted = 0.0;
      s.n = 0;
      for (const auto& r : runs) {
        s.n += r.n;
        weighted += r.median_us * static_cast<double>(r.n);
        s.p99_us = std::max(s.p99_us, r.p99_us);
        s.max_us = std::max(s.max_us, r.max_us);
      }
      s.median_us = s.n > 0 ? weighted / static_cast<double>(s.n) : NAN;
      results[name] = s;
    }
    std::cout << "\n| case | ping ↔ pong | round trips | RTT median µs | RTT p99 µs | RTT max µs "
                 "| one-hop p99 µs | bus / raw (median, p99) |\n"
                 "|---|---|---:|---:|---:|---:|---:|---|\n";
    bool hop_ok = true;
    for (const auto& c : cases) {
      const auto it = results.find(c.name);
      if (it == results.end()) continue;
      const Stats& s = it->second;
      std::string ratio = "";
      if (!c.baseline.empty() && results.count(c.baseline) != 0) {
        const Stats& b = results.at(c.baseline);
        std::ostringstream r;
        r << std::fixed << std::setprecision(2) << s.median_us / b.median_us << "×, "
          << s.p99_us / b.p99_us << "×";
        ratio = r.str();
      }
      if (c.name.rfind("bus/", 0) == 0 && s.p99_us / 2.0 > 200.0) hop_ok = false;
      std::cout << "| " << c.name << " | " << describe_case(c) << " | " << s.n
                << (s.timeouts > 0 ? " (" + std::to_string(s.timeouts) + " lost)" : "") << " | "
                << fmt(s.median_us) << " | " << fmt(s.p99_us) << " | " << fmt(s.max_us) << " | "
                << fmt(s.p99_us / 2.0) << " | " << ratio << " |\n";
    }
    std::cout << "\none-hop p99 (RTT p99 / 2) of every bus case ≤ 200 µs: "
              << (hop_ok ? "yes" : "NO") << "\ncommand:";
    for (int i = 0; i < argc; ++i) std::cout << ' ' << argv[i];
    std::cout << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "wmr-bench-latency: " << e.what() << "\n";
    return 1;
  }
}
