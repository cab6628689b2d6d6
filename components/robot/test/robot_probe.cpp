// wmr-robot-probe: a test tool that plays a misbehaving controller against a real wmr-robot in
// real time (test robot_refusals.sh, ctest -L components).
//
//   wmr-robot-probe --out FILE [--periods 32] [common options: --robot, --domain, --mode realtime]
//
// It waits until the robot's wheel_cmd reader matched its writer, then warms up: it answers each
// clock{k} with a valid command until the robot's ground truth moves (the first samples of a
// best-effort writer can go before the robot's reader knows it). Then it answers the robot's
// clock{k} (the newest one, once per period) with the command of its plan, indexed by
// i = k − k0 (k0: the first clock after the warm-up):
//   i = 0..4 valid; 5 NaN; 6 valid; 7 out of range (2 Ω); 8 valid; 9 replay of seq k − 1;
//   10 valid; 11 seq k − 5 (older); 12 valid; 13 seq k + 1000 (from the future); 14 valid;
//   15 +inf; 16 valid (the last one); 17..20 silent; 21 seq k − 4 (newer than the last valid one
//   but 4 periods old: stale); 22.. silent until i = --periods.
// It records every ground_truth{k} of the robot and writes FILE (JSON): k0, the warm-up commands,
// the last valid seq, what it sent by expected verdict, and the ground truth (seq, v, ω). The test
// compares that with the robot's --report. Exit 0 when the plan was played, 1 on a time-out, 2 on
// bad options.
//
//   wmr-robot-probe --steady --out FILE [--periods N]
// A well-behaved controller instead (test robot_estop.sh): answers every clock{k} (the newest,
// once per period) with seq k and (2.0, 1.5) rad/s, no warm-up, for N periods after the first
// (or until SIGTERM), and writes the ground truth it saw to FILE (JSON, as above).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "wmr/bus/bus.hpp"
#include "wmr/component/component.hpp"
#include "wmr/component/convert.hpp"

namespace {

using namespace wmr;
using std::chrono::steady_clock;

struct Options {
  bool steady = false;
  std::string out;
  std::uint32_t periods = 32;
  double timeout_s = 30.0;
};

/// The command of plan index i answering clock k; none: stay silent. `verdict`: what the robot's
/// guard must say.
struct Planned {
  std::uint32_t seq = 0;
  WheelSpeeds wheels;
  std::string verdict;
};

std::optional<Planned> plan(std::uint32_t i, std::uint32_t k, double max_speed) {
  const WheelSpeeds ok{2.0, 1.5};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  if (i <= 4 || i == 6 || i == 8 || i == 10 || i == 12 || i == 14 || i == 16)
    return Planned{k, ok, "accepted"};
  switch (i) {
    case 5:
      return Planned{k, {nan, 1.5}, "non_finite"};
    case 7:
      return Planned{k, {2.0 * max_speed, 1.5}, "out_of_range"};
    case 9:
      return Planned{k - 1, ok, "out_of_sequence"};  // the seq of i = 8 again
    case 11:
      return Planned{k - 5, ok, "out_of_sequence"};  // older than the last applied
    case 13:
      return Planned{k + 1000, ok, "stale"};  // answers a report not yet sent
    case 15:
      return Planned{k, {2.0, inf}, "non_finite"};
    case 21:
      return Planned{k - 4, ok, "stale"};  // newer than seq k0 + 16, but 4 periods old
    default:
      return std::nullopt;
  }
}

nlohmann::json truth_json(const std::map<std::uint32_t, bus::GroundTruth>& gt) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [seq, t] : gt) rows.push_back({seq, t.v, t.omega, t.x, t.y, t.theta});
  return rows;  // [seq, v, ω, x, y, θ]
}

/// What the probe reads and writes: the robot's clock and ground truth, its wheel commands.
struct Endpoints {
  explicit Endpoints(const component::Context& ctx)
      : clock(*ctx.participant, ctx.topic(bus::topics::kClock), bus::qos::kCommand),
        truth(*ctx.participant, ctx.topic(bus::topics::kGroundTruth), bus::qos::kTelemetry),
        wheel_cmd(*ctx.participant, ctx.topic(bus::topics::kWheelCmd), ctx.link_qos()) {}
  bus::Reader<bus::Clock> clock;
  bus::Reader<bus::GroundTruth> truth;
  bus::Writer<bus::WheelCommand> wheel_cmd;
};

/// --steady: a controller that answers every clock with a valid command.
int steady(component::Context& ctx, const Options& o) {
  Endpoints e(ctx);
  auto& [clock, truth, wheel_cmd] = e;
  std::optional<std::uint32_t> first;
  std::optional<std::uint32_t> answered;
  std::map<std::uint32_t, bus::GroundTruth> gt;
  bus::Clock c;
  bus::GroundTruth g;
  std::uint32_t sent = 0;
  while (!component::stop_requested()) {
    std::optional<std::uint32_t> newest;
    while (clock.take(c)) newest = std::max(newest.value_or(c.step), c.step);
    while (truth.take(g)) gt[g.seq] = g;
    if (newest && (!answered || *newest > *answered)) {
      const std::uint32_t k = *newest;
      if (!first) first = k;
      if (k - *first >= o.periods) break;
      wheel_cmd.write(component::to_wheel_command(
          ctx.options.robot, k, component::period_stamp_ns(k, ctx.run_config.period_s),
          {2.0, 1.5}));
      ++sent;
      answered = k;
    }
    clock.wait(std::chrono::milliseconds(5));
  }
  nlohmann::json j;
  j["first_clock"] = first ? nlohmann::json(*first) : nlohmann::json();
  j["sent"] = sent;
  j["ground_truth"] = truth_json(gt);
  std::ofstream f(o.out);
  f << j.dump(1) << "\n";
  if (!f) throw std::runtime_error("--out " + o.out + ": cannot write");
  ctx.log->info("steady: {} commands sent", sent);
  return 0;
}

