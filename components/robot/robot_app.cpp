#include "robot_app.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "wmr/bus/bus.hpp"
#include "wmr/component/convert.hpp"
#include "wmr/component/estop.hpp"
#include "wmr/component/fleet.hpp"
#include "wmr/config/run_settings.hpp"
#include "wmr/robot/robot_core.hpp"
#include "wmr/serial/serial_driver.hpp"
#include "wmr/util/histogram.hpp"

namespace wmr::robot_app {

namespace {

using component::Context;
using std::chrono::steady_clock;

constexpr auto kPoll = std::chrono::milliseconds(20);

/// median, p99 and max of `v` (µs) as JSON; nulls when empty.
/// count, median, p99 and max of a histogram (percentiles within 1/64, util/histogram.hpp).
nlohmann::json summary_us(const util::Histogram& h) {
  auto value = [](std::optional<double> v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  nlohmann::json j;
  j["count"] = h.count();
  j["median"] = value(h.quantile(0.5));
  j["p99"] = value(h.quantile(0.99));
  j["max"] = value(h.max());
  if (h.refused() != 0) j["refused"] = h.refused();  // negative: clocks of two hosts
  return j;
}

double to_us(steady_clock::duration d) {
  return std::chrono::duration<double, std::micro>(d).count();
}

/// The monotonic clock in seconds: the time base of a hardware driver.
double mono_s() {
  return std::chrono::duration<double>(steady_clock::now().time_since_epoch()).count();
}

/// Waits until `fd` is readable or `until` (fd < 0: sleeps until then).
void wait_readable(int fd, steady_clock::time_point until) {
  const auto now = steady_clock::now();
  if (now >= until) return;
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(until - now).count() + 1;
  if (fd < 0) {
    std::this_thread::sleep_until(until);
    return;
  }
  pollfd p{fd, POLLIN, 0};
  (void)::poll(&p, 1, static_cast<int>(std::min<long long>(ms, 1000)));
}

std::unique_ptr<robot::WheelDriver> make_driver(Context& ctx, const RobotOptions& o) {
  if (o.driver == "emulator") return nullptr;
  serial::SerialDriverConfig c;
  c.device = o.device;
  c.baud = o.baud;
  c.reconnect = o.reconnect;
  c.silence_timeout_s = o.silence_timeout_s;
  c.board = ctx.run_config.robot;
  auto d = std::make_unique<serial::SerialDriver>(c, mono_s());
  const robot::LinkStatus st = d->status();
  if (st.state == robot::LinkState::kDown) {
    ctx.log->warn("serial: link down at start: {} (retrying: --reconnect)", st.reason);
  } else {
    ctx.log->info("serial: {} open at {} bit/s", o.device, o.baud);
  }
  return d;
}

robot::RobotCore make_core(Context& ctx, const RobotOptions& o, std::uint32_t first_period) {
  const robot::RobotCoreConfig config = sim::robot_config(ctx.run_config);
  if (auto d = make_driver(ctx, o)) return robot::RobotCore(std::move(d), config, first_period);
  return robot::RobotCore(config, o.initial_pose, first_period);
}

/// Before period 0: until the clock and the encoders have their readers and wheel_cmd a writer
/// (--wait-for, --wait-for-encoders), at most --match-timeout. False on a stop or a time-out
/// (logged with the counts).
bool wait_for_readers(const Context& ctx, const RobotOptions& o,
                      const bus::Writer<bus::Clock>& clock,
                      const bus::Writer<bus::EncoderSample>& encoders,
                      const bus::Reader<bus::WheelCommand>& wheel_cmd) {
  const auto deadline = steady_clock::now() + std::chrono::duration_cast<steady_clock::duration>(
                                                  std::chrono::duration<double>(o.match_timeout_s));
  while (clock.matched() < o.wait_clock_readers || encoders.matched() < o.wait_encoder_readers ||
         wheel_cmd.matched() < 1) {
    if (component::stop_requested()) return false;
    if (steady_clock::now() >= deadline) {
      ctx.log->error(
          "readers did not match in {} s: clock {}/{}, encoders {}/{}, wheel_cmd writers {}/1",
          o.match_timeout_s, clock.matched(), o.wait_clock_readers, encoders.matched(),
          o.wait_encoder_readers, wheel_cmd.matched());
      return false;
    }
    std::this_thread::sleep_for(kPoll);
  }
  return true;
}

class RobotApp {
 public:
  RobotApp(Context& ctx, const RobotOptions& o, std::uint32_t first_period)
      : ctx_(ctx),
        options_(o),
        core_(make_core(ctx, o, first_period)),
        hardware_(core_.driver().emulator() == nullptr),
        clock_(*ctx.participant, ctx.topic(bus::topics::kClock), ctx.qos(bus::topics::kClock)),
        encoders_(*ctx.participant, ctx.topic(bus::topics::kEncoders), ctx.link_qos()),
        truth_(*ctx.participant, ctx.topic(bus::topics::kGroundTruth),
               ctx.qos(bus::topics::kGroundTruth)),
        wheel_cmd_(*ctx.participant, ctx.topic(bus::topics::kWheelCmd), ctx.link_qos()),
        task_(*ctx.participant, ctx.topic(bus::topics::kTask), bus::qos::kCommand),
        status_(*ctx.participant, ctx.topic(bus::topics::kRobotStatus),
                ctx.qos(bus::topics::kRobotStatus)),
        estop_(*ctx.participant, ctx.topic(bus::topics::kEmergencyStop),
               ctx.qos(bus::topics::kEmergencyStop)),
        status_every_(std::max<std::uint32_t>(
            1, static_cast<std::uint32_t>(std::lround(1.0 / core_.config().period_s)))) {
    wheel_cmd_.on_event(component::writer_watch(
        ctx_, wheel_cmd_.topic(), "the watchdog stops the wheels 3 periods after the last one"));
  }

  int run() {
    const int rc = ctx_.options.mode == component::Mode::kLockstep ? lockstep() : realtime();
    if (hardware_) {
      // Leave the wheels stopped: the boards hold the last command until their watchdog runs out.
      core_.driver().write({}, mono_s());
      core_.driver().finish_period(mono_s());
    }
    // The final counters (a late reader gets them: the profile is transient local).
    publish_status(core_.period(),
                   component::period_stamp_ns(core_.period(), core_.config().period_s),
                   core_.driver().status());
    const robot::GuardCounters& c = core_.counters();
    const robot::LinkStatus link = core_.driver().status();
    const robot::LinkCounters& l = link.counters;
    ctx_.log->info(
        "{} periods; commands accepted {}, refused: non-finite {}, out of range {}, out of "
        "sequence {}, stale {}, emergency stop {}; watchdog stops {}; limited in {} periods; "
        "radio frames lost {}",
        core_.period(), c.accepted, c.non_finite, c.out_of_range, c.out_of_sequence, c.stale,
        c.estopped, c.watchdog_stops, c.limited, core_.frames_lost());
    ctx_.log->info(
        "link ({}): {}; frames rx {} tx {}, bytes rx {} tx {}, CRC errors {}, bad frames {}, "
        "resync bytes {}, seq gaps {}, duplicates {}, superseded {}, link downs {}, reconnects {}",
        core_.driver().name(), robot::to_string(link.state), l.frames_rx, l.frames_tx, l.bytes_rx,
        l.bytes_tx, l.crc_errors, l.bad_frames, l.resyncs, l.seq_gaps, l.duplicates, l.superseded,
        l.link_downs, l.reconnects);
    if (const robot::Emulator* e = core_.driver().emulator()) {
      const Pose2& p = e->true_pose();
      ctx_.log->info("true pose at the start of period {}: {:.17g} {:.17g} {:.17g}", core_.period(),
                     p.x, p.y, p.theta);
    }
    if (!options_.report_file.empty()) write_report(rc);
    component::flush_writers(ctx_, component::kFlushTimeout, clock_, encoders_, truth_, status_);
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
    return robot_app::wait_for_readers(ctx_, options_, clock_, encoders_, wheel_cmd_);
  }

  /// Publishes clock{k}, encoders{k} (if delivered) and ground_truth{k}.
  void publish_period(const robot::RobotCore::Report& r) {
    period_wall_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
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
      sensed_at_ = steady_clock::now();
      sensed_wall_ = std::chrono::system_clock::now();
      ctx_.write(encoders_, e);
    }
    if (const robot::Emulator* emu = core_.driver().emulator()) {
      ctx_.write(truth_, component::to_ground_truth(ctx_.options.robot, r.period, stamp,
                                                    emu->true_pose(), emu->true_twist()));
    }
    ctx_.write(clock_, c);
    watch_link(r.period, stamp);
  }

  /// After period k ended: each time the watchdog stopped the wheels (a command moves them for
  /// watchdog_periods periods at most, its own included), and each time commands come again:
  /// logged, and in --report (`watchdog_events`, the newest 100, with the wall clock of the start
  /// of period k, from which the stop frame is in force).
  void watch_watchdog(std::uint32_t k) {
    const std::uint64_t stops = core_.counters().watchdog_stops;
    const bool stopping = stops > watchdog_seen_;
    watchdog_seen_ = stops;
    if (stopping == watchdog_active_) return;
    watchdog_active_ = stopping;
    if (stopping) {
      ctx_.log->warn("period {}: no valid command for {} periods: wheels stopped (watchdog)", k,
                     core_.config().guard.watchdog_periods);
    } else {
      ctx_.log->info("period {}: commands again: the watchdog let go", k);
    }
    if (watchdog_events_.size() >= 100) watchdog_events_.erase(watchdog_events_.begin());
    watchdog_events_.push_back(
        {{"stopped", stopping}, {"period", k}, {"wall_ns", period_wall_ns_}});
  }

  /// robot_status about once a second and at every change of the link's state, which is also
  /// logged (the reason names the device).
  void watch_link(std::uint32_t k, std::int64_t stamp) {
    const robot::LinkStatus st = core_.driver().status();
    const bool changed = st.state != link_state_ || st.reason != link_reason_;
    if (changed) {
      if (st.state == robot::LinkState::kDown) {
        ctx_.log->error("link down: {}", st.reason);
      } else {
        ctx_.log->info("link up ({}): reports arrive again", core_.driver().name());
      }
      link_state_ = st.state;
      link_reason_ = st.reason;
    }
    if (changed || k == core_.first_period() || (k - core_.first_period()) % status_every_ == 0) {
      publish_status(k, stamp, st);
    }
  }

  void publish_status(std::uint32_t k, std::int64_t stamp, const robot::LinkStatus& st) {
    bus::RobotStatus m =
        component::to_status(ctx_.options.robot, status_seq_++, k, stamp, core_.driver().name(),
                             options_.device, core_.counters(), st);
    m.estop_engaged = core_.emergency_stopped();
    m.estop_period = core_.emergency_stop_period().value_or(0);
    if (m.estop_engaged) m.estop_source.assign_truncated(latch_.newest()->source.view());
    if (latch_.newest()) m.estop_seq = latch_.newest()->seq;
    ctx_.write(status_, m);
  }

  /// The emergency stop (docs/SECURITY.md): every sample that came is folded into the latch;
  /// a change engages or releases the core from the current period on, is logged, and is
  /// published in robot_status at once. Called at the start of every period (before the guard)
  /// and before every command is handed to the core.
  void check_estop() {
    bus::EmergencyStop m;
    bus::SampleInfo info;
    bool changed = false;
    std::int64_t source_ns = 0;
    for (const auto& [p, ns] : pending_estops_) {
      if (latch_.update(p)) {
        changed = true;
        source_ns = ns;
      }
    }
    pending_estops_.clear();
    while (estop_.take(m, &info)) {
      if (latch_.update(m)) {
        changed = true;
        source_ns = info.source_timestamp_ns;
      }
    }
    if (!changed || latch_.engaged() == core_.emergency_stopped()) return;
    const bus::EmergencyStop& n = *latch_.newest();
    core_.set_emergency_stop(n.engaged);
    const std::uint32_t k = core_.period();
    const double latency_us = std::chrono::duration<double, std::micro>(
                                  std::chrono::system_clock::now().time_since_epoch() -
                                  std::chrono::nanoseconds(source_ns))
                                  .count();
    if (n.engaged) {
      ctx_.log->error("period {}: {} (seq {}): wheels held at zero until released", k,
                      latch_.status(), n.seq);
    } else {
      ctx_.log->warn("period {}: emergency stop released by {} (seq {})", k, n.source.view(),
                     n.seq);
    }
    estop_events_.push_back({{"engaged", n.engaged},
                             {"seq", n.seq},
                             {"source", std::string(n.source.view())},
                             {"reason", std::string(n.reason.view())},
                             {"period", k},
                             {"latency_us", latency_us}});
    publish_status(k, component::period_stamp_ns(k, core_.config().period_s),
                   core_.driver().status());
  }

  /// The driver's time base: a hardware driver's is the monotonic clock; the emulator's is the
  /// period's time k·T_s (nullopt: RobotCore's default).
  [[nodiscard]] std::optional<double> driver_now() const {
    return hardware_ ? std::optional<double>(mono_s()) : std::nullopt;
  }

  /// A hardware driver: the next report from the boards, waiting at most until `until`.
  bool wait_for_report(steady_clock::time_point until) {
    robot::WheelDriver& d = core_.driver();
    while (!d.poll_input(mono_s())) {
      if (component::stop_requested() || steady_clock::now() >= until) return false;
      wait_readable(d.wait_fd(), std::min(until, steady_clock::now() + kPoll));
    }
    return true;
  }

  /// Before the first period: an emergency stop raised before this robot started is obeyed from
  /// that period on. For every estop tool discovered so far ("wmr-estop", "estop@host"), wait
  /// (at most 1 s) until the emergency_stop reader matched as many writers and their latched
  /// samples are in. (A holder discovered only later is obeyed from the period it arrives in.)
  void await_latched_estop() {
    const auto until = steady_clock::now() + std::chrono::seconds(1);
    int holders = 0;
    for (;;) {
      holders = 0;
      for (const auto& name : ctx_.participant->remote_participants())
        holders += component::is_estop_participant(name) ? 1 : 0;
      if (estop_.matched() >= holders || steady_clock::now() >= until ||
          component::stop_requested()) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (holders > 0) {
      // Transient local: the samples follow the match; each holder has exactly one.
      int got = 0;
      bus::EmergencyStop m;
      bus::SampleInfo info;
      while (got < holders && steady_clock::now() < until && !component::stop_requested()) {
        while (estop_.take(m, &info)) {
          ++got;
          pending_estops_.push_back({m, info.source_timestamp_ns});
        }
        estop_.wait(std::chrono::milliseconds(10));
      }
      ctx_.log->info("{} emergency-stop holder(s) on the domain, {} latched sample(s) read",
                     holders, got);
    }
    check_estop();
  }

  int lockstep() {
    if (!wait_for_readers()) return component::stop_requested() ? 0 : 1;
    await_latched_estop();
    ctx_.log->info("lockstep: clock readers {}, encoder readers {}: starting", clock_.matched(),
                   encoders_.matched());
    bus::WheelCommand cmd;
    for (;;) {
      const std::uint32_t k = core_.period();
      if (component::stop_requested() || end_reached(k)) break;
      if (options_.max_periods != 0 && k >= options_.max_periods) break;
      check_estop();
      if (hardware_) {
        // Serial lockstep (wmr-board --lockstep is clocked by the command frames): the board's
        // report of this period comes after the previous period's frame.
        const double timeout = options_.command_timeout_s > 0.0 ? options_.command_timeout_s : 1e9;
        if (!wait_for_report(steady_clock::now() +
                             std::chrono::duration_cast<steady_clock::duration>(
                                 std::chrono::duration<double>(timeout)))) {
          if (component::stop_requested()) return 0;
          ctx_.log->error("no report from the board on {} in {} s (link {}: {})", options_.device,
                          timeout, robot::to_string(core_.driver().status().state),
                          core_.driver().status().reason);
          return 1;
        }
      }
      const robot::RobotCore::Report r = core_.begin_period(driver_now());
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
        check_estop();
        core_.receive_command(r.period, component::wheels_of(cmd),
                              driver_now().value_or(*r.delivered_at_s));
      }
      core_.end_period(driver_now());
      watch_watchdog(r.period);
    }
    return 0;
  }

  int realtime() {
    using namespace std::chrono;
    const auto period =
        duration_cast<steady_clock::duration>(duration<double>(core_.config().period_s));
    if (options_.wait_readers) {
      if (!wait_for_readers()) return component::stop_requested() ? 0 : 1;
      ctx_.log->info(
          "real time: clock readers {}, encoder readers {}, wheel_cmd writers {}: starting",
          clock_.matched(), encoders_.matched(), wheel_cmd_.matched());
    }
    await_latched_estop();
    auto next = steady_clock::now();
    bus::WheelCommand cmd;
    while (!component::stop_requested()) {
      const std::uint32_t k = core_.period();
      if (end_reached(k)) break;
      if (options_.max_periods != 0 && k - core_.first_period() >= options_.max_periods) break;
      check_estop();
      if (options_.max_served_periods != 0 && served_from_ &&
          k - *served_from_ >= options_.max_served_periods) {
        break;
      }
      if (hardware_) {
        // Hardware-timed: the period begins when the boards' report arrives (they latch on their
        // own clock); without one by half a period late, it begins unmeasured.
        const bool got = wait_for_report(next + period / 2);
        next = steady_clock::now();
        if (!got && component::stop_requested()) break;
      }
      const robot::RobotCore::Report r = core_.begin_period(driver_now());
      publish_period(r);
      // Every command that arrives within half a period goes to the core (the guard judges each
      // as it comes); the wait ends as soon as the answer to this report is in.
      const double sent_at = r.delivered_at_s.value_or(core_.time_s());
      const auto answer_by = next + period / 2;
      bool answered = false;
      while (!answered) {
        bus::SampleInfo info;
        while (wheel_cmd_.take(cmd, &info)) {
          check_estop();
          core_.receive_command(cmd.seq, component::wheels_of(cmd), driver_now().value_or(sent_at));
          if (cmd.seq == r.period && r.delivered_at_s && !answered) {
            answered = true;
            const double latency = to_us(steady_clock::now() - sensed_at_);
            latency_us_.add(latency);
            window_latency_us_.add(latency);
            // Split by the command's source timestamp (CLOCK_REALTIME of the writer, this host):
            // encoders{k} written → wheel_cmd{k} written (odometry, controller and two hops),
            // and the last hop.
            const auto written = std::chrono::system_clock::time_point(
                std::chrono::duration_cast<std::chrono::system_clock::duration>(
                    std::chrono::nanoseconds(info.source_timestamp_ns)));
            upstream_us_.add(
                std::chrono::duration<double, std::micro>(written - sensed_wall_).count());
            last_hop_us_.add(std::chrono::duration<double, std::micro>(
                                 std::chrono::system_clock::now() - written)
                                 .count());
          }
        }
        const auto now = steady_clock::now();
        if (answered || now >= answer_by || component::stop_requested()) break;
        wheel_cmd_.wait(answer_by - now);
      }
      if (r.delivered_at_s && !answered) {
        ++unanswered_;
        if (served_from_) ++unanswered_served_;
      }
      core_.end_period(driver_now());
      watch_watchdog(r.period);
      if (!served_from_ && core_.counters().accepted > 0) {
        served_from_ = r.period;
        ctx_.log->info("period {}: first command accepted (served)", r.period);
      }
      next += period;
      if (hardware_) continue;  // the next report sets the pace
      if (steady_clock::now() > next) {
        ++overruns_;
        next = steady_clock::now();
      }
      std::this_thread::sleep_until(next);
      wakeup_us_.add(to_us(steady_clock::now() - next));
      if (options_.report_every_s > 0.0 && !options_.report_file.empty() &&
          steady_clock::now() >= next_report_) {
        write_report(0);
        window_latency_us_ = {};
        next_report_ =
            steady_clock::now() + std::chrono::duration_cast<steady_clock::duration>(
                                      std::chrono::duration<double>(options_.report_every_s));
      }
    }
    ctx_.log->info(
        "real time: {} overruns, {} reports unanswered within half a period, {} periods skipped "
        "to follow the boards' clock",
        overruns_, unanswered_, core_.periods_skipped());
    return 0;
  }

  void write_report(int rc) {
    const robot::GuardCounters& c = core_.counters();
    nlohmann::json j;
    j["robot"] = ctx_.options.robot;
    j["mode"] = component::to_string(ctx_.options.mode);
    j["exit_code"] = rc;
    j["first_period"] = core_.first_period();
    j["next_period"] = core_.period();
    j["periods"] = core_.period() - core_.first_period();
    j["commands"] = {{"accepted", c.accepted},
                     {"non_finite", c.non_finite},
                     {"out_of_range", c.out_of_range},
                     {"out_of_sequence", c.out_of_sequence},
                     {"stale", c.stale},
                     {"watchdog_stops", c.watchdog_stops},
                     {"estopped", c.estopped},
                     {"limited", c.limited}};
    j["emergency_stops"] = estop_events_;
    j["watchdog_events"] = watchdog_events_;
    j["estop_engaged"] = core_.emergency_stopped();
    j["radio_frames_lost"] = core_.frames_lost();
    j["driver"] = core_.driver().name();
    const robot::LinkStatus link = core_.driver().status();
    const robot::LinkCounters& l = link.counters;
    j["link"] = {{"state", robot::to_string(link.state)},
                 {"reason", link.reason},
                 {"frames_rx", l.frames_rx},
                 {"frames_tx", l.frames_tx},
                 {"bytes_rx", l.bytes_rx},
                 {"bytes_tx", l.bytes_tx},
                 {"crc_errors", l.crc_errors},
                 {"bad_frames", l.bad_frames},
                 {"resyncs", l.resyncs},
                 {"seq_gaps", l.seq_gaps},
                 {"duplicates", l.duplicates},
                 {"frames_lost", l.frames_lost},
                 {"superseded", l.superseded},
                 {"link_downs", l.link_downs},
                 {"reconnects", l.reconnects}};
    if (const robot::Emulator* e = core_.driver().emulator()) {
      const Pose2& p = e->true_pose();
      j["true_pose"] = {{"x", p.x}, {"y", p.y}, {"theta", p.theta}};
    }
    if (ctx_.options.mode == component::Mode::kRealtime) {
      j["period_s"] = core_.config().period_s;
      j["overruns"] = overruns_;
      j["periods_skipped"] = core_.periods_skipped();
      j["unanswered"] = unanswered_;
      j["unanswered_once_served"] = unanswered_served_;
      j["served_from_period"] = served_from_ ? nlohmann::json(*served_from_) : nlohmann::json();
      j["sense_to_actuate_us"] = summary_us(latency_us_);
      j["sense_to_command_written_us"] = summary_us(upstream_us_);
      j["command_hop_us"] = summary_us(last_hop_us_);
      j["wakeup_jitter_us"] = summary_us(wakeup_us_);
      if (options_.report_every_s > 0.0) {
        j["window"] = {{"sense_to_actuate_us", summary_us(window_latency_us_)}};
      }
    }
    // Replaced whole: a reader never sees half a report.
    if (const std::string error = component::replace_file(options_.report_file, j.dump(2) + "\n");
        !error.empty()) {
      ctx_.log->error("--report {}", error);
    }
  }

  Context& ctx_;
  RobotOptions options_;
  robot::RobotCore core_;
  bool hardware_ = false;  ///< the driver is real (serial): its clock is the monotonic one
  robot::LinkState link_state_ = robot::LinkState::kUp;
  std::string link_reason_;
  bus::Writer<bus::Clock> clock_;
  bus::Writer<bus::EncoderSample> encoders_;
  bus::Writer<bus::GroundTruth> truth_;
  bus::Reader<bus::WheelCommand> wheel_cmd_;
  bus::Reader<bus::Task> task_;
  bus::Writer<bus::RobotStatus> status_;
  bus::Reader<bus::EmergencyStop> estop_;
  component::EstopLatch latch_;
  /// Samples read before the first period (await_latched_estop()), with their source stamps.
  std::vector<std::pair<bus::EmergencyStop, std::int64_t>> pending_estops_;
  nlohmann::json estop_events_ = nlohmann::json::array();     ///< each change, for --report
  nlohmann::json watchdog_events_ = nlohmann::json::array();  ///< the newest 100, for --report
  std::uint64_t watchdog_seen_ = 0;
  std::int64_t period_wall_ns_ = 0;  ///< CLOCK_REALTIME when the current period began
  bool watchdog_active_ = false;
  std::uint32_t status_every_ = 20;  ///< periods between two statuses (about 1 s)
  std::uint32_t status_seq_ = 0;
  std::optional<std::uint32_t> idle_from_;
  steady_clock::time_point sensed_at_{};  ///< when the newest encoders{k} was written
  util::Histogram latency_us_;            ///< real time: encoders{k} → wheel_cmd{k} applied
  util::Histogram window_latency_us_;     ///< the same since the last periodic report
  steady_clock::time_point next_report_ = steady_clock::now();
  std::chrono::system_clock::time_point sensed_wall_{};  ///< the same on CLOCK_REALTIME
  util::Histogram upstream_us_;  ///< encoders{k} written → wheel_cmd{k} written (source stamp)
  util::Histogram last_hop_us_;  ///< wheel_cmd{k} written → applied
  util::Histogram wakeup_us_;    ///< real time: wake-up − deadline
  std::uint64_t overruns_ = 0;
  std::uint64_t unanswered_ = 0;
  std::uint64_t unanswered_served_ = 0;       ///< of those, after the first accepted command
  std::optional<std::uint32_t> served_from_;  ///< real time: the first accepted command's period
};

/// A fleet's robot process (docs/FLEET.md): N emulated robots on the fleet's topics, one keyed
/// instance each, clocked together — one clock per period for all of them. Each robot is a
/// RobotCore seeded with the run's seed + its index, so robot i runs exactly as `wmr sim --task
/// <its task> --seed <seed + i>`. A robot whose idle task came is frozen: from that period it is
/// neither stepped nor published, and its commands are not waited for.
class FleetRobots {
 public:
  FleetRobots(Context& ctx, const RobotOptions& o)
      : ctx_(ctx),
        options_(o),
        index_(ctx.options.robots),
        clock_(*ctx.participant, ctx.topic(bus::topics::kClock), ctx.qos(bus::topics::kClock)),
        encoders_(*ctx.participant, ctx.topic(bus::topics::kEncoders), ctx.link_qos()),
        truth_(*ctx.participant, ctx.topic(bus::topics::kGroundTruth),
               ctx.qos(bus::topics::kGroundTruth)),
        wheel_cmd_(*ctx.participant, ctx.topic(bus::topics::kWheelCmd), ctx.link_qos()),
        task_(*ctx.participant, ctx.topic(bus::topics::kTask), bus::qos::kCommand),
        status_(*ctx.participant, ctx.topic(bus::topics::kRobotStatus),
                ctx.qos(bus::topics::kRobotStatus)),
        estop_(*ctx.participant, ctx.topic(bus::topics::kEmergencyStop),
               ctx.qos(bus::topics::kEmergencyStop)),
        commands_(wheel_cmd_, index_) {
    const config::Fleet& fleet = *ctx.options.fleet;
    units_.reserve(fleet.robots.size());
    for (const config::FleetRobot& r : fleet.robots) {
      const sim::RunConfig rc = config::build_run_config(
          ctx.options.profile, ctx.options.seed + r.seed_offset, ctx.options.sets);
      units_.push_back(std::make_unique<Unit>(
          r.name, robot::RobotCore(sim::robot_config(rc), r.plan.initial_pose, 0)));
    }
    commands_.set_auto_drain(false);  // take_commands() drains once for all the robots
    period_s_ = units_.front()->core.config().period_s;
    status_every_ =
        std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(1.0 / period_s_)));
    wheel_cmd_.on_event(component::writer_watch(
        ctx_, wheel_cmd_.topic(), "the watchdog stops the wheels 3 periods after the last one"));
  }

