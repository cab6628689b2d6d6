// wmr-replay: republishes a recording on the bus with its original timing (docs/TELEMETRY.md),
// so that other components or tools consume it as if live.
//
//   wmr-replay FILE.db [--rate R] [--topics a,robot/b,...] [--wait-readers N]
//              [--wait-timeout-s S] [--settle-s S] [common options: --backend, --domain, ...]
//
// Each topic is written on its recorded name with the QoS profile it was recorded with; samples
// go out in the order they were received, sample i at t0 + (recv_ns_i − recv_ns_0) / R.
// --wait-readers N: first wait (at most --wait-timeout-s) until every topic has N readers, then
// --settle-s more (so that the readers' side of discovery is done too).
// Safe by default (docs/SECURITY.md): the command topics (TopicInfo::command: wheel_cmd, task,
// clock, emergency_stop) are left out unless --with-commands; with it, the replay first watches
// discovery for --discovery-s (ending early as soon as one shows up) and refuses (exit 2) when a
// robot process ("wmr-robot", "robot@host") is on the domain: a recording must never drive a
// live robot. Exit: 0 all sent, 1 a write failed, 2 bad input (not a recording, unknown topic,
// bad rate, a command topic named without --with-commands) or refused.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "wmr/bus/bus.hpp"
#include "wmr/component/component.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/telemetry/reader.hpp"

