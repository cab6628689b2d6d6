#include "robot_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <thread>

#include "wmr/bus/bus.hpp"
#include "wmr/component/convert.hpp"
#include "wmr/robot/robot_core.hpp"

namespace wmr::robot_app {

namespace {

using component::Context;
using std::chrono::steady_clock;

constexpr auto kPoll = std::chrono::milliseconds(20);

class RobotApp {
 public:
  RobotApp(Context& ctx, const RobotOptions& o)
      : ctx_(ctx),
        options_(o),
        core_(sim::robot_config(ctx.run_config), o.initial_pose),
        clock_(*ctx.participant, ctx.topic(bus::topics::kClock), ctx.qos(bus::topics::kClock)),
        encoders_(*ctx.participant, ctx.topic(bus::topics::kEncoders), ctx.link_qos()),
        truth_(*ctx.participant, ctx.topic(bus::topics::kGroundTruth),
               ctx.qos(bus::topics::kGroundTruth)),
        wheel_cmd_(*ctx.participant, ctx.topic(bus::topics::kWheelCmd), ctx.link_qos()),
        task_(*ctx.participant, ctx.topic(bus::topics::kTask), bus::qos::kCommand) {}

  int run() {
    const int rc = ctx_.options.mode == component::Mode::kLockstep ? lockstep() : realtime();
    const robot::GuardCounters& c = core_.counters();
    ctx_.log->info(
        "{} periods; commands accepted {}, refused: non-finite {}, out of range {}, out of "
        "sequence {}, stale {}; watchdog stops {}; radio frames lost {}",
        core_.period(), c.accepted, c.non_finite, c.out_of_range, c.out_of_sequence, c.stale,
        c.watchdog_stops, core_.frames_lost());
    const Pose2& p = core_.emulator().true_pose();
    ctx_.log->info("true pose at the start of period {}: {:.17g} {:.17g} {:.17g}", core_.period(),
                   p.x, p.y, p.theta);
    return rc;
  }

 private:
  /// True once an idle task with start_period ≤ k arrived.
  bool end_reached(std::uint32_t k) {
    bus::Task t;
    while (task_.take(t)) {
      if (t.kind == bus::TaskKind::kIdle)
        idle_from_ = std::min(idle_from_.value_or(t.start_period), t.start_period);
    }
    return idle_from_ && *idle_from_ <= k;
  }

  bool wait_for_readers() {
    const auto deadline =
        steady_clock::now() + std::chrono::duration_cast<steady_clock::duration>(
                                  std::chrono::duration<double>(options_.match_timeout_s));
    while (clock_.matched() < options_.wait_clock_readers ||
           encoders_.matched() < options_.wait_encoder_readers || wheel_cmd_.matched() < 1) {
      if (component::stop_requested()) return false;
      if (steady_clock::now() >= deadline) {
        ctx_.log->error(
            "readers did not match in {} s: clock {}/{}, encoders {}/{}, wheel_cmd writers {}/1",
            options_.match_timeout_s, clock_.matched(), options_.wait_clock_readers,
            encoders_.matched(), options_.wait_encoder_readers, wheel_cmd_.matched());
        return false;
      }
      std::this_thread::sleep_for(kPoll);
    }
    return true;
  }

  /// Publishes clock{k}, encoders{k} (if delivered) and ground_truth{k}.
  void publish_period(const robot::RobotCore::Report& r) {
    const std::int64_t stamp = component::period_stamp_ns(r.period, core_.config().period_s);
    bus::Clock c;
    c.seq = r.period;
    c.step = r.period;
    c.sim_time_ns = stamp;
    c.measured = r.delivered_at_s.has_value();
    if (c.measured) {
      bus::EncoderSample e = component::to_message(r.sample, ctx_.options.robot);
      e.seq = r.period;
      e.stamp_ns = stamp;
      encoders_.write(e);
    }
    truth_.write(component::to_ground_truth(ctx_.options.robot, r.period, stamp,
                                            core_.emulator().true_pose(),
                                            core_.emulator().true_twist()));
    clock_.write(c);
  }