  int run() {
    const int rc = ctx_.options.mode == component::Mode::kLockstep ? lockstep() : realtime();
    robot::GuardCounters total;
    for (const auto& u : units_) {
      publish_status(*u);
      const robot::GuardCounters& c = u->core.counters();
      total.accepted += c.accepted;
      total.non_finite += c.non_finite;
      total.out_of_range += c.out_of_range;
      total.out_of_sequence += c.out_of_sequence;
      total.stale += c.stale;
      total.estopped += c.estopped;
      total.watchdog_stops += c.watchdog_stops;
      const Pose2& p = u->core.driver().emulator()->true_pose();
      ctx_.log->debug("{}: {} periods; true pose {:.17g} {:.17g} {:.17g}", u->name,
                      u->core.period(), p.x, p.y, p.theta);
    }
    ctx_.log->info(
        "{} robots, {} periods; commands accepted {}, refused: non-finite {}, out of range {}, "
        "out of sequence {}, stale {}, emergency stop {}; watchdog stops {}; commands of robots "
        "not in the fleet {}",
        units_.size(), periods_, total.accepted, total.non_finite, total.out_of_range,
        total.out_of_sequence, total.stale, total.estopped, total.watchdog_stops,
        commands_.foreign());
    if (!options_.report_file.empty()) write_report(rc, total);
    component::flush_writers(ctx_, component::kFlushTimeout, clock_, encoders_, truth_, status_);
    return rc;
  }

