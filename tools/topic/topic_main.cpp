// wmr-topic: the live bus from a shell, as `ros2 topic` (docs/RUNNING.md, "Looking at the bus").
//
//   wmr-topic list [--wait-s 1.5] [--robot R] [--json]
//   wmr-topic echo ROBOT/TOPIC [--once | --count N] [--json] [--wait-s 2] [--timeout-s S]
//   wmr-topic hz ROBOT/TOPIC [--window 100] [--duration S] [--json]
//             [common options: --domain, --backend, --secure DIR, --identity, ...]
//
// list: every topic discovered on the domain in --wait-s seconds (wmr's and any other), its type,
//   its writers and readers by participant name. --robot R: only R's topics.
// echo: prints each sample, `bus::describe` form ("---" after each) or one JSON object per line
//   ({"topic", "source_timestamp_ns", "data"}). The reader's QoS adapts to the writers, as
//   `ros2 topic echo` does: all of them reliable and transient local (state, command, lockstep)
//   → `monitor_latched` (the newest value at once, as any late joiner gets it); else `monitor`
//   (best effort, volatile: matches every writer, from its next sample). Never slows a writer.
// hz: the rate of a topic every second (average, min/max/std dev of the intervals of the last
//   --window), and a summary over the whole run at the end (--duration or SIGINT/SIGTERM).
//
// Subscribes only (identity kind `monitor` under DDS Security). Exit: 0; 1 echo --timeout-s
// passed before --count samples; 2 bad options, an unknown topic or robot name (the message
// names it and lists the valid topics).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "topic.hpp"
#include "wmr/bus/bus.hpp"
#include "wmr/bus/reflection.hpp"
#include "wmr/component/component.hpp"
#include "wmr/telemetry/codec.hpp"

