// wmr-bench-recorder: the recorder's sustained throughput and cost (docs/PERFORMANCE.md).
//
//   wmr-bench-recorder [--robots N] [--rate HZ] [--seconds S] [--sweep] [--durable] [--domain D]
//                      [--backend B]
//   wmr-bench-recorder --publish-only [...]   the load alone, for another subscriber
//
// Starts a real wmr-recorder process (real time, robots r0..r{N-1}), publishes the seven
// per-period topics of every robot (wheel_cmd, encoders, ground_truth, pose, reference,
// control_state, clock) at HZ with their real-time QoS profiles for S seconds, stops the recorder
// (SIGINT) and reads the recording back: samples offered / recorded / lost, the recorder's CPU
// (user + system time over the load phase, from /proc/PID/stat), its peak RSS (VmHWM) and its
// commits' mean and longest duration (the recording's `commits` metadata; --durable: FULL sync).
// --sweep: 1 and 10 robots at 20 Hz, then 10 robots at rising rates until a sample is lost; the
// last lossless rate is the sustained throughput.

#include <signal.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "launch/launcher.hpp"
#include "wmr/bus/bus.hpp"
#include "wmr/component/component.hpp"
#include "wmr/telemetry/reader.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace bus = wmr::bus;
using SteadyClock = std::chrono::steady_clock;

struct Options {
  int robots = 1;
  double rate = 20.0;
  double seconds = 10.0;
  bool sweep = false;
  bool publish_only = false;
  bool durable = false;
};

struct Result {
  int robots = 0;
  double rate = 0.0;
  std::uint64_t offered = 0;
  std::uint64_t recorded = 0;
  std::uint64_t gaps = 0;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  double rss_mb = 0.0;
  double commit_mean_ms = 0.0;
  double commit_max_ms = 0.0;
};