 private:
  struct Unit {
    Unit(std::string n, robot::RobotCore c) : name(std::move(n)), core(std::move(c)) {}
    std::string name;
    robot::RobotCore core;
    component::EstopLatch latch;
    std::optional<std::uint32_t> idle_from;
    bool ended = false;
    std::uint32_t status_seq = 0;
    std::optional<robot::RobotCore::Report> report;  ///< this period's
    bool answered = false;
    steady_clock::time_point sensed_at{};
    std::uint64_t unanswered = 0;
  };

  /// Folds in the tasks (an idle task ends its robot) and the emergency stops that came.
  void take_inputs() {
    bus::Task t;
    while (task_.take(t)) {
      const auto i = index_.find(t.robot.view());
      if (!i || t.kind != bus::TaskKind::kIdle) continue;
      Unit& u = *units_[*i];
      u.idle_from = std::min(u.idle_from.value_or(t.start_period), t.start_period);
    }
    bus::EmergencyStop m;
    while (estop_.take(m)) {
      const auto i = index_.find(m.robot.view());
      if (!i) continue;
      Unit& u = *units_[*i];
      if (!u.latch.update(m) || u.latch.engaged() == u.core.emergency_stopped()) continue;
      u.core.set_emergency_stop(u.latch.engaged());
      if (u.latch.engaged()) {
        ctx_.log->error("{}: period {}: {} (seq {}): wheels held at zero until released", u.name,
                        u.core.period(), u.latch.status(), u.latch.newest()->seq);
      } else {
        ctx_.log->warn("{}: period {}: emergency stop released by {}", u.name, u.core.period(),
                       u.latch.newest()->source.view());
      }
      publish_status(u);
    }
  }

