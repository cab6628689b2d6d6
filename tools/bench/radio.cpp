// wmr-bench-radio: can DDS itself cross SuperMARIO's radio? One side writes wheel commands at
// --rate-hz on a QoS profile (radio_flow by default), the other counts what arrives and how late.
// Run the two sides on two hosts whose link is capped (tools/bench/radio.sh: network namespaces,
// tc tbf at 4800 bit/s); the reader prints one JSON line: when the writer was first matched,
// how many of the commands written arrived, and their latency (CLOCK_REALTIME is shared by the
// namespaces of one machine).
//
//   wmr-bench-radio --role writer|reader [--qos radio_flow] [--rate-hz 20] [--seconds 30]
//                   [common component options: --domain, --backend, --dds-profile ...]
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "wmr/bus/bus.hpp"
#include "wmr/component/component.hpp"
#include "wmr/config/cli_checks.hpp"

namespace {

namespace bus = wmr::bus;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string role;
  std::string qos = std::string(bus::qos::kRadioFlow);
  double rate_hz = 20.0;
  double seconds = 30.0;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

int writer(wmr::component::Context& ctx, const Options& o) {
  bus::Writer<bus::WheelCommand> w(*ctx.participant, ctx.topic(bus::topics::kWheelCmd), o.qos);
  const auto period = std::chrono::duration<double>(1.0 / o.rate_hz);
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration<double>(o.seconds);
  bus::WheelCommand c;
  c.robot = ctx.options.robot;
  auto next = start;
  std::uint32_t written = 0;
  while (Clock::now() < end && !wmr::component::stop_requested()) {
    c.seq = ++written;
    c.stamp_ns = now_ns();
    (void)w.write(c);
    next += std::chrono::duration_cast<Clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  ctx.log->info("{} commands written at {} Hz on {}", written, o.rate_hz, o.qos);
  return 0;
}

int reader(wmr::component::Context& ctx, const Options& o) {
  bus::Reader<bus::WheelCommand> r(*ctx.participant, ctx.topic(bus::topics::kWheelCmd), o.qos);
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration<double>(o.seconds + 5.0);
  std::vector<double> latency_ms;
  std::uint32_t first_seq = 0;
  std::uint32_t last_seq = 0;
  double first_s = -1.0;
  while (Clock::now() < end && !wmr::component::stop_requested()) {
    r.wait(std::chrono::milliseconds(50));
    bus::WheelCommand c;
    while (r.take(c)) {
      if (first_s < 0.0) {
        first_s = std::chrono::duration<double>(Clock::now() - start).count();
        first_seq = c.seq;
      }
      last_seq = std::max(last_seq, c.seq);
      latency_ms.push_back(static_cast<double>(now_ns() - c.stamp_ns) / 1e6);
    }
  }
  nlohmann::json j;
  j["qos"] = o.qos;
  j["rate_hz"] = o.rate_hz;
  j["first_sample_after_s"] = first_s;
  j["first_seq"] = first_seq;  // the writer's commands before it: lost to discovery
  j["received"] = latency_ms.size();
  j["last_seq"] = last_seq;
  j["delivered_after_first"] =
      last_seq > first_seq ? static_cast<double>(latency_ms.size()) / (last_seq - first_seq + 1)
                           : 0.0;
  j["latency_ms_median"] = percentile(latency_ms, 0.5);
  j["latency_ms_p99"] = percentile(latency_ms, 0.99);
  std::printf("%s\n", j.dump().c_str());
  return latency_ms.empty() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return wmr::component::run_main(
      "bench-radio", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--role", o.role, "writer | reader")
            ->required()
            ->check(CLI::IsMember({"writer", "reader"}));
        app.add_option("--qos", o.qos, "QoS profile of the commands")->capture_default_str();
        app.add_option("--rate-hz", o.rate_hz, "commands per second")
            ->check(wmr::config::cli::number(0.1, 1000.0, "Hz"))
            ->capture_default_str();
        app.add_option("--seconds", o.seconds, "how long the writer writes")
            ->check(wmr::config::cli::seconds(1.0, 3600.0))
            ->capture_default_str();
      },
      [&](wmr::component::Context& ctx) {
        return o.role == "writer" ? writer(ctx, o) : reader(ctx, o);
      });
}