int run(component::Context& ctx, const Options& o) {
  if (o.steady) return steady(ctx, o);
  if (ctx.options.mode != component::Mode::kRealtime) {
    throw std::invalid_argument("--mode " + std::string(component::to_string(ctx.options.mode)) +
                                ": the probe plays against a real-time robot (--mode realtime)");
  }
  if (o.periods < 22) {
    throw std::invalid_argument("--periods " + std::to_string(o.periods) +
                                ": expected at least 22 (the plan is 22 periods long)");
  }
  const double max_speed = sim::robot_config(ctx.run_config).guard.max_wheel_speed_radps;
  Endpoints e(ctx);
  auto& [clock, truth, wheel_cmd] = e;
  const auto deadline = steady_clock::now() + std::chrono::duration_cast<steady_clock::duration>(
                                                  std::chrono::duration<double>(o.timeout_s));
  auto timed_out = [&] { return steady_clock::now() > deadline; };
  while (wheel_cmd.matched() < 1) {
    if (component::stop_requested() || timed_out()) {
      ctx.log->error("no wheel_cmd reader (the robot) in {} s", o.timeout_s);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ctx.log->info("robot matched: playing {} periods", o.periods);

  std::optional<std::uint32_t> k0;
  std::optional<std::uint32_t> answered;  // the last clock answered
  std::uint32_t warmup = 0;               // valid commands sent before the robot moved
  bool moving = false;
  std::uint32_t last_valid = 0;
  std::map<std::string, int> sent;
  nlohmann::json commands = nlohmann::json::array();
  std::map<std::uint32_t, bus::GroundTruth> gt;
  bus::Clock c;
  bus::GroundTruth g;
  for (;;) {
    std::optional<std::uint32_t> newest;
    while (clock.take(c)) newest = std::max(newest.value_or(c.step), c.step);
    while (truth.take(g)) {
      gt[g.seq] = g;
      moving = moving || g.v != 0.0;
    }
    if (newest && (!answered || *newest > *answered) && !moving) {
      const std::uint32_t k = *newest;
      wheel_cmd.write(component::to_wheel_command(
          ctx.options.robot, k, component::period_stamp_ns(k, ctx.run_config.period_s),
          {2.0, 1.5}));
      ++warmup;
      answered = k;
    } else if (newest && (!answered || *newest > *answered)) {
      const std::uint32_t k = *newest;
      if (!k0) k0 = k;
      const std::uint32_t i = k - *k0;
      if (i >= o.periods) break;
      if (const auto p = plan(i, k, max_speed)) {
        wheel_cmd.write(component::to_wheel_command(
            ctx.options.robot, p->seq, component::period_stamp_ns(p->seq, ctx.run_config.period_s),
            p->wheels));
        ++sent[p->verdict];
        if (p->verdict == "accepted") last_valid = p->seq;
        commands.push_back({{"i", i}, {"clock", k}, {"seq", p->seq}, {"expect", p->verdict}});
      }
      if (answered && k != *answered + 1) {
        ctx.log->warn("clock {} after {}: {} period(s) not answered", k, *answered,
                      k - *answered - 1);
      }
      answered = k;
    }
    if (component::stop_requested()) return 1;
    if (timed_out()) {
      ctx.log->error("the plan did not finish in {} s (last clock {})", o.timeout_s,
                     answered.value_or(0));
      return 1;
    }
    clock.wait(std::chrono::milliseconds(5));
  }
  // The ground truth of the last periods is still on its way.
  const auto until = steady_clock::now() + std::chrono::milliseconds(200);
  while (steady_clock::now() < until) {
    while (truth.take(g)) gt[g.seq] = g;
    truth.wait(std::chrono::milliseconds(20));
  }
  nlohmann::json j;
  j["k0"] = *k0;
  j["warmup_commands"] = warmup;
  j["periods"] = o.periods;
  j["last_valid_seq"] = last_valid;
  j["sent"] = sent;
  j["commands"] = commands;
  nlohmann::json truth_rows = nlohmann::json::array();
  for (const auto& [seq, t] : gt) truth_rows.push_back({seq, t.v, t.omega});
  j["ground_truth"] = truth_rows;  // [seq, v, ω]
  std::ofstream f(o.out);
  f << j.dump(1) << "\n";
  if (!f) throw std::runtime_error("--out " + o.out + ": cannot write");
  ctx.log->info("{} warm-up commands; played {} periods from clock {}; last valid seq {}", warmup,
                o.periods, *k0, last_valid);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return component::run_main(
      "robot-probe", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--out", o.out, "JSON file of what was sent and seen")->required();
        app.add_option("--periods", o.periods, "periods to play (≥ 22)")->capture_default_str();
        app.add_option("--timeout", o.timeout_s, "s for the whole plan")->capture_default_str();
        app.add_flag("--steady", o.steady, "a valid command every period (see the file comment)");
      },
      [&](component::Context& ctx) { return run(ctx, o); });
}