  void publish_status(Unit& u) {
    bus::RobotStatus m = component::to_status(
        u.name, u.status_seq++, u.core.period(),
        component::period_stamp_ns(u.core.period(), period_s_), u.core.driver().name(), "",
        u.core.counters(), u.core.driver().status());
    m.estop_engaged = u.core.emergency_stopped();
    m.estop_period = u.core.emergency_stop_period().value_or(0);
    if (m.estop_engaged) m.estop_source.assign_truncated(u.latch.newest()->source.view());
    if (u.latch.newest()) m.estop_seq = u.latch.newest()->seq;
    ctx_.write(status_, m);
  }

  /// Begins period k for every robot still running: encoders{k} and ground_truth{k} of each,
  /// then the one clock{k} with the robots whose report was lost. False when none is running.
  bool begin_period(std::uint32_t k) {
    bus::Clock c;
    c.seq = k;
    c.step = k;
    c.sim_time_ns = component::period_stamp_ns(k, period_s_);
    c.measured = true;
    bool any = false;
    // The reports first, then the one clock, then the telemetry: the control loop's inputs are
    // out before the ground truth of any robot.
    for (std::size_t i = 0; i < units_.size(); ++i) {
      Unit& u = *units_[i];
      if (!u.ended && u.idle_from && *u.idle_from <= k) u.ended = true;
      u.report.reset();
      if (u.ended) continue;
      any = true;
      const robot::RobotCore::Report r = u.core.begin_period();
      if (r.delivered_at_s) {
        bus::EncoderSample e = component::to_message(r.sample, u.name);
        e.seq = k;
        e.stamp_ns = c.sim_time_ns;
        u.sensed_at = steady_clock::now();
        ctx_.write(encoders_, e);
      } else {
        c.measured = false;
        c.unmeasured.push_back(static_cast<std::uint16_t>(i));
      }
      u.answered = false;
      u.report = r;
    }
    if (!any) return false;
    ctx_.write(clock_, c);
    for (auto& up : units_) {
      Unit& u = *up;
      if (!u.report) continue;
      const robot::Emulator* emu = u.core.driver().emulator();
      ctx_.write(truth_, component::to_ground_truth(u.name, k, c.sim_time_ns, emu->true_pose(),
                                                    emu->true_twist()));
      if ((k - u.core.first_period()) % status_every_ == 0) publish_status(u);
    }
    return true;
  }