namespace {

namespace bus = wmr::bus;
namespace topic = wmr::topic;
using SteadyClock = std::chrono::steady_clock;
using wmr::component::Context;

struct Options {
  double wait_s = -1;  // per subcommand default below
  bool json = false;
  std::string topic;
  bool once = false;
  std::size_t count = 0;  // 0: until stopped
  double timeout_s = 0;   // 0: none
  std::size_t window = 100;
  double duration_s = 0;  // 0: until stopped
};

SteadyClock::time_point after(double s) {
  return SteadyClock::now() +
         std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
}

std::vector<bus::DiscoveredEndpoint> writers_of(const bus::Participant& p,
                                                const std::string& name) {
  std::vector<bus::DiscoveredEndpoint> out;
  for (auto& e : p.discovered_endpoints()) {
    if (e.topic == name && e.kind == bus::DiscoveredEndpoint::Kind::kWriter) out.push_back(e);
  }
  return out;
}

std::string names(const std::vector<bus::DiscoveredEndpoint>& es) {
  std::string out;
  for (const auto& e : es) out += (out.empty() ? "" : ", ") + e.participant;
  return out;
}

int list(Context& ctx, const Options& o, const std::string& robot) {
  wmr::component::sleep_until_or_stop(after(o.wait_s < 0 ? 1.5 : o.wait_s));
  const auto topics = topic::summarize(ctx.participant->discovered_endpoints(), robot);
  const auto participants = ctx.participant->remote_participants();
  if (o.json) {
    nlohmann::json j;
    j["backend"] = ctx.participant->backend();
    j["domain"] = ctx.participant->domain_id();
    j["participants"] = participants;
    j["topics"] = nlohmann::json::array();
    const auto endpoints = [](const std::vector<bus::DiscoveredEndpoint>& es) {
      auto a = nlohmann::json::array();
      for (const auto& e : es) {
        a.push_back({{"participant", e.participant},
                     {"reliability", e.reliability},
                     {"durability", e.durability}});
      }
      return a;
    };
    for (const auto& t : topics) {
      j["topics"].push_back({{"name", t.name},
                             {"types", t.types},
                             {"known", t.known},
                             {"writers", endpoints(t.writers)},
                             {"readers", endpoints(t.readers)}});
    }
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::printf("domain %u (%.*s): %zu participant(s) besides this one, %zu topic(s)\n",
              ctx.participant->domain_id(), static_cast<int>(ctx.participant->backend().size()),
              ctx.participant->backend().data(), participants.size(), topics.size());
  for (const auto& t : topics) {
    std::string types;
    for (const auto& ty : t.types) types += (types.empty() ? "" : " | ") + ty;
    std::printf("%s  %s%s%s\n", t.name.c_str(), types.c_str(), t.known ? "" : "  (not a wmr topic)",
                t.types.size() > 1 ? "  (a type clash: never matched)" : "");
    std::printf("    writers %zu: %s\n", t.writers.size(), names(t.writers).c_str());
    std::printf("    readers %zu: %s\n", t.readers.size(), names(t.readers).c_str());
  }
  return 0;
}

/// Waits (at most `wait_s`) for the writers of `name`: until one is seen and a moment longer
/// for the others.
std::vector<bus::DiscoveredEndpoint> wait_for_writers(const bus::Participant& p,
                                                      const std::string& name, double wait_s) {
  const auto deadline = after(wait_s);
  std::vector<bus::DiscoveredEndpoint> w;
  while (SteadyClock::now() < deadline && !wmr::component::stop_requested()) {
    w = writers_of(p, name);
    if (!w.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      return writers_of(p, name);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return w;
}

template <class T>
int echo(Context& ctx, const Options& o, const topic::TopicArg& t) {
  const std::string name = t.name();
  const auto writers = wait_for_writers(*ctx.participant, name, o.wait_s < 0 ? 2.0 : o.wait_s);
  const std::string_view profile = topic::echo_profile(writers, *t.info);
  ctx.log->info("{}: {} writer(s) ({}), reading with QoS profile {}", name, writers.size(),
                names(writers), profile);
  bus::Reader<T> reader(*ctx.participant, name, profile);
  const std::size_t count = o.once ? 1 : o.count;
  const auto deadline = o.timeout_s > 0 ? after(o.timeout_s) : SteadyClock::time_point::max();
  std::size_t printed = 0;
  bool first = true;
  T m{};
  bus::SampleInfo info;
  while (!wmr::component::stop_requested() && (count == 0 || printed < count)) {
    if (SteadyClock::now() >= deadline) {
      ctx.log->error("{}: {} of {} sample(s) in {} s (--timeout-s)", name, printed, count,
                     o.timeout_s);
      return 1;
    }
    if (!reader.wait(std::chrono::milliseconds(50))) continue;
    if (first && profile == bus::qos::kMonitorLatched) {
      // A keep-all writer (lockstep) replays its whole history to a late joiner: let it land,
      // so that the keep-last-1 reader holds the newest sample.
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    first = false;
    while ((count == 0 || printed < count) && reader.take(m, &info)) {
      if (o.json) {
        nlohmann::json j{{"topic", name},
                         {"source_timestamp_ns", info.source_timestamp_ns},
                         {"data", wmr::telemetry::detail::to_json(m)}};
        std::cout << j.dump() << std::endl;
      } else {
        std::cout << bus::describe(m) << "\n---" << std::endl;
      }
      ++printed;
    }
  }
  return 0;
}

nlohmann::json to_json(const topic::RateStats::Report& r) {
  return {{"samples", r.samples}, {"intervals", r.intervals}, {"rate_hz", r.rate_hz},
          {"min_s", r.min_s},     {"max_s", r.max_s},         {"std_dev_s", r.std_dev_s}};
}

template <class T>
int hz(Context& ctx, const Options& o, const topic::TopicArg& t) {
  const std::string name = t.name();
  // Best effort, volatile: the live rate, without a transient-local writer's history replayed.
  bus::Reader<T> reader(*ctx.participant, name, bus::qos::kMonitor);
  std::mutex mutex;
  topic::RateStats stats(o.window);
  reader.on_data([&](const T&, const bus::SampleInfo&) {
    const double now = std::chrono::duration<double>(SteadyClock::now().time_since_epoch()).count();
    const std::lock_guard lock(mutex);
    stats.add(now);
  });
  const auto end = o.duration_s > 0 ? after(o.duration_s) : SteadyClock::time_point::max();
  auto next = SteadyClock::now() + std::chrono::seconds(1);
  std::size_t last_samples = 0;
  for (;;) {
    const bool stopped = !wmr::component::sleep_until_or_stop(std::min(next, end));
    if (stopped || SteadyClock::now() >= end) break;
    next += std::chrono::seconds(1);
    topic::RateStats::Report r;
    {
      const std::lock_guard lock(mutex);
      r = stats.window();
    }
    if (o.json) {
      std::cout << nlohmann::json{{"topic", name}, {"window", to_json(r)}}.dump() << std::endl;
    } else if (r.samples == last_samples) {
      std::cout << "no new messages" << std::endl;
    } else {
      std::cout << topic::format_report(r) << std::endl;
    }
    last_samples = r.samples;
  }
  reader.on_data(nullptr);
  topic::RateStats::Report r;
  {
    const std::lock_guard lock(mutex);
    r = stats.total();
  }
  if (o.json) {
    std::cout << nlohmann::json{{"topic", name}, {"summary", to_json(r)}}.dump() << std::endl;
  } else {
    std::printf(
        "summary of %s: %zu samples, average rate %.3f Hz, min %.3fs max %.3fs std dev "
        "%.5fs over %zu intervals\n",
        name.c_str(), r.samples, r.rate_hz, r.min_s, r.max_s, r.std_dev_s, r.intervals);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Under DDS Security it authenticates as the `monitor` identity (subscribes only) unless told
  // otherwise (--identity, $WMR_IDENTITY).
  ::setenv("WMR_IDENTITY", std::string(bus::kinds::kMonitor).c_str(), 0);
  Options o;
  CLI::App* list_cmd = nullptr;
  CLI::App* echo_cmd = nullptr;
  CLI::App* hz_cmd = nullptr;
  CLI::App* root = nullptr;
  return wmr::component::run_main(
      "topic", argc, argv,
      [&](CLI::App& app) {
        root = &app;
        app.require_subcommand(1);
        app.fallthrough();  // the common options after the subcommand too
        list_cmd = app.add_subcommand("list", "the topics on the domain, their writers, readers");
        list_cmd->add_option("--wait-s", o.wait_s, "discovery time (default 1.5 s)")
            ->check(CLI::NonNegativeNumber);
        list_cmd->add_flag("--json", o.json, "one JSON object");
        echo_cmd = app.add_subcommand("echo", "print the samples of ROBOT/TOPIC");
        echo_cmd->add_option("topic", o.topic, "ROBOT/TOPIC, e.g. mario/pose")->required();
        echo_cmd->add_flag("--once", o.once, "one sample, then exit");
        echo_cmd->add_option("--count", o.count, "this many samples, then exit (0: until Ctrl-C)");
        echo_cmd->add_flag("--json", o.json, "one JSON object per sample and line");
        echo_cmd
            ->add_option("--wait-s", o.wait_s,
                         "wait at most this long for the writers before choosing the QoS "
                         "(default 2 s)")
            ->check(CLI::NonNegativeNumber);
        echo_cmd
            ->add_option("--timeout-s", o.timeout_s,
                         "exit 1 if --count samples did not arrive within this time (0: wait)")
            ->check(CLI::NonNegativeNumber);
        hz_cmd = app.add_subcommand("hz", "the rate of ROBOT/TOPIC");
        hz_cmd->add_option("topic", o.topic, "ROBOT/TOPIC, e.g. mario/encoders")->required();
        hz_cmd->add_option("--window", o.window, "intervals of the per-second figures")
            ->check(CLI::PositiveNumber);
        hz_cmd->add_option("--duration", o.duration_s, "stop after this long (0: until Ctrl-C)")
            ->check(CLI::NonNegativeNumber);
        hz_cmd->add_flag("--json", o.json, "one JSON object per report, the last the summary");
      },
      [&](Context& ctx) -> int {
        if (list_cmd->parsed()) {
          // --robot filters only when given (the common option defaults to mario).
          return list(ctx, o, root->count("--robot") > 0 ? ctx.options.robot : std::string());
        }
        const topic::TopicArg t = topic::parse_topic_arg(o.topic);
        return bus::dispatch(t.info->kind, [&]<class T>() {
          return echo_cmd->parsed() ? echo<T>(ctx, o, t) : hz<T>(ctx, o, t);
        });
      });
}