namespace {

namespace bus = wmr::bus;
namespace telemetry = wmr::telemetry;
using SteadyClock = std::chrono::steady_clock;

struct Options {
  std::string file;
  double rate = 1.0;
  std::vector<std::string> topics;
  int wait_readers = 0;
  double wait_timeout_s = 10.0;
  double settle_s = 0.3;
  bool with_commands = false;
  double discovery_s = 1.0;
};

bool is_command(const telemetry::TopicSummary& s) {
  const bus::TopicInfo* t = bus::find_topic(s.topic);
  return t == nullptr || t->command;  // an unknown topic: not known to be harmless
}

/// With --with-commands: no robot may be on the domain. Watches discovery for `wait_s` (a
/// robot found ends it at once). Returns the robots' participant names (empty: none seen).
std::vector<std::string> robots_on_domain(const bus::Participant& p, double wait_s) {
  const auto until = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                              std::chrono::duration<double>(wait_s));
  for (;;) {
    std::vector<std::string> robots;
    for (const auto& name : p.remote_participants())
      if (wmr::component::is_robot_participant(name)) robots.push_back(name);
    if (!robots.empty() || SteadyClock::now() >= until || wmr::component::stop_requested())
      return robots;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

/// One topic: its samples and a writer for them.
class Track {
 public:
  virtual ~Track() = default;
  virtual bus::WriteResult publish(std::size_t i) = 0;
  [[nodiscard]] virtual std::int32_t matched() const = 0;
  /// Until every reliable reader has every sample (a writer that goes away drops the rest).
  virtual bool wait_for_acks(std::chrono::nanoseconds timeout) = 0;
  [[nodiscard]] virtual std::size_t size() const = 0;
  [[nodiscard]] virtual std::int64_t recv_ns(std::size_t i) const = 0;
  std::string name;
};

template <bus::Message T>
class TypedTrack final : public Track {
 public:
  TypedTrack(bus::Participant& p, const telemetry::Recording& rec, const telemetry::TopicSummary& s)
      : samples_(rec.read<T>(s.robot, s.topic)), writer_(p, s.table, s.qos) {
    name = s.table;
  }
  bus::WriteResult publish(std::size_t i) override { return writer_.write(samples_[i].msg); }
  [[nodiscard]] std::int32_t matched() const override { return writer_.status().matched; }
  bool wait_for_acks(std::chrono::nanoseconds timeout) override {
    return writer_.wait_for_acks(timeout);
  }
  [[nodiscard]] std::size_t size() const override { return samples_.size(); }
  [[nodiscard]] std::int64_t recv_ns(std::size_t i) const override { return samples_[i].recv_ns; }

 private:
  std::vector<telemetry::Stamped<T>> samples_;
  bus::Writer<T> writer_;
};

bool chosen(const std::vector<std::string>& topics, const telemetry::TopicSummary& s) {
  return topics.empty() || std::find(topics.begin(), topics.end(), s.topic) != topics.end() ||
         std::find(topics.begin(), topics.end(), s.table) != topics.end();
}

int replay(wmr::component::Context& ctx, const Options& o) {
  if (!(std::isfinite(o.rate) && o.rate > 0.0)) {
    throw std::invalid_argument("--rate " + std::to_string(o.rate) +
                                ": expected a finite factor > 0 (1: the original timing)");
  }
  const auto rec = telemetry::Recording::open(o.file);
  for (const auto& t : o.topics) {
    const bool known = std::any_of(rec.topics().begin(), rec.topics().end(),
                                   [&](const auto& s) { return s.topic == t || s.table == t; });
    if (!known) {
      std::string list;
      for (const auto& s : rec.topics()) list += (list.empty() ? "" : ", ") + s.table;
      throw std::invalid_argument("--topics: " + t + " is not in " + o.file +
                                  "; recorded: " + list);
    }
  }
  std::string left_out;
  for (const auto& s : rec.topics()) {
    if (!is_command(s) || !chosen(o.topics, s) || o.with_commands) continue;
    if (!o.topics.empty()) {
      throw std::invalid_argument("--topics: " + s.table +
                                  " is a command topic: replaying it needs --with-commands");
    }
    left_out += (left_out.empty() ? "" : ", ") + s.table;
  }
  if (!left_out.empty()) {
    ctx.log->info("command topics left out (--with-commands replays them): {}", left_out);
  }
  if (o.with_commands) {
    const auto robots = robots_on_domain(*ctx.participant, o.discovery_s);
    if (!robots.empty()) {
      std::string names;
      for (const auto& r : robots) names += (names.empty() ? "" : ", ") + r;
      ctx.log->error(
          "--with-commands refused: a live robot is on domain {} ({}); replaying wheel_cmd, "
          "task, clock or emergency_stop would drive it. Replay on another --domain, or without "
          "--with-commands",
          ctx.options.domain, names);
      return 2;
    }
  }
  std::vector<std::unique_ptr<Track>> tracks;
  for (const auto& s : rec.topics()) {
    if (!chosen(o.topics, s) || (is_command(s) && !o.with_commands)) continue;
    tracks.push_back(bus::dispatch(telemetry::kind_of(s), [&]<class T>() -> std::unique_ptr<Track> {
      return std::make_unique<TypedTrack<T>>(*ctx.participant, rec, s);
    }));
  }
  // Every sample, in the order the recorder got them.
  struct Event {
    std::int64_t recv_ns;
    std::size_t track;
    std::size_t index;
  };
  std::vector<Event> events;
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    for (std::size_t i = 0; i < tracks[t]->size(); ++i)
      events.push_back({tracks[t]->recv_ns(i), t, i});
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.recv_ns < b.recv_ns; });
  if (o.wait_readers > 0) {
    const auto deadline = SteadyClock::now() + std::chrono::duration<double>(o.wait_timeout_s);
    for (;;) {
      std::string missing;
      for (const auto& t : tracks) {
        if (t->matched() < o.wait_readers) missing += (missing.empty() ? "" : ", ") + t->name;
      }
      if (missing.empty()) break;
      if (SteadyClock::now() >= deadline || wmr::component::stop_requested()) {
        ctx.log->error("fewer than {} readers on {} after {} s", o.wait_readers, missing,
                       o.wait_timeout_s);
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!wmr::component::sleep_until_or_stop(SteadyClock::now() +
                                             std::chrono::duration_cast<SteadyClock::duration>(
                                                 std::chrono::duration<double>(o.settle_s)))) {
      return 1;
    }
  }
  ctx.log->info("replaying {} samples of {} topics from {} at rate {}", events.size(),
                tracks.size(), o.file, o.rate);
  const auto t0 = SteadyClock::now();
  std::uint64_t failed = 0;
  for (const auto& e : events) {
    // A crafted recording may hold any recv_ns: the offset is bounded (a year) before it becomes
    // a clock duration, and the wait ends at SIGINT/SIGTERM however long the gap.
    constexpr double kMaxOffsetS = 3.2e7;
    const double dt = std::min(
        static_cast<double>(e.recv_ns - events.front().recv_ns) * 1e-9 / o.rate, kMaxOffsetS);
    if (!wmr::component::sleep_until_or_stop(t0 + std::chrono::duration_cast<SteadyClock::duration>(
                                                      std::chrono::duration<double>(dt)))) {
      break;
    }
    if (tracks[e.track]->publish(e.index) != bus::WriteResult::kOk) ++failed;
  }
  const double wall = std::chrono::duration<double>(SteadyClock::now() - t0).count();
  if (wmr::component::stop_requested()) {
    ctx.log->warn("interrupted after {:.3f} s", wall);
    return 1;
  }
  std::string unacked;
  for (const auto& t : tracks) {
    if (!t->wait_for_acks(std::chrono::seconds(5)))
      unacked += (unacked.empty() ? "" : ", ") + t->name;
  }
  if (!unacked.empty()) {
    ctx.log->error("not acknowledged by every reader within 5 s: {}", unacked);
    ++failed;
  }
  ctx.log->info("{} samples sent in {:.3f} s, {} writes failed", events.size(), wall, failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return wmr::component::run_main(
      "replay", argc, argv,
      [&](CLI::App& app) {
        app.add_option("file", o.file, "the recording (FILE.db)")->required();
        app.add_option("--rate", o.rate, "time scale: 2 = twice as fast")
            ->capture_default_str()
            ->check(wmr::config::cli::number(1e-3, 1e6));
        app.add_option("--topics", o.topics, "topic or robot/topic to replay (default: all)")
            ->delimiter(',');
        app.add_option("--wait-readers", o.wait_readers,
                       "first wait until every topic has this many readers")
            ->capture_default_str()
            ->transform(wmr::config::cli::integer(0, 64));
        app.add_option("--wait-timeout-s", o.wait_timeout_s, "at most this long")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
        app.add_option("--settle-s", o.settle_s, "then this long more")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
        app.add_flag("--with-commands", o.with_commands,
                     "also replay the command topics (wheel_cmd, task, clock, emergency_stop); "
                     "refused when a robot is on the domain");
        app.add_option("--discovery-s", o.discovery_s,
                       "--with-commands: watch discovery this long for a robot first")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
      },
      [&](wmr::component::Context& ctx) { return replay(ctx, o); });
}