  /// Hands the commands that came to their robots; counts the answers to period k.
  std::size_t take_commands(std::uint32_t k) {
    std::size_t answered = 0;
    bus::WheelCommand cmd;
    commands_.drain();
    for (auto& up : units_) {
      Unit& u = *up;
      const std::size_t i = static_cast<std::size_t>(&up - units_.data());
      while (commands_.take(i, cmd)) {
        if (!u.report) continue;  // ended
        u.core.receive_command(cmd.seq, component::wheels_of(cmd), *u.report->delivered_at_s);
        if (cmd.seq == k && !u.answered) {
          u.answered = true;
          ++answered;
          latency_us_.add(to_us(steady_clock::now() - u.sensed_at));
        }
      }
    }
    return answered;
  }

  std::size_t expected_answers() const {
    std::size_t n = 0;
    for (const auto& u : units_) n += u->report && u->report->delivered_at_s ? 1 : 0;
    return n;
  }

  void end_period() {
    for (auto& u : units_) {
      if (!u->report) continue;
      if (u->report->delivered_at_s && !u->answered) ++u->unanswered;
      u->core.end_period();
    }
  }

  bool wait_for_readers() {
    return robot_app::wait_for_readers(ctx_, options_, clock_, encoders_, wheel_cmd_);
  }

