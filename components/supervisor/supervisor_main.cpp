// wmr-supervisor: runs a task file (docs/TASKS.md) over the bus (docs/COMPONENTS.md).
//
//   wmr-supervisor TASK_FILE [--task-id N] [--linger-s 0.3]
//                  [--wall-timeout-s 0] [common options]
//
// With --expect (or $WMR_EXPECT, which the launcher sets), it first waits until every other
// component's participant ("component@host") is discovered, at most --discovery-timeout-s.
// In: <robot>/task_status (QoS command). Out: <robot>/task (QoS command, transient local), and
// each step's end again on <robot>/task_status with source "supervisor" (a recorder gets it even
// when the controller exits at once). In: <robot>/emergency_stop (QoS state, latched): while it
// is engaged the running step fails with "emergency stop by <source>: <reason>" (published as
// a FAILED task_status of the supervisor), the robot is sent an idle task in force once it
// acknowledged the stop (robot_status, at most 2 s), and the supervisor exits 1; a task does not
// start while one is held.
// The task file is loaded and validated before the participant exists; a malformed file exits
// with 2 and "file:line: reason". Then it sends the steps (supervisor.hpp), logs one line per
// step start and end, sends an idle task at the end, and exits 0 if every step succeeded, 1
// otherwise (also when interrupted, or when --wall-timeout-s passed). Started again by the
// launcher ($WMR_RESTART), it stops the robot (an idle task) and exits 1: where the sequence was
// died with the previous supervisor (docs/RELIABILITY.md).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <thread>

#include "supervisor.hpp"
#include "wmr/bus/bus.hpp"
#include "wmr/component/component.hpp"
#include "wmr/component/convert.hpp"
#include "wmr/component/estop.hpp"
#include "wmr/component/fleet.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/config/task_file.hpp"
#include "wmr/util/format.hpp"