double cpu_seconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream in(text.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double peak_rss_mb(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(f, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

/// The seven per-period writers of one robot.
struct RobotWriters {
  RobotWriters(bus::Participant& p, const std::string& r)
      : robot(r),
        wheel_cmd(p, bus::topic_name(r, bus::topics::kWheelCmd), bus::qos::kRadio),
        encoders(p, bus::topic_name(r, bus::topics::kEncoders), bus::qos::kRadio),
        truth(p, bus::topic_name(r, bus::topics::kGroundTruth), bus::qos::kTelemetry),
        pose(p, bus::topic_name(r, bus::topics::kPose), bus::qos::kState),
        reference(p, bus::topic_name(r, bus::topics::kReference), bus::qos::kState),
        control_state(p, bus::topic_name(r, bus::topics::kControlState), bus::qos::kTelemetry),
        clock(p, bus::topic_name(r, bus::topics::kClock), bus::qos::kCommand) {}
  static constexpr int kTopics = 7;

  bool matched(std::int32_t n) const {
    return wheel_cmd.status().matched >= n && encoders.status().matched >= n &&
           truth.status().matched >= n && pose.status().matched >= n &&
           reference.status().matched >= n && control_state.status().matched >= n &&
           clock.status().matched >= n;
  }

  void publish(std::uint32_t k, std::int64_t stamp) {
    bus::WheelCommand w;
    w.robot = robot;
    w.seq = k;
    w.stamp_ns = stamp;
    w.omega_right = 1.0 + 1e-3 * k;
    (void)wheel_cmd.write(w);
    bus::EncoderSample e;
    e.robot = robot;
    e.seq = k;
    e.stamp_ns = stamp;
    e.dphi_right = 0.05;
    e.ticks_right = static_cast<std::uint16_t>(k * 13);
    (void)encoders.write(e);
    bus::GroundTruth g;
    g.robot = robot;
    g.seq = k;
    g.stamp_ns = stamp;
    g.x = 1e-3 * k;
    (void)truth.write(g);
    bus::Pose ps;
    ps.robot = robot;
    ps.seq = k;
    ps.stamp_ns = stamp;
    ps.x = 1e-3 * k;
    (void)pose.write(ps);
    bus::ReferenceSample rs;
    rs.robot = robot;
    rs.seq = k;
    rs.stamp_ns = stamp;
    rs.x = 1e-3 * k;
    (void)reference.write(rs);
    bus::ControlState cs;
    cs.robot = robot;
    cs.seq = k;
    cs.stamp_ns = stamp;
    cs.law = "dfl";
    (void)control_state.write(cs);
    bus::Clock c;
    c.seq = k;
    c.sim_time_ns = stamp;
    c.step = k;
    c.measured = true;
    (void)clock.write(c);
  }

  std::string robot;
  bus::Writer<bus::WheelCommand> wheel_cmd;
  bus::Writer<bus::EncoderSample> encoders;
  bus::Writer<bus::GroundTruth> truth;
  bus::Writer<bus::Pose> pose;
  bus::Writer<bus::ReferenceSample> reference;
  bus::Writer<bus::ControlState> control_state;
  bus::Writer<bus::Clock> clock;
};

/// Waits until every writer of every robot has a reader (false after `timeout`), then half a
/// second more: the reader's side of discovery.
bool matched_within(const std::vector<std::unique_ptr<RobotWriters>>& writers,
                    std::chrono::seconds timeout) {
  const auto deadline = SteadyClock::now() + timeout;
  for (;;) {
    bool all = true;
    for (const auto& w : writers) all = all && w->matched(1);
    if (all) break;
    if (SteadyClock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return true;
}

/// Publishes `periods` periods of every robot at `rate`; returns when it started.
SteadyClock::time_point publish_periods(std::vector<std::unique_ptr<RobotWriters>>& writers,
                                        double rate, std::uint32_t periods) {
  const auto t0 = SteadyClock::now();
  for (std::uint32_t k = 0; k < periods; ++k) {
    std::this_thread::sleep_until(t0 + std::chrono::duration_cast<SteadyClock::duration>(
                                           std::chrono::duration<double>(k / rate)));
    const std::int64_t stamp =
        std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now() - t0).count();
    for (auto& w : writers) w->publish(k, stamp);
  }
  return t0;
}

/// --publish-only: the load alone, for another subscriber (tools/bench/bridge.sh measures
/// wmr-bridge with it): waits until every writer has a reader, then publishes.
int publish_only(wmr::component::Context& ctx, const Options& o) {
  std::vector<std::unique_ptr<RobotWriters>> writers;
  for (int r = 0; r < o.robots; ++r)
    writers.push_back(std::make_unique<RobotWriters>(*ctx.participant, "r" + std::to_string(r)));
  if (!matched_within(writers, std::chrono::seconds(15))) {
    throw std::runtime_error("no reader for every topic of r0..r" + std::to_string(o.robots - 1) +
                             " in 15 s (start the subscriber first, on the same domain)");
  }
  const auto periods = static_cast<std::uint32_t>(o.rate * o.seconds);
  const auto t0 = publish_periods(writers, o.rate, periods);
  std::printf("published %llu samples (%d robots x %d topics x %u periods) in %.2f s\n",
              static_cast<unsigned long long>(periods) * RobotWriters::kTopics *
                  static_cast<unsigned long long>(o.robots),
              o.robots, RobotWriters::kTopics, periods,
              std::chrono::duration<double>(SteadyClock::now() - t0).count());
  return 0;
}

Result measure(wmr::component::Context& ctx, int robots, double rate, double seconds,
               bool durable) {
  const fs::path dir =
      fs::temp_directory_path() / ("wmr-bench-recorder-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file =
      dir / ("r" + std::to_string(robots) + "_" + std::to_string(static_cast<int>(rate)) + ".db");
  for (const auto& p : {file, fs::path(file.string() + "-wal"), fs::path(file.string() + "-shm")})
    fs::remove(p);
  std::vector<std::string> args = {(wmr::launch::self_dir() / "wmr-recorder").string(),
                                   "--mode",
                                   "realtime",
                                   "--domain",
                                   std::to_string(ctx.participant->domain_id()),
                                   "--backend",
                                   std::string(ctx.participant->backend()),
                                   "--out",
                                   file.string(),
                                   "--log-level",
                                   "warn"};
  if (durable) args.push_back("--durable");
  for (int r = 0; r < robots; ++r) {
    args.push_back("--robot");
    args.push_back("r" + std::to_string(r));
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start " + args[0]);

  std::vector<std::unique_ptr<RobotWriters>> writers;
  for (int r = 0; r < robots; ++r)
    writers.push_back(std::make_unique<RobotWriters>(*ctx.participant, "r" + std::to_string(r)));
  if (!matched_within(writers, std::chrono::seconds(15))) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    throw std::runtime_error("the recorder did not match every writer in 15 s");
  }

  Result res;
  res.robots = robots;
  res.rate = rate;
  const auto periods = static_cast<std::uint32_t>(rate * seconds);
  const double cpu0 = cpu_seconds(pid);
  const auto t0 = publish_periods(writers, rate, periods);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last samples on their way
  res.wall_s = std::chrono::duration<double>(SteadyClock::now() - t0).count();
  res.cpu_s = cpu_seconds(pid) - cpu0;
  res.rss_mb = peak_rss_mb(pid);
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  writers.clear();
  res.offered = std::uint64_t{periods} * RobotWriters::kTopics * static_cast<std::uint64_t>(robots);
  const auto rec = wmr::telemetry::Recording::open(file);
  for (const auto& t : rec.topics()) {
    if (t.topic == "task" || t.topic == "task_status") continue;
    res.recorded += t.samples;
    res.gaps += t.seq_gaps;
  }
  const auto commits = nlohmann::json::parse(rec.meta("commits"));
  res.commit_mean_ms = commits.at("mean_ms").get<double>();
  res.commit_max_ms = commits.at("max_ms").get<double>();
  fs::remove_all(dir);
  return res;
}

void print(const Result& r) {
  const std::uint64_t lost = r.offered > r.recorded ? r.offered - r.recorded : 0;
  std::printf("%7d %8.0f %12.0f %10llu %10llu %8llu %9llu %9.1f %9.1f %10.2f %10.2f\n", r.robots,
              r.rate, static_cast<double>(r.offered) / (r.wall_s - 0.3),
              static_cast<unsigned long long>(r.offered),
              static_cast<unsigned long long>(r.recorded), static_cast<unsigned long long>(lost),
              static_cast<unsigned long long>(r.gaps), 100.0 * r.cpu_s / r.wall_s, r.rss_mb,
              r.commit_mean_ms, r.commit_max_ms);
  std::fflush(stdout);
}

int bench(wmr::component::Context& ctx, const Options& o) {
  if (o.publish_only) return publish_only(ctx, o);
  std::printf("%7s %8s %12s %10s %10s %8s %9s %9s %9s %10s %10s\n", "robots", "rate_hz",
              "samples/s", "offered", "recorded", "lost", "seq_gaps", "cpu_%", "rss_MB",
              "commit_ms", "commit_max");
  if (!o.sweep) {
    print(measure(ctx, o.robots, o.rate, o.seconds, o.durable));
    return 0;
  }
  print(measure(ctx, 1, 20.0, o.seconds, o.durable));
  print(measure(ctx, 10, 20.0, o.seconds, o.durable));
  double sustained = 0.0;
  for (double rate : {100.0, 200.0, 500.0, 1000.0, 2000.0}) {
    const Result r = measure(ctx, 10, rate, std::min(o.seconds, 5.0), o.durable);
    print(r);
    if (r.recorded < r.offered) break;
    sustained = static_cast<double>(r.offered) / (r.wall_s - 0.3);
  }
  std::printf("sustained with 0 loss: %.0f samples/s (10 robots x 7 topics)\n", sustained);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return wmr::component::run_main(
      "bench-recorder", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--robots", o.robots, "robots published")
            ->check(CLI::Range(1, 64))
            ->capture_default_str();
        app.add_option("--rate", o.rate, "periods per second per robot")
            ->check(CLI::Range(1.0, 10000.0))
            ->capture_default_str();
        app.add_option("--seconds", o.seconds, "load duration")
            ->check(CLI::Range(0.5, 3600.0))
            ->capture_default_str();
        app.add_flag("--sweep", o.sweep, "1 and 10 robots at 20 Hz, then rising rates");
        app.add_flag("--durable", o.durable, "the recorder with --durable (synchronous=FULL)");
        app.add_flag("--publish-only", o.publish_only,
                     "start no recorder: publish the load for another subscriber (bench bridge)");
      },
      [&](wmr::component::Context& ctx) { return bench(ctx, o); });
}