  int lockstep() {
    if (!wait_for_readers()) return component::stop_requested() ? 0 : 1;
    ctx_.log->info("lockstep: {} robots; clock readers {}, encoder readers {}: starting",
                   units_.size(), clock_.matched(), encoders_.matched());
    for (std::uint32_t k = 0; !component::stop_requested(); ++k) {
      if (options_.max_periods != 0 && k >= options_.max_periods) break;
      take_inputs();
      if (!begin_period(k)) break;
      ++periods_;
      // Wait for wheel_cmd{k} of every robot whose report of k arrived.
      const std::size_t expected = expected_answers();
      std::size_t got = 0;
      const auto start = steady_clock::now();
      while (got < expected) {
        got += take_commands(k);
        if (got >= expected) break;
        take_inputs();
        if (component::stop_requested()) return 0;
        if (std::all_of(units_.begin(), units_.end(), [&](const auto& u) {
              return !u->report || !u->report->delivered_at_s || u->answered ||
                     (u->idle_from && *u->idle_from <= k);
            })) {
          break;  // the rest ended at this period
        }
        if (options_.command_timeout_s > 0.0 &&
            steady_clock::now() - start >
                std::chrono::duration<double>(options_.command_timeout_s)) {
          ctx_.log->error("{} of {} wheel_cmd{{{}}} in {} s: stopping", got, expected, k,
                          options_.command_timeout_s);
          return 1;
        }
        wheel_cmd_.wait(kPoll);
      }
      end_period();
    }
    return 0;
  }

