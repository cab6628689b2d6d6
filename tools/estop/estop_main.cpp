// wmr-estop: raises or releases a robot's emergency stop (docs/SECURITY.md, "Emergency stop").
//
//   wmr-estop [--robot R] [--reason TEXT] [--source NAME] [--ack-timeout-s 5] [--no-hold]
//   wmr-estop [--robot R] --release [--source NAME] [--ack-timeout-s 5]
//             [common options: --domain, --backend, ...]
//
// Out: <robot>/emergency_stop (QoS state: reliable, transient local, keep last 1 — latched).
// In: <robot>/robot_status (the robot's acknowledgement: estop_engaged and estop_seq of the
//     sample it obeys), <robot>/emergency_stop (a release by someone else ends the hold).
//
// Raise: writes {engaged, stamp = now}, waits until the robot's robot_status says it obeys that
// sample (at most --ack-timeout-s), then holds it — the writer keeps the latched sample, so that
// a robot or supervisor that joins later is stopped at once — until a later release arrives or
// SIGINT/SIGTERM (stopping the holder releases nothing: a running robot stays stopped until an
// explicit release). --no-hold: exit after the acknowledgement.
// Release: writes {engaged = false, stamp = now} and waits for the robot's acknowledgement.
// Exit: 0 acknowledged (raise: at some time while held), 1 not acknowledged in time (the sample
// was sent: a raise still stops a robot that joins while it is held), 2 bad options.

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <optional>
#include <thread>

#include "wmr/bus/bus.hpp"
#include "wmr/component/component.hpp"
#include "wmr/component/estop.hpp"
#include "wmr/config/cli_checks.hpp"

namespace {

namespace bus = wmr::bus;
using SteadyClock = std::chrono::steady_clock;

struct Options {
  bool release = false;
  std::string reason;
  std::string source;
  double ack_timeout_s = 5.0;
  bool no_hold = false;
};

std::string default_source(const wmr::component::Context& ctx) {
  if (!ctx.options.participant_name.empty()) return ctx.options.participant_name;
  char host[64] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  return "estop@" + std::string(host[0] != '\0' ? host : "local");
}

int estop(wmr::component::Context& ctx, const Options& o) {
  const std::string source = o.source.empty() ? default_source(ctx) : o.source;
  bus::Writer<bus::EmergencyStop> writer(*ctx.participant, ctx.topic(bus::topics::kEmergencyStop),
                                         ctx.qos(bus::topics::kEmergencyStop));
  bus::Reader<bus::EmergencyStop> others(*ctx.participant, ctx.topic(bus::topics::kEmergencyStop),
                                         ctx.qos(bus::topics::kEmergencyStop));
  bus::Reader<bus::RobotStatus> status(*ctx.participant, ctx.topic(bus::topics::kRobotStatus),
                                       ctx.qos(bus::topics::kRobotStatus));
  // Write once the robot is discovered (its robot_status writer matched, our writer has a reader),
  // at most --ack-timeout-s: the stamp is then the time it is sent to a robot that listens, not
  // the time before discovery (with no robot, it is written anyway and held for one that joins).
  const auto found_by = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                                 std::chrono::duration<double>(o.ack_timeout_s));
  const auto t0 = SteadyClock::now();
  bool found = false;
  while (!found && SteadyClock::now() < found_by && !wmr::component::stop_requested()) {
    found = status.matched() >= 1 && writer.matched() >= 1;
    if (!found) status.wait(std::chrono::milliseconds(5));
  }
  if (found) {
    ctx.log->info("robot {} discovered after {:.0f} ms", ctx.options.robot,
                  std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count());
  }
  bus::EmergencyStop m;
  m.robot.assign_truncated(ctx.options.robot);
  m.engaged = !o.release;
  m.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::system_clock::now().time_since_epoch())
                   .count();
  // Names this sample in the robot's acknowledgement (robot_status.estop_seq).
  m.seq = static_cast<std::uint32_t>((m.stamp_ns / 1000) & 0xffff'ffff);
  m.source.assign_truncated(source);
  m.reason.assign_truncated(o.reason);
  if (const auto r = writer.write(m); r != bus::WriteResult::kOk) {
    ctx.log->error("cannot write {}: {}", ctx.topic(bus::topics::kEmergencyStop),
                   bus::to_string(r));
    return 1;
  }
  ctx.log->info("emergency stop {} for {} by {}{}", m.engaged ? "RAISED" : "released",
                ctx.options.robot, source, o.reason.empty() ? "" : ": " + o.reason);

  // The robot's acknowledgement: a robot_status obeying this very sample.
  bool acked = false;
  // Holding: the robot obeys a release (another sample: its own seq, not engaged). The holder may
  // miss the release tool's sample itself (that tool may be gone before this reader matched it);
  // the robot's status says it too. A robot that obeys no sample (seq 0) releases nothing.
  std::optional<std::uint32_t> released_seq;
  auto poll_ack = [&] {
    bus::RobotStatus s;
    while (status.take(s)) {
      if (!acked && s.estop_seq == m.seq && s.estop_engaged == m.engaged) {
        acked = true;
        ctx.log->info("acknowledged by the robot {} at period {}", ctx.options.robot, s.period);
      } else if (acked && m.engaged && !s.estop_engaged && s.estop_seq != 0 &&
                 s.estop_seq != m.seq) {
        released_seq = s.estop_seq;
      }
    }
  };
  const auto ack_by = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                               std::chrono::duration<double>(o.ack_timeout_s));
  while (!acked && SteadyClock::now() < ack_by && !wmr::component::stop_requested()) {
    status.wait(std::chrono::milliseconds(20));
    poll_ack();
  }
  if (!acked) {
    ctx.log->warn("no robot {} acknowledged the {} in {} s (is it running on domain {}?){}",
                  ctx.options.robot, m.engaged ? "stop" : "release", o.ack_timeout_s,
                  ctx.options.domain,
                  m.engaged && !o.no_hold ? ": holding it for a robot that joins" : "");
  }
  if (m.engaged && !o.no_hold) {
    ctx.log->info(
        "holding the emergency stop of {} until released (tools/wmr estop --release "
        "--robot {}); Ctrl-C stops holding it and releases nothing",
        ctx.options.robot, ctx.options.robot);
    wmr::component::EstopLatch latch;
    latch.update(m);
    bus::EmergencyStop other;
    while (!wmr::component::stop_requested()) {
      others.wait(std::chrono::milliseconds(50));
      while (others.take(other)) latch.update(other);
      poll_ack();
      if (!latch.engaged()) {
        ctx.log->info("released by {}: no longer holding", latch.newest()->source.view());
        break;
      }
      if (released_seq) {
        ctx.log->info("the robot {} obeys a release (seq {}): no longer holding", ctx.options.robot,
                      *released_seq);
        break;
      }
    }
  }
  // Until every reliable reader has the sample (a writer that goes away takes it along).
  (void)writer.wait_for_acks(std::chrono::seconds(2));
  return acked ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return wmr::component::run_main(
      "estop", argc, argv,
      [&](CLI::App& app) {
        app.add_flag("--release", o.release, "release the emergency stop (default: raise it)");
        app.add_option("--reason", o.reason, "why (shown by the robot and the supervisor)");
        app.add_option("--source", o.source, "who (default: the participant name, estop@HOST)");
        app.add_option("--ack-timeout-s", o.ack_timeout_s,
                       "wait at most this long for the robot's acknowledgement")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
        app.add_flag("--no-hold", o.no_hold,
                     "raise: exit after the acknowledgement instead of holding the latched stop");
      },
      [&](wmr::component::Context& ctx) { return estop(ctx, o); });
}
