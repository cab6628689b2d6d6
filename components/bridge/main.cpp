// wmr-bridge: the live bus for Foxglove (docs/TELEMETRY.md, "Live: wmr-bridge").
//
//   wmr-bridge [--robot R ...] [--topics NAME|PATTERN,...] [--address A] [--port P]
//              [--max-queue-mb M] [--report FILE.json] [common options]
//
// Subscribes every topic of kTopicTable for each --robot (or those --topics name) as a watcher
// (bus::monitor_profile: it never holds a writer back, in either mode) and serves them with
// the Foxglove WebSocket protocol (foxglove.websocket.v1) on ws://A:P (default 127.0.0.1:8765,
// loopback): one channel per robot topic, named like the DDS topic ("mario/pose"), schema the
// topic type's IDL (`omgidl`), messages the CDR bytes DDS sends (`cdr`), timestamped with the
// writer's source time. Foxglove: "Open connection" → Foxglove WebSocket → ws://127.0.0.1:8765.
//
// A sample is encoded only while some client is subscribed to its channel. SIGINT/SIGTERM: logs
// the clients served, frames sent and dropped, and the latency from the DDS writer's stamp to
// the frame written (median, p99); --report writes them as JSON.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "foxglove_server.hpp"
#include "wmr/bus/bus.hpp"
#include "wmr/bus/cdr.hpp"
#include "wmr/bus/schema.hpp"
#include "wmr/component/component.hpp"
#include "wmr/config/cli_checks.hpp"