  int lockstep() {
    if (!wait_for_readers()) return component::stop_requested() ? 0 : 1;
    ctx_.log->info("lockstep: clock readers {}, encoder readers {}: starting", clock_.matched(),
                   encoders_.matched());
    bus::WheelCommand cmd;
    for (;;) {
      const std::uint32_t k = core_.period();
      if (component::stop_requested() || end_reached(k)) break;
      if (options_.max_periods != 0 && k >= options_.max_periods) break;
      const robot::RobotCore::Report r = core_.begin_period();
      publish_period(r);
      if (r.delivered_at_s) {
        // Wait for wheel_cmd{k}; older ones (should not happen) are dropped.
        const auto start = steady_clock::now();
        bool got = false;
        while (!got) {
          while (wheel_cmd_.take(cmd)) {
            if (cmd.seq == k) {
              got = true;
              break;
            }
          }
          if (got) break;
          if (component::stop_requested() || end_reached(k)) return 0;
          if (options_.command_timeout_s > 0.0 &&
              steady_clock::now() - start >
                  std::chrono::duration<double>(options_.command_timeout_s)) {
            ctx_.log->error("no wheel_cmd{{{}}} in {} s: stopping", k, options_.command_timeout_s);
            return 1;
          }
          wheel_cmd_.wait(kPoll);
        }
        core_.receive_command(k, component::wheels_of(cmd), *r.delivered_at_s);
      }
      core_.end_period();
    }
    return 0;
  }

  int realtime() {
    using namespace std::chrono;
    const auto period =
        duration_cast<steady_clock::duration>(duration<double>(core_.config().period_s));
    auto next = steady_clock::now();
    std::uint64_t overruns = 0;
    bus::WheelCommand cmd;
    while (!component::stop_requested()) {
      const std::uint32_t k = core_.period();
      if (end_reached(k)) break;
      if (options_.max_periods != 0 && k >= options_.max_periods) break;
      const robot::RobotCore::Report r = core_.begin_period();
      publish_period(r);
      // Half a period for the answer, then the newest command is handed to the radio.
      std::this_thread::sleep_until(next + period / 2);
      std::optional<bus::WheelCommand> newest;
      while (wheel_cmd_.take(cmd)) {
        if (!newest || cmd.seq > newest->seq) newest = cmd;
      }
      if (newest) {
        core_.receive_command(newest->seq, component::wheels_of(*newest),
                              r.delivered_at_s.value_or(core_.time_s()));
      }
      core_.end_period();
      next += period;
      if (steady_clock::now() > next) {
        ++overruns;
        next = steady_clock::now();
      }
      std::this_thread::sleep_until(next);
    }
    ctx_.log->info("real time: {} overruns", overruns);
    return 0;
  }

  Context& ctx_;
  RobotOptions options_;
  robot::RobotCore core_;
  bus::Writer<bus::Clock> clock_;
  bus::Writer<bus::EncoderSample> encoders_;
  bus::Writer<bus::GroundTruth> truth_;
  bus::Reader<bus::WheelCommand> wheel_cmd_;
  bus::Reader<bus::Task> task_;
  std::optional<std::uint32_t> idle_from_;
};

}  // namespace

std::string check_driver(const std::string& driver) {
  if (driver == "emulator") return {};
  if (driver == "serial")
    return "serial: not implemented in this build; available drivers: emulator";
  return "'" + driver + "': unknown; available drivers: emulator";
}

int run(Context& ctx, const RobotOptions& options) {
  if (const std::string why = check_driver(options.driver); !why.empty()) {
    throw std::invalid_argument("--driver " + why);
  }
  RobotApp app(ctx, options);
  return app.run();
}

}  // namespace wmr::robot_app