  int realtime() {
    using namespace std::chrono;
    const auto period = duration_cast<steady_clock::duration>(duration<double>(period_s_));
    if (options_.wait_readers) {
      if (!wait_for_readers()) return component::stop_requested() ? 0 : 1;
      ctx_.log->info("real time: {} robots; clock readers {}, encoder readers {}: starting",
                     units_.size(), clock_.matched(), encoders_.matched());
    }
    auto next = steady_clock::now();
    for (std::uint32_t k = 0; !component::stop_requested(); ++k) {
      if (options_.max_periods != 0 && k >= options_.max_periods) break;
      take_inputs();
      if (!begin_period(k)) break;
      ++periods_;
      // The commands that come within half a period go to their robots (the guard judges each);
      // the wait ends as soon as every robot's answer to this period is in.
      const std::size_t expected = expected_answers();
      std::size_t got = 0;
      const auto answer_by = next + period / 2;
      for (;;) {
        got += take_commands(k);
        const auto now = steady_clock::now();
        if (got >= expected || now >= answer_by || component::stop_requested()) break;
        wheel_cmd_.wait(answer_by - now);
      }
      if (got < expected) ++late_periods_;
      unanswered_ += expected - std::min(got, expected);
      end_period();
      next += period;
      if (steady_clock::now() > next) {
        ++overruns_;
        next = steady_clock::now();
      }
      std::this_thread::sleep_until(next);
      wakeup_us_.add(to_us(steady_clock::now() - next));
    }
    ctx_.log->info(
        "real time: {} periods, {} overruns, {} answers missed their half period ({} periods "
        "with one missing)",
        periods_, overruns_, unanswered_, late_periods_);
    return 0;
  }

  void write_report(int rc, const robot::GuardCounters& c) {
    nlohmann::json j;
    j["fleet"] = ctx_.options.fleet->name;
    j["robots"] = units_.size();
    j["mode"] = component::to_string(ctx_.options.mode);
    j["exit_code"] = rc;
    j["periods"] = periods_;
    j["commands"] = {{"accepted", c.accepted},
                     {"non_finite", c.non_finite},
                     {"out_of_range", c.out_of_range},
                     {"out_of_sequence", c.out_of_sequence},
                     {"stale", c.stale},
                     {"watchdog_stops", c.watchdog_stops},
                     {"estopped", c.estopped},
                     {"foreign", commands_.foreign()}};
    nlohmann::json robots = nlohmann::json::array();
    for (const auto& u : units_) {
      const Pose2& p = u->core.driver().emulator()->true_pose();
      robots.push_back({{"name", u->name},
                        {"periods", u->core.period()},
                        {"unanswered", u->unanswered},
                        {"accepted", u->core.counters().accepted},
                        {"watchdog_stops", u->core.counters().watchdog_stops},
                        {"true_pose", {{"x", p.x}, {"y", p.y}, {"theta", p.theta}}}});
    }
    j["per_robot"] = robots;
    if (ctx_.options.mode == component::Mode::kRealtime) {
      j["period_s"] = period_s_;
      j["overruns"] = overruns_;
      j["unanswered"] = unanswered_;
      j["late_periods"] = late_periods_;
      j["sense_to_actuate_us"] = summary_us(latency_us_);
      j["wakeup_jitter_us"] = summary_us(wakeup_us_);
    }
    if (const std::string error = component::replace_file(options_.report_file, j.dump(2) + "\n");
        !error.empty()) {
      ctx_.log->error("--report {}", error);
    }
  }