namespace {

namespace bus = wmr::bus;
namespace bridge = wmr::bridge;

struct Options {
  std::vector<std::string> topics;
  std::string address = "127.0.0.1";
  int port = 8765;
  double max_queue_mb = 4.0;
  std::string report;
};

/// A reader whose samples go to the server as CDR, while some client wants them.
struct Feed {
  virtual ~Feed() = default;
};

template <bus::Message T>
struct TypedFeed final : Feed {
  TypedFeed(bus::Participant& p, const std::string& topic, std::string_view qos,
            bridge::FoxgloveServer& server, std::uint32_t channel)
      : reader(p, topic, qos) {
    reader.on_data([&server, channel](const T& m, const bus::SampleInfo& info) {
      if (!server.wanted(channel)) return;
      const std::int64_t taken = bridge::realtime_ns();
      server.publish(
          channel, static_cast<std::uint64_t>(std::max<std::int64_t>(info.source_timestamp_ns, 0)),
          taken, bus::to_cdr(m));
    });
  }
  bus::Reader<T> reader;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

int serve(wmr::component::Context& ctx, const Options& o) {
  struct Wanted {
    std::string robot;
    const bus::TopicInfo* info;
  };
  wmr::component::check_topic_patterns(o.topics, ctx.options.robots);
  std::vector<Wanted> wanted;
  for (const auto& robot : ctx.options.robots) {
    for (const auto& info : bus::kTopicTable) {
      if (wmr::component::topic_chosen(o.topics, robot, info.suffix))
        wanted.push_back({robot, &info});
    }
  }
  std::vector<bridge::Channel> channels;
  for (const Wanted& w : wanted) {
    bridge::Channel c;
    c.id = static_cast<std::uint32_t>(channels.size() + 1);
    c.topic = bus::topic_name(w.robot, w.info->suffix);
    c.encoding = "cdr";
    c.schema_name = std::string(bus::type_name(w.info->kind));
    c.schema = std::string(bus::idl_schema(w.info->kind));
    c.schema_encoding = "omgidl";
    channels.push_back(std::move(c));
  }
  bridge::ServerOptions so;
  so.address = o.address;
  so.port = static_cast<std::uint16_t>(o.port);
  so.max_queue_bytes = static_cast<std::size_t>(o.max_queue_mb * 1024.0 * 1024.0);
  bridge::FoxgloveServer server(so, channels, ctx.log);
  std::vector<std::unique_ptr<Feed>> feeds;
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    const Wanted& w = wanted[i];
    const auto qos = bus::monitor_profile(*w.info);
    const auto id = static_cast<std::uint32_t>(i + 1);
    feeds.push_back(bus::dispatch(w.info->kind, [&]<class T>() -> std::unique_ptr<Feed> {
      return std::make_unique<TypedFeed<T>>(*ctx.participant, channels[i].topic, qos, server, id);
    }));
  }
  if (o.address != "127.0.0.1" && o.address != "::1") {
    ctx.log->warn("serving on {}, not loopback: anyone who reaches it sees the bus", o.address);
  }
  // The line tests and scripts wait for (with --port 0 it says which port was chosen).
  ctx.log->info("serving {} channels of {} robot(s) on ws://{}:{} (foxglove.websocket.v1)",
                channels.size(), ctx.options.robots.size(), o.address, server.port());
  while (!wmr::component::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  feeds.clear();  // no more samples
  const bridge::ServerStats s = server.stats();
  const double p50 = percentile(s.source_to_frame_us, 0.5),
               p99 = percentile(s.source_to_frame_us, 0.99);
  const double b50 = percentile(s.bridge_to_frame_us, 0.5),
               b99 = percentile(s.bridge_to_frame_us, 0.99);
  ctx.log->info(
      "{} client(s) served ({} refused); {} frames sent ({} bytes), {} dropped for slow "
      "clients, {} protocol errors; DDS stamp -> frame written: median {:.0f} us, p99 "
      "{:.0f} us (in the bridge: {:.0f} / {:.0f} us)",
      s.clients_connected, s.refused, s.frames_sent, s.bytes_sent, s.frames_dropped,
      s.protocol_errors, p50, p99, b50, b99);
  if (!o.report.empty()) {
    const auto num = [](double x) {
      return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
    };
    const nlohmann::json j = {{"channels", channels.size()},
                              {"robots", ctx.options.robots.size()},
                              {"clients_connected", s.clients_connected},
                              {"refused", s.refused},
                              {"frames_sent", s.frames_sent},
                              {"frames_dropped", s.frames_dropped},
                              {"bytes_sent", s.bytes_sent},
                              {"protocol_errors", s.protocol_errors},
                              {"source_to_frame_us", {{"median", num(p50)}, {"p99", num(p99)}}},
                              {"bridge_to_frame_us", {{"median", num(b50)}, {"p99", num(b99)}}}};
    std::ofstream f(o.report);
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error("--report " + o.report + ": cannot write it");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Under DDS Security it authenticates as a `monitor` (subscribes only): the identity named
  // by --identity or $WMR_IDENTITY, else the launcher's component name (`wmr security init
  // --deployment` makes a monitor identity for a wmr-bridge component), else `monitor`.
  if (std::getenv("WMR_COMPONENT") == nullptr) {
    ::setenv("WMR_IDENTITY", std::string(bus::kinds::kMonitor).c_str(), 0);
  }
  Options o;
  return wmr::component::run_main(
      "bridge", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--topics", o.topics,
                       "topics to serve: suffix, robot/suffix or glob pattern (default: all)")
            ->delimiter(',');
        app.add_option("--address", o.address,
                       "the address to listen on (default loopback; another one exposes the bus)")
            ->capture_default_str();
        app.add_option("--port", o.port, "the TCP port (0: any free one, logged)")
            ->capture_default_str()
            ->check(CLI::Range(0, 65535));
        app.add_option("--max-queue-mb", o.max_queue_mb,
                       "per client: drop message frames past this much unsent data")
            ->capture_default_str()
            ->check(wmr::config::cli::number(0.01, 1024, "MiB"));
        app.add_option("--report", o.report, "at exit: the counters and latencies as JSON");
      },
      [&](wmr::component::Context& ctx) { return serve(ctx, o); }, {.several = true});
}