namespace {

/// How long an emergency stop waits for the robot's acknowledgement before the idle task.
constexpr auto kEstopAckTimeout = std::chrono::seconds(2);

namespace bus = wmr::bus;
using SteadyClock = std::chrono::steady_clock;

struct Options {
  std::string task_file;
  std::optional<wmr::task::Plan> plan;
  std::uint32_t task_id = 0;
  double linger_s = 0.3;
  double wall_timeout_s = 0.0;
  std::vector<std::string> expect;  ///< --expect / $WMR_EXPECT: participants "component@host"
  double discovery_timeout_s = 30.0;
};

std::string kind_of(const wmr::task::PlanStep& s) {
  switch (s.kind) {
    case wmr::task::StepKind::kTrack:
      return "track " + s.trajectory.path + " with " + s.task.law;
    case wmr::task::StepKind::kPosture:
      return "posture with " + s.task.law;
    case wmr::task::StepKind::kWait:
      return "wait";
  }
  return "?";
}

std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// Waits until every expected component's participant has been discovered (a multi-host
/// deployment starts its hosts' parts independently). False: time-out or interrupted (logged).
bool wait_for_components(const wmr::component::Context& ctx, const Options& o) {
  const auto start = SteadyClock::now();
  std::vector<std::string> expected;
  for (const auto& e : o.expect) {
    if (e != ctx.options.participant_name) expected.push_back(e);
  }
  ctx.log->info("waiting for {} components: {}", expected.size(),
                wmr::supervisor::describe_components(expected));
  for (;;) {
    const auto missing =
        wmr::supervisor::missing_components(expected, ctx.participant->remote_participants());
    const double waited = std::chrono::duration<double>(SteadyClock::now() - start).count();
    if (missing.empty()) {
      ctx.log->info("all {} components discovered after {} s", expected.size(), fixed(waited, 3));
      return true;
    }
    if (waited > o.discovery_timeout_s || wmr::component::stop_requested()) {
      ctx.log->error(
          "{} after {} s: {} of {} components not discovered: {} (is each host's part running, "
          "and can its host reach the others' addresses?)",
          wmr::component::stop_requested() ? "interrupted" : "discovery timed out",
          fixed(waited, 1), missing.size(), expected.size(),
          wmr::supervisor::describe_components(missing));
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

/// The task id of every message: --task-id, else one from the clock (odd, never 0).
void ensure_task_id(Options& o) {
  if (o.task_id != 0) return;
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  o.task_id = static_cast<std::uint32_t>(
                  std::chrono::duration_cast<std::chrono::milliseconds>(now).count()) |
              1u;
}

/// What the supervisor writes and reads, a robot's or a fleet's.
struct Endpoints {
  explicit Endpoints(wmr::component::Context& ctx)
      : tasks(*ctx.participant, ctx.topic(bus::topics::kTask), bus::qos::kCommand),
        status_writer(*ctx.participant, ctx.topic(bus::topics::kTaskStatus), bus::qos::kCommand),
        statuses(*ctx.participant, ctx.topic(bus::topics::kTaskStatus), bus::qos::kCommand),
        estops(*ctx.participant, ctx.topic(bus::topics::kEmergencyStop),
               ctx.qos(bus::topics::kEmergencyStop)) {
    statuses.on_event(wmr::component::writer_watch(
        ctx, statuses.topic(), "a step cannot end until the controller is back"));
  }
  bus::Writer<bus::Task> tasks;
  bus::Writer<bus::TaskStatus> status_writer;
  bus::Reader<bus::TaskStatus> statuses;
  bus::Reader<bus::EmergencyStop> estops;
};

/// After wait_for_components: a participant discovered is not yet an endpoint matched, and a
/// reader that the task writer has not matched misses every task if the run is short (the
/// recorder of a step refused at once had none). Waits, at most 2 s, until the task writer has
/// matched a reader in each expected participant that may read tasks (all but the odometry's).
void wait_for_task_readers(const wmr::component::Context& ctx, const Options& o,
                           const bus::Writer<bus::Task>& tasks) {
  std::int32_t want = 0;
  for (const auto& e : o.expect) {
    if (e == ctx.options.participant_name) continue;
    if (e.substr(0, e.find('@')) != "odometry") ++want;
  }
  const auto until = SteadyClock::now() + std::chrono::seconds(2);
  while (tasks.matched() < want && SteadyClock::now() < until &&
         !wmr::component::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (tasks.matched() < want) {
    ctx.log->warn("{}: {} of {} readers matched after 2 s: starting anyway", tasks.topic(),
                  tasks.matched(), want);
  }
}

int supervise(wmr::component::Context& ctx, Options& o) {
  const wmr::task::Plan& plan = *o.plan;
  const double ts = ctx.run_config.period_s;
  ensure_task_id(o);
  wmr::supervisor::Sequencer seq(plan, ctx.options.robot, o.task_id);
  Endpoints e(ctx);
  auto& [tasks, status_writer, statuses, estops] = e;
  bus::Reader<bus::RobotStatus> robot_status(*ctx.participant, ctx.topic(bus::topics::kRobotStatus),
                                             ctx.qos(bus::topics::kRobotStatus));
  wmr::component::EstopLatch estop;
  auto estop_engaged = [&] {
    bus::EmergencyStop m;
    while (estops.take(m)) estop.update(m);
    return estop.engaged();
  };
  const auto n = plan.steps.size();
  auto step_name = [&](std::uint32_t i) {
    const auto& s = plan.steps[i];
    return "step " + std::to_string(i + 1) + "/" + std::to_string(n) +
           (s.label.empty() ? std::string() : " '" + s.label + "'");
  };
  auto send = [&](const bus::Task& t) {
    const auto r = tasks.write(t);
    if (r != bus::WriteResult::kOk) {
      throw std::runtime_error("cannot send the task: " + std::string(bus::to_string(r)));
    }
    if (t.kind != bus::TaskKind::kIdle) {
      ctx.log->info("{} ({}) starts at period {} (t = {} s)", step_name(t.step),
                    kind_of(plan.steps[t.step]), t.start_period,
                    fixed(static_cast<double>(t.start_period) * ts));
    }
  };

  // Stops the robot now: an idle task in force from period 0.
  auto stop_now = [&] {
    wmr::component::TaskHeader h;
    h.robot = ctx.options.robot;
    h.task_id = o.task_id;
    h.step = seq.steps_total();
    h.steps_total = seq.steps_total();
    h.start_period = 0;
    (void)tasks.write(wmr::component::idle_task(h));
  };
  if (ctx.options.restart != 0) {
    // Started again by the launcher (docs/RELIABILITY.md): where the sequence was died with the
    // last supervisor. It does not guess: the robot is stopped now and the run ends, failed;
    // run the task again to go on.
    (void)tasks.wait_for_match(1, std::chrono::seconds(5));  // the controller, at least
    stop_now();
    ctx.log->error(
        "restart {}: the sequence of task '{}' was interrupted with the previous "
        "supervisor: the robot is stopped (idle task); run the task again to go on",
        ctx.options.restart, plan.name);
    (void)tasks.wait_for_acks(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(o.linger_s)));
    return 1;
  }
  if (!o.expect.empty()) {
    if (!wait_for_components(ctx, o)) return 1;
    wait_for_task_readers(ctx, o, tasks);
  }
  ctx.log->info("task '{}' from {}: {} steps, task id {}", plan.name, o.task_file, n, o.task_id);
  const auto wall_start = SteadyClock::now();
  std::vector<std::uint32_t> starts{0};
  bool timed_out = false;
  bool estopped = estop_engaged();
  if (!estopped) send(seq.first());
  while (!seq.done() && !wmr::component::stop_requested() && !estopped) {
    if (estop_engaged()) {
      estopped = true;
      break;
    }
    if (o.wall_timeout_s > 0.0 &&
        SteadyClock::now() - wall_start > std::chrono::duration<double>(o.wall_timeout_s)) {
      timed_out = true;
      break;
    }
    statuses.wait(std::chrono::milliseconds(100));
    bus::TaskStatus s;
    while (!seq.done() && statuses.take(s)) {
      if (s.task_id != o.task_id || s.source == "supervisor") continue;
      const auto report = wmr::supervisor::to_report(s);
      if (!report || report->step != seq.current()) continue;
      const std::uint32_t i = report->step;
      const auto next = seq.on_report(*report);
      // The outcome again under our own name: the controller may exit right after its status
      // (before a recorder got it); the supervisor stays --linger-s longer.
      bus::TaskStatus mine = s;
      mine.source = "supervisor";
      (void)status_writer.write(mine);
      const double t_start = static_cast<double>(starts.back()) * ts;
      const double t_end = report->refused ? t_start : static_cast<double>(report->period + 1) * ts;
      const std::string line = step_name(i) + (report->ok ? " succeeded" : " FAILED") + " (" +
                               report->ended_by + ") at t = " + fixed(t_end) + " s after " +
                               fixed(t_end - t_start) + " s";
      if (report->ok) {
        ctx.log->info("{}", line);
      } else {
        ctx.log->warn("{}{}", line, !seq.done() ? ": on_failure continue" : "");
      }
      if (next) {
        // The idle task ends the other processes; each waits for its last samples to be
        // acknowledged before its writers go (component::flush_writers).
        if (next->kind != bus::TaskKind::kIdle) starts.push_back(next->start_period);
        send(*next);
      }
    }
  }
  const double wall = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();
  if (estopped) {
    // The running step fails with the stop's source and reason, for every reader of task_status.
    bus::TaskStatus failed;
    failed.robot.assign_truncated(ctx.options.robot);
    failed.source = "supervisor";
    failed.task_id = o.task_id;
    failed.step = seq.current();
    failed.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
    failed.period = starts.back();  // the supervisor does not follow the clock: the step's start
    failed.state = bus::TaskState::kFailed;
    failed.message.assign_truncated(estop.status());
    (void)status_writer.write(failed);
    // The run ends (the idle task below ends the robot's process) once the robot said that it
    // obeys this very stop: its acknowledgement reaches whoever raised it before it goes.
    const std::uint32_t stop_seq = estop.newest()->seq;
    const auto ack_by = SteadyClock::now() + kEstopAckTimeout;
    bool acked = false;
    bus::RobotStatus rs;
    while (!acked && SteadyClock::now() < ack_by && !wmr::component::stop_requested()) {
      robot_status.wait(std::chrono::milliseconds(20));
      while (robot_status.take(rs)) acked = acked || (rs.estop_engaged && rs.estop_seq == stop_seq);
    }
    if (acked) {
      ctx.log->info("the robot acknowledged the emergency stop at period {}", rs.period);
    } else {
      ctx.log->warn("the robot did not acknowledge the emergency stop within {} s: stopping it",
                    std::chrono::duration<double>(kEstopAckTimeout).count());
    }
  }
  if (!seq.done()) {
    // Interrupted, out of time or stopped: stop the robot now.
    stop_now();
    ctx.log->error("task '{}' {} during {} after {} s", plan.name,
                   estopped    ? "FAILED: " + estop.status()
                   : timed_out ? std::string("timed out (--wall-timeout-s)")
                               : std::string("interrupted"),
                   step_name(seq.current()), fixed(wall, 3));
  }
  // Let the last task and status reach their readers before the writers go: until every reliable
  // reader acknowledged them, at most --linger-s.
  const auto linger = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(o.linger_s));
  wmr::component::flush_writers(ctx, linger, tasks, status_writer);
  if (!seq.done()) return 1;
  std::size_t succeeded = 0;
  for (const auto& r : seq.reports()) succeeded += r.ok ? 1 : 0;
  ctx.log->info("task '{}' {}: {}/{} steps succeeded, {} s simulated, {} s wall", plan.name,
                seq.ok() ? "succeeded" : "FAILED", succeeded, n,
                fixed(static_cast<double>(seq.reports().back().period + 1) * ts), fixed(wall, 3));
  return seq.ok() ? 0 : 1;
}

/// A fleet (docs/FLEET.md): every robot's task file at once, on the fleet's topics. A robot's
/// step reports go to its own sequence; an emergency stop of one robot fails its task alone (its
/// robot gets the idle task); the run ends when every sequence has. Exit 0 when every robot's
/// task succeeded.
int supervise_fleet(wmr::component::Context& ctx, Options& o) {
  const wmr::config::Fleet& fleet = *ctx.options.fleet;
  const double ts = ctx.run_config.period_s;
  ensure_task_id(o);
  std::vector<wmr::supervisor::Sequencer> seqs;
  for (const auto& r : fleet.robots) seqs.emplace_back(r.plan, r.name, o.task_id);
  const wmr::component::RobotIndex index(ctx.options.robots);
  Endpoints e(ctx);
  auto& [tasks, status_writer, statuses, estops] = e;
  std::vector<wmr::component::EstopLatch> latches(seqs.size());
  std::vector<bool> stopped(seqs.size(), false);  // ended by an emergency stop
  auto send = [&](const bus::Task& t) {
    if (const auto r = tasks.write(t); r != bus::WriteResult::kOk) {
      throw std::runtime_error("cannot send the task of robot '" + std::string(t.robot.view()) +
                               "': " + std::string(bus::to_string(r)));
    }
  };
  auto stop_robot = [&](std::size_t i) {
    wmr::component::TaskHeader h;
    h.robot = fleet.robots[i].name;
    h.task_id = o.task_id;
    h.step = seqs[i].steps_total();
    h.steps_total = seqs[i].steps_total();
    h.start_period = 0;
    (void)tasks.write(wmr::component::idle_task(h));
  };
  if (ctx.options.restart != 0) {
    (void)tasks.wait_for_match(1, std::chrono::seconds(5));
    for (std::size_t i = 0; i < seqs.size(); ++i) stop_robot(i);
    ctx.log->error("restart {}: the fleet's sequences were interrupted: every robot is stopped",
                   ctx.options.restart);
    (void)tasks.wait_for_acks(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(o.linger_s)));
    return 1;
  }
  if (!o.expect.empty()) {
    if (!wait_for_components(ctx, o)) return 1;
    wait_for_task_readers(ctx, o, tasks);
  }
  ctx.log->info("fleet '{}': {} robots, task id {}", fleet.name, seqs.size(), o.task_id);
  const auto wall_start = SteadyClock::now();
  for (const auto& q : seqs) send(q.first());
  std::size_t done = 0;
  bool timed_out = false;
  std::uint64_t foreign = 0;
  while (done < seqs.size() && !wmr::component::stop_requested()) {
    if (o.wall_timeout_s > 0.0 &&
        SteadyClock::now() - wall_start > std::chrono::duration<double>(o.wall_timeout_s)) {
      timed_out = true;
      break;
    }
    bus::EmergencyStop m;
    while (estops.take(m)) {
      const auto i = index.find(m.robot.view());
      if (!i || !latches[*i].update(m) || !latches[*i].engaged() || seqs[*i].done() ||
          stopped[*i]) {
        continue;
      }
      stopped[*i] = true;
      ++done;
      stop_robot(*i);
      ctx.log->error("{}: task '{}' FAILED: {}", fleet.robots[*i].name, fleet.robots[*i].plan.name,
                     latches[*i].status());
    }
    statuses.wait(std::chrono::milliseconds(100));
    bus::TaskStatus s;
    while (statuses.take(s)) {
      if (s.task_id != o.task_id || s.source == "supervisor") continue;
      const auto i = index.find(s.robot.view());
      if (!i) {
        ++foreign;
        continue;
      }
      wmr::supervisor::Sequencer& q = seqs[*i];
      if (q.done() || stopped[*i]) continue;
      const auto report = wmr::supervisor::to_report(s);
      if (!report || report->step != q.current()) continue;
      const auto next = q.on_report(*report);
      bus::TaskStatus mine = s;
      mine.source = "supervisor";
      (void)status_writer.write(mine);
      ctx.log->debug("{}: step {} {} ({}) at period {}", fleet.robots[*i].name, report->step + 1,
                     report->ok ? "succeeded" : "FAILED", report->ended_by, report->period);
      if (next) send(*next);
      if (q.done()) {
        ++done;
        ctx.log->log(q.ok() ? spdlog::level::info : spdlog::level::warn,
                     "{}: task '{}' {} at t = {} s ({} of {} robots done)", fleet.robots[*i].name,
                     fleet.robots[*i].plan.name, q.ok() ? "succeeded" : "FAILED",
                     fixed(static_cast<double>(q.reports().back().period + 1) * ts), done,
                     seqs.size());
      }
    }
  }
  const double wall = std::chrono::duration<double>(SteadyClock::now() - wall_start).count();
  std::size_t unfinished = 0;
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    if (seqs[i].done() || stopped[i]) continue;
    ++unfinished;
    stop_robot(i);
  }
  if (unfinished > 0) {
    ctx.log->error("fleet '{}': {} robots' tasks {} after {} s", fleet.name, unfinished,
                   timed_out ? "timed out (--wall-timeout-s)" : "interrupted", fixed(wall, 3));
  }
  if (foreign > 0) {
    ctx.log->warn("{} task status(es) of robots not in the fleet: ignored", foreign);
  }
  const auto linger = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(o.linger_s));
  wmr::component::flush_writers(ctx, linger, tasks, status_writer);
  std::size_t ok = 0;
  for (std::size_t i = 0; i < seqs.size(); ++i) ok += seqs[i].done() && seqs[i].ok() ? 1 : 0;
  ctx.log->info("fleet '{}': {}/{} robots' tasks succeeded, {} s wall", fleet.name, ok, seqs.size(),
                fixed(wall, 3));
  return ok == seqs.size() ? 0 : 1;
}

}  // namespace