  Context& ctx_;
  RobotOptions options_;
  component::RobotIndex index_;
  bus::Writer<bus::Clock> clock_;
  bus::Writer<bus::EncoderSample> encoders_;
  bus::Writer<bus::GroundTruth> truth_;
  bus::Reader<bus::WheelCommand> wheel_cmd_;
  bus::Reader<bus::Task> task_;
  bus::Writer<bus::RobotStatus> status_;
  bus::Reader<bus::EmergencyStop> estop_;
  component::KeyedInbox<bus::WheelCommand> commands_;
  std::vector<std::unique_ptr<Unit>> units_;
  double period_s_ = 0.05;
  std::uint32_t status_every_ = 20;
  std::uint64_t periods_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t unanswered_ = 0;    ///< answers not in within half their period, all robots
  std::uint64_t late_periods_ = 0;  ///< periods with at least one of those
  util::Histogram latency_us_;      ///< encoders{k} written → wheel_cmd{k} taken, every robot
  util::Histogram wakeup_us_;
};

/// --resume: the odometry's newest pose (transient local), waiting for it: the next period is
/// the one after it, and an emulated robot goes on from there (a real one is where it is).
bus::Pose newest_pose(Context& ctx, const RobotOptions& o) {
  bus::Reader<bus::Pose> pose(*ctx.participant, ctx.topic(bus::topics::kPose), bus::qos::kState);
  const auto deadline = steady_clock::now() + std::chrono::duration_cast<steady_clock::duration>(
                                                  std::chrono::duration<double>(o.match_timeout_s));
  bus::Pose m;
  std::optional<bus::Pose> newest;
  while (!component::stop_requested() && steady_clock::now() < deadline) {
    while (pose.take(m)) {
      if (!newest || m.seq > newest->seq) newest = m;
    }
    if (newest) break;
    pose.wait(kPoll);
  }
  if (!newest) {
    throw std::runtime_error("--resume: no " + ctx.topic(bus::topics::kPose) + " in " +
                             std::to_string(o.match_timeout_s) + " s (is the odometry running?)");
  }
  ctx.log->info("resuming after pose {{{}}}: first period {}", newest->seq, newest->seq + 1);
  return *newest;
}

}  // namespace

std::string check_driver(const std::string& driver) {
  if (driver == "emulator" || driver == "serial") return {};
  return "'" + driver + "': unknown; expected emulator or serial";
}

int run(Context& ctx, RobotOptions options) {
  if (const std::string why = check_driver(options.driver); !why.empty()) {
    throw std::invalid_argument("--driver " + why);
  }
  if (ctx.options.fleet) {
    // What a fleet's robot process does not do (docs/FLEET.md).
    if (options.driver != "emulator") {
      throw std::invalid_argument("--driver " + options.driver +
                                  " with --fleet: a fleet's robots are emulated; a real robot "
                                  "runs alone (--robot)");
    }
    if (options.resume || ctx.options.restart != 0) {
      throw std::invalid_argument(
          "--fleet: a fleet's robot process does not resume (--resume, a restart): start the "
          "fleet again");
    }
    if (options.max_served_periods != 0 || options.report_every_s > 0.0) {
      throw std::invalid_argument(
          "--fleet: --max-served-periods and --report-every-s are for a robot alone; a fleet "
          "stops after --max-periods and writes --report at its end");
    }
    FleetRobots fleet(ctx, options);
    return fleet.run();
  }
  if (options.driver == "serial" && options.device.empty()) {
    throw std::invalid_argument("--driver serial: needs --device PATH (e.g. /dev/ttyUSB0)");
  }
  if (options.driver != "serial" && !options.device.empty()) {
    throw std::invalid_argument("--device " + options.device + ": only with --driver serial");
  }
  if (ctx.options.restart != 0 && !options.resume) {
    // Started again by the launcher: go on with the system's period numbering
    // (docs/RELIABILITY.md).
    if (ctx.options.mode != component::Mode::kRealtime) {
      throw std::invalid_argument(
          "restart in lockstep: the run's periods cannot go on without the robot that counted "
          "them (restart the whole run)");
    }
    ctx.log->info("restart {}: resuming after the odometry's newest pose (--resume)",
                  ctx.options.restart);
    options.resume = true;
  }
  if (options.resume && ctx.options.mode != component::Mode::kRealtime) {
    throw std::invalid_argument("--resume: only in --mode realtime (lockstep starts at period 0)");
  }
  std::uint32_t first = 0;
  if (options.resume) {
    try {
      const bus::Pose p = newest_pose(ctx, options);
      first = p.seq + 1;
      if (options.driver == "emulator") {
        options.initial_pose = component::pose_of(p);
        ctx.log->info(
            "the emulated robot goes on from the odometry's estimate {:.17g} {:.17g} "
            "{:.17g}",
            p.x, p.y, p.theta);
      }
    } catch (const std::runtime_error& e) {
      ctx.log->error("{}", e.what());
      return 1;
    }
  }
  RobotApp app(ctx, options, first);
  return app.run();
}

}  // namespace wmr::robot_app
