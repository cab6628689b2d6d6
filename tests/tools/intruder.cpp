// wmr-intruder: a test tool that plays a stranger on the bus of a (secure) run (tests/system/
// security.sh). It subscribes to every topic of kTopicTable for --robot, with the profile the
// components use in --mode, and counts what it receives; with --command it also publishes
// wheel_cmd with NaN wheel speeds every 10 ms (seq 0, 1, 2, ...), which a robot that receives it
// counts as non_finite. Its own commands (stamp_ns = -1) are not counted as received. It runs until
// SIGINT/SIGTERM or --seconds, then writes FILE (JSON):
//   {"received": {"<topic>": n, ...}, "received_total": n, "sent": n}
// Exit 0; 3 when the bus refused its wheel_cmd writer (the message says why); 2 on bad options.
//   wmr-intruder --out FILE [--command] [--topics a,b] [--seconds S] [common options: --robot,
//   --domain,
//                --mode, --secure DIR --identity NAME]
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <type_traits>

#include "wmr/bus/bus.hpp"
#include "wmr/component/component.hpp"

namespace {

using namespace wmr;

constexpr std::int64_t kOwnStamp = -1;  ///< marks the intruder's own wheel commands

struct Options {
  std::string out;
  std::vector<std::string> topics;  ///< suffixes to subscribe to; empty: every topic
  bool command = false;
  int burst = 1;
  double seconds = 0.0;  ///< 0: until stopped
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return component::run_main(
      "intruder", argc, argv,
      [&o](CLI::App& app) {
        app.add_option("--out", o.out, "the JSON result")->required();
        app.add_option("--topics", o.topics,
                       "subscribe to these topic suffixes only (comma-separated; default all)")
            ->delimiter(',');
        app.add_flag("--command", o.command, "publish NaN wheel commands every 10 ms");
        app.add_option("--burst", o.burst,
                       "--command: this many commands (consecutive seq) every 10 ms, to keep ahead "
                       "of a lockstep robot")
            ->check(CLI::Range(1, 1000));
        app.add_option("--seconds", o.seconds, "stop after S seconds (0: at SIGINT/SIGTERM)")
            ->check(CLI::Range(0.0, 3600.0));
      },
      [&o](component::Context& ctx) -> int {
        std::map<std::string, std::shared_ptr<std::atomic<std::uint64_t>>> counts;
        std::vector<std::shared_ptr<void>> readers;
        for (const auto& info : bus::kTopicTable) {
          if (!o.topics.empty() &&
              std::find(o.topics.begin(), o.topics.end(), info.suffix) == o.topics.end()) {
            continue;
          }
          const std::string topic = ctx.topic(info.suffix);
          auto n = std::make_shared<std::atomic<std::uint64_t>>(0);
          counts[topic] = n;
          bus::dispatch(info.kind, [&]<class T>() {
            auto r =
                std::make_shared<bus::Reader<T>>(*ctx.participant, topic, ctx.qos(info.suffix));
            r->on_data([n](const T& m, const bus::SampleInfo&) {
              if constexpr (std::is_same_v<T, bus::WheelCommand>) {
                if (m.stamp_ns == kOwnStamp) return;
              }
              n->fetch_add(1);
            });
            readers.push_back(r);
          });
        }
        std::unique_ptr<bus::Writer<bus::WheelCommand>> writer;
        if (o.command) {
          try {
            writer = std::make_unique<bus::Writer<bus::WheelCommand>>(
                *ctx.participant, ctx.topic(bus::topics::kWheelCmd), ctx.link_qos());
          } catch (const std::exception& e) {
            ctx.log->error("cannot publish {}: {}", ctx.topic(bus::topics::kWheelCmd), e.what());
            return 3;
          }
        }
        const auto start = std::chrono::steady_clock::now();
        std::uint64_t sent = 0;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        while (!component::stop_requested()) {
          if (o.seconds > 0.0 &&
              std::chrono::steady_clock::now() - start > std::chrono::duration<double>(o.seconds)) {
            break;
          }
          for (int b = 0; writer && b < o.burst; ++b) {
            bus::WheelCommand c;
            c.robot = bus::BoundedString<32>(ctx.options.robot);
            c.seq = static_cast<std::uint32_t>(sent);
            c.stamp_ns = kOwnStamp;
            c.omega_right = nan;
            c.omega_left = nan;
            if (writer->write(c) == bus::WriteResult::kOk) ++sent;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        nlohmann::json out;
        std::uint64_t total = 0;
        for (const auto& [topic, n] : counts) {
          out["received"][topic] = n->load();
          total += n->load();
        }
        out["received_total"] = total;
        out["sent"] = sent;
        std::ofstream(o.out) << out.dump(1) << "\n";
        ctx.log->info("received {} samples, sent {} wheel commands", total, sent);
        return 0;
      });
}