int wmr::supervisor::main(int argc, char** argv) {
  Options o;
  return wmr::component::run_main(
      "supervisor", argc, argv,
      [&](CLI::App& app) {
        // The file is read while the command line is parsed: a bad file stops everything
        // before a participant exists.
        app.add_option_function<std::string>(
            "task_file",
            [&o](const std::string& f) {
              o.task_file = f;
              o.plan = wmr::config::load_task_file(f);
            },
            "task file (deploy/tasks/*.yaml); with --fleet, the fleet file's");
        app.add_option("--task-id", o.task_id, "task id of the messages (default: from the clock)")
            ->transform(wmr::config::cli::integer(0, 4294967295u));
        app.add_option("--linger-s", o.linger_s,
                       "after the last task, wait at most this long for every reader to "
                       "acknowledge it")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
        if (const char* env = std::getenv("WMR_EXPECT"); env != nullptr) {
          o.expect = wmr::component::split_list(env);
        }
        app.add_option("--expect", o.expect,
                       "COMPONENT@HOST: a participant to discover before the task starts "
                       "(repeatable; default $WMR_EXPECT, comma-separated, set by the launcher)")
            ->allow_extra_args(false);
        app.add_option("--discovery-timeout-s", o.discovery_timeout_s,
                       "give up (exit 1, naming the missing) when the expected components are "
                       "not all discovered after this long")
            ->capture_default_str()
            ->check(wmr::config::cli::number(0, 3600, "s"));
        app.add_option("--wall-timeout-s", o.wall_timeout_s,
                       "give up after this long (wall clock; 0: never)")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
      },
      [&](wmr::component::Context& ctx) {
        if (ctx.options.fleet) {
          if (o.plan) {
            throw std::invalid_argument("task file " + o.task_file +
                                        " with --fleet: the fleet file names each robot's task");
          }
          return supervise_fleet(ctx, o);
        }
        if (!o.plan) throw std::invalid_argument("a task file is required (or --fleet FILE)");
        return supervise(ctx, o);
      },
      {.fleet = true});
}
