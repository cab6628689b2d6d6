#include "controller_app.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "wmr/bus/bus.hpp"
#include "wmr/component/convert.hpp"
#include "wmr/component/fleet.hpp"
#include "wmr/task/executor.hpp"

namespace wmr::controller_app {

namespace {

using component::Context;
using std::chrono::steady_clock;

constexpr auto kPoll = std::chrono::milliseconds(20);

/// Why a wait ended.
enum class Wait { kOk, kStop, kTimeout };

/// The readers and writers of one topic prefix (a fleet's, or one robot's), shared by the servers
/// of its robots: each topic is read once and its samples sorted by robot.
struct Endpoints {
  Endpoints(Context& ctx, const std::string& prefix, const std::vector<std::string>& robots)
      : index(robots),
        task(*ctx.participant, bus::topic_name(prefix, bus::topics::kTask), bus::qos::kCommand),
        clock(*ctx.participant, bus::topic_name(prefix, bus::topics::kClock),
              ctx.qos(bus::topics::kClock)),
        pose(*ctx.participant, bus::topic_name(prefix, bus::topics::kPose),
             ctx.qos(bus::topics::kPose)),
        reference(*ctx.participant, bus::topic_name(prefix, bus::topics::kReference),
                  ctx.qos(bus::topics::kReference)),
        wheel_cmd(*ctx.participant, bus::topic_name(prefix, bus::topics::kWheelCmd),
                  ctx.link_qos()),
        control_state(*ctx.participant, bus::topic_name(prefix, bus::topics::kControlState),
                      ctx.qos(bus::topics::kControlState)),
        status(*ctx.participant, bus::topic_name(prefix, bus::topics::kTaskStatus),
               bus::qos::kCommand),
        tasks(task, index),
        poses(pose, index),
        references(reference, index) {
    pose.on_event(component::writer_watch(
        ctx, pose.topic(), "no command is sent: the robot's watchdog stops the wheels"));
    reference.on_event(component::writer_watch(ctx, reference.topic(),
                                               "tracking goes on along the step's own trajectory"));
  }
  component::RobotIndex index;
  bus::Reader<bus::Task> task;
  bus::Reader<bus::Clock> clock;
  bus::Reader<bus::Pose> pose;
  bus::Reader<bus::ReferenceSample> reference;
  bus::Writer<bus::WheelCommand> wheel_cmd;
  bus::Writer<bus::ControlState> control_state;
  bus::Writer<bus::TaskStatus> status;
  component::KeyedInbox<bus::Task> tasks;
  component::KeyedInbox<bus::Pose> poses;
  component::KeyedInbox<bus::ReferenceSample> references;
};

/// What one real-time pass over a robot did.
enum class Pass { kNoPose, kStepped, kDone };

/// The server of one robot.
class RobotServer {
 public:
  RobotServer(Context& ctx, const ControllerOptions& o, Endpoints& e, std::size_t i,
              std::string robot, const Pose2& initial_pose)
      : ctx_(ctx),
        options_(o),
        robot_(std::move(robot)),
        ts_(ctx.run_config.period_s),
        executor_(ctx.run_config.command_path, ts_),
        index_(i),
        task_(e.tasks, i),
        pose_(e.poses, i),
        reference_(e.references, i),
        wheel_cmd_(e.wheel_cmd),
        control_state_(e.control_state),
        status_(e.status),
        last_pose_(initial_pose),
        resume_(ctx.options.restart != 0) {}

  [[nodiscard]] const std::string& name() const { return robot_; }
  [[nodiscard]] bool done() const { return done_; }
  [[nodiscard]] bool failed() const { return failed_; }
  [[nodiscard]] bool running() const { return running_; }
  [[nodiscard]] int exit_code() const { return failed_ || (running_ && !done_) ? 1 : 0; }
  /// Real time: control_state goes to `out` instead of the bus, for the group to write once
  /// every robot's command of the pass is out (commands before telemetry).
  void defer_control_state(std::vector<bus::ControlState>* out) { deferred_ = out; }

  /// The summary line (info for a lone robot, debug in a fleet).
  void log_summary(bool info) const {
    const auto level = info ? spdlog::level::info : spdlog::level::debug;
    ctx_.log->log(level,
                  "{}: {} periods stepped, {} steps, {} overruns, {} on the step's own reference; "
                  "last pose {:.17g} {:.17g} {:.17g}",
                  robot_, stepped_, steps_started_, overruns_, own_references_, last_pose_.x,
                  last_pose_.y, last_pose_.theta);
  }

 private:
  bool timed_out(steady_clock::time_point start) const {
    return options_.input_timeout_s > 0.0 &&
           steady_clock::now() - start > std::chrono::duration<double>(options_.input_timeout_s);
  }

  void drain_tasks() {
    bus::Task t;
    while (task_.take(t)) tasks_.push_back(t);
  }

  /// Waits for the task with start_period = k (or an idle one with start_period ≤ k).
  Wait next_task(std::uint32_t k, bus::Task& out) {
    const auto start = steady_clock::now();
    for (;;) {
      drain_tasks();
      while (!tasks_.empty()) {
        bus::Task t = tasks_.front();
        tasks_.pop_front();
        if (t.kind == bus::TaskKind::kIdle && t.start_period <= k) {
          out = t;
          return Wait::kOk;
        }
        if (t.start_period == k) {
          out = t;
          return Wait::kOk;
        }
        if (t.start_period > k) {  // for later: keep it
          tasks_.push_front(t);
          break;
        }
        ctx_.log->warn("{}: task {} step {} starts at period {} < {}: dropped", robot_, t.task_id,
                       t.step, t.start_period, k);
      }
      if (component::stop_requested()) return Wait::kStop;
      if (timed_out(start)) {
        ctx_.log->error("{}: no task for period {} in {} s", robot_, k, options_.input_timeout_s);
        return Wait::kTimeout;
      }
      task_.wait(kPoll);
    }
  }

  Wait next_pose(std::uint32_t k) {
    const auto start = steady_clock::now();
    while (!(pose_k_ && *pose_k_ == k)) {
      while (pose_.take(pose_msg_)) {
        if (pose_msg_.seq == k) {
          pose_k_ = k;
          last_pose_ = component::pose_of(pose_msg_);
          last_velocity_ = component::velocity_of(pose_msg_);
          break;
        }
      }
      if (pose_k_ && *pose_k_ == k) break;
      if (component::stop_requested()) return Wait::kStop;
      if (timed_out(start)) {
        ctx_.log->error("{}: no pose{{{}}} in {} s", robot_, k, options_.input_timeout_s);
        return Wait::kTimeout;
      }
      pose_.wait(kPoll);
    }
    return Wait::kOk;
  }

  Wait next_reference(std::uint32_t k, const bus::Task& step, ReferenceSample& out) {
    const auto start = steady_clock::now();
    bus::ReferenceSample m;
    for (;;) {
      while (reference_.take(m)) {
        if (m.seq == k && m.task_id == step.task_id && m.step == step.step) {
          out = component::from_message(m);
          return Wait::kOk;
        }
      }
      if (component::stop_requested()) return Wait::kStop;
      if (timed_out(start)) {
        ctx_.log->error("{}: no reference{{{}}} of task {} step {} in {} s", robot_, k,
                        step.task_id, step.step, options_.input_timeout_s);
        return Wait::kTimeout;
      }
      reference_.wait(kPoll);
    }
  }

  void publish_status(const bus::Task& t, std::uint32_t k, bus::TaskState state,
                      std::string_view message) {
    bus::TaskStatus s;
    s.robot.assign_truncated(robot_);
    s.source = "controller";
    s.task_id = t.task_id;
    s.step = t.step;
    s.stamp_ns = stamp(k);
    s.period = k;
    s.state = state;
    s.progress = state == bus::TaskState::kRunning ? 0.0 : 1.0;
    s.message.assign_truncated(message);
    ctx_.write(status_, s);
  }

  std::int64_t stamp(std::uint32_t k) const { return component::period_stamp_ns(k, ts_); }

  void send_zero(std::uint32_t k) {
    ctx_.write(wheel_cmd_, component::to_wheel_command(robot_, k, stamp(k), {}));
  }

  /// One clock of lockstep.
 public:
  Wait period(const bus::Clock& c) {
    const std::uint32_t k = c.step;
    const bool measured = component::robot_measured(c, index_);
    if (!running_) {
      bus::Task t;
      const Wait w = next_task(k, t);
      if (w != Wait::kOk) return w;
      if (t.kind == bus::TaskKind::kIdle) {
        executor_.stop();
        done_ = true;
        ctx_.log->info("{}: idle task at period {}: done", robot_, k);
        return Wait::kOk;
      }
      // Step 0 starts on pose{0} (the odometry's baseline) when there is one.
      if (!pose_k_ && measured) {
        const Wait wp = next_pose(k);
        if (wp != Wait::kOk) return wp;
      }
      current_ = t;
      try {
        executor_.start(component::to_plan_step(t), k, last_pose_, last_velocity_);
        running_ = true;
        ++steps_started_;
        ctx_.log->info("{}: step {} '{}' ({} with {}) from period {}", robot_, t.step,
                       t.label.view(), bus::to_string(t.kind), t.law.view(), k);
      } catch (const std::invalid_argument& e) {
        ctx_.log->error("{}: step {} refused: {}", robot_, t.step, e.what());
        executor_.stop();
        publish_status(t, k, bus::TaskState::kFailed, e.what());
        failed_ = true;
        if (measured) send_zero(k);
        return Wait::kOk;  // the next clock waits for the task of period k + 1
      }
    }

    task::PeriodInput in;
    in.period = k;
    in.measured = measured;
    if (measured) {
      const Wait wp = next_pose(k);
      if (wp != Wait::kOk) return wp;
      if (current_.kind == bus::TaskKind::kTrack) {
        ReferenceSample r;
        const Wait wr = next_reference(k, current_, r);
        if (wr != Wait::kOk) return wr;
        in.reference = r;
      }
    }
    in.pose = last_pose_;
    in.velocity = last_velocity_;
    const task::PeriodOutput out = executor_.period(in);
    if (out.ended) {
      running_ = false;
      if (!out.ok) failed_ = true;
      publish_status(current_, k, out.ok ? bus::TaskState::kSucceeded : bus::TaskState::kFailed,
                     out.ended_by);
      ctx_.log->info("{}: step {} ended at period {} by {}", robot_, current_.step, k,
                     out.ended_by);
    }
    if (out.stepped) {
      ++stepped_;
      ctx_.write(wheel_cmd_,
                 component::to_wheel_command(robot_, k, stamp(k), out.output.command.wheels));
    }
    ctx_.write(control_state_, component::to_control_state(robot_, k, stamp(k), current_.task_id,
                                                           current_.law.view(), out, overruns_));
    return Wait::kOk;
  }

  /// One pass of real time: the tasks, references and poses that came; a command for the newest
  /// pose if there is one.
  Pass realtime_once() {
    bus::Task t;
    bus::ReferenceSample rm;
    std::optional<ReferenceSample>& reference = rt_reference_;
    bool& resume = resume_;
    std::optional<steady_clock::time_point>& resume_until = resume_until_;
    std::optional<std::pair<std::uint32_t, std::uint32_t>>& resumed = resumed_;
    {
      drain_tasks();
      if (resume && pose_k_ && !resume_until)
        resume_until = steady_clock::now() + std::chrono::seconds(1);
      if (resume && resume_until && steady_clock::now() >= *resume_until) resume = false;
      if (resume && resume_until) {
        const std::uint32_t k = *pose_k_ + 1;
        std::deque<bus::Task> keep;
        std::optional<bus::Task> newest;
        for (const bus::Task& task : tasks_) {
          if (task.kind == bus::TaskKind::kIdle || task.start_period > k) {
            keep.push_back(task);
          } else if (!newest || std::pair(task.start_period, task.step) >
                                    std::pair(newest->start_period, newest->step)) {
            newest = task;
          }
        }
        tasks_ = std::move(keep);
        if (newest && (!resumed || std::pair(newest->start_period, newest->step) > *resumed)) {
          resumed = std::pair(newest->start_period, newest->step);
          try {
            executor_.resume(component::to_plan_step(*newest), newest->start_period, k, last_pose_,
                             last_velocity_);
            current_ = *newest;
            running_ = true;
            reference_k_ = k;
            reference.reset();
            ++steps_started_;
            ctx_.log->warn(
                "{}: resumed task {} step {} (begun at period {}) at period {} from the "
                "newest pose",
                robot_, newest->task_id, newest->step, newest->start_period, k);
          } catch (const std::invalid_argument& e) {
            publish_status(*newest, k, bus::TaskState::kFailed, e.what());
            failed_ = true;
          }
        }
      }
      while (!tasks_.empty() && !(resume && !pose_k_)) {
        t = tasks_.front();
        tasks_.pop_front();
        if (t.kind == bus::TaskKind::kIdle) {
          executor_.stop();
          running_ = false;
          ctx_.log->info("{}: idle task: done", robot_);
          done_ = true;
          return Pass::kDone;
        }
        const std::uint32_t k = pose_k_.value_or(0) + 1;
        try {
          executor_.start(component::to_plan_step(t), k, last_pose_, last_velocity_);
          current_ = t;
          running_ = true;
          reference_k_ = k;   // a new step: stale only after watchdog_periods without one
          reference.reset();  // the previous step's is not this one's
          ++steps_started_;
        } catch (const std::invalid_argument& e) {
          publish_status(t, k, bus::TaskState::kFailed, e.what());
          failed_ = true;
        }
      }
      while (reference_.take(rm)) {
        if (rm.task_id == current_.task_id && rm.step == current_.step) {
          reference = component::from_message(rm);
          reference_k_ = rm.seq;
          if (own_reference_) {
            ctx_.log->info("{}: references from the planner again (period {})", robot_, rm.seq);
            own_reference_ = false;
          }
        }
      }
      bool fresh = false;
      while (pose_.take(pose_msg_)) {
        fresh = true;
        pose_k_ = pose_msg_.seq;
        last_pose_ = component::pose_of(pose_msg_);
        last_velocity_ = component::velocity_of(pose_msg_);
      }
      if (!fresh) return Pass::kNoPose;
      // An overrun: more than 1.5 T_s since the previous pose (a missed or late cycle).
      const auto now = steady_clock::now();
      if (stepped_ > 0 && now - last_step_ > std::chrono::duration<double>(1.5 * ts_)) ++overruns_;
      last_step_ = now;
      if (!running_) {
        send_zero(*pose_k_);
        return Pass::kStepped;
      }
      // Tracking: the planner's reference of this period. More than watchdog_periods old
      // (the planner died, or its samples stopped), the step's own trajectory gives it instead
      // (the same trajectory: docs/RELIABILITY.md), not a frozen reference to chase.
      if (current_.kind == bus::TaskKind::kTrack && reference_k_ &&
          *pose_k_ > *reference_k_ + static_cast<std::uint32_t>(ctx_.run_config.watchdog_periods)) {
        if (!own_reference_) {
          ctx_.log->warn(
              "{}: no reference from the planner since period {}: the step's own "
              "trajectory gives it until the planner is back",
              robot_, *reference_k_);
          own_reference_ = true;
        }
        reference.reset();
        ++own_references_;
      }
      task::PeriodInput in;
      in.period = std::max<std::uint64_t>(*pose_k_, executor_.start_period());
      in.pose = last_pose_;
      in.velocity = last_velocity_;
      if (current_.kind == bus::TaskKind::kTrack) in.reference = reference;
      const task::PeriodOutput out = executor_.period(in);
      ++stepped_;
      ctx_.write(wheel_cmd_, component::to_wheel_command(robot_, *pose_k_, stamp(*pose_k_),
                                                         out.output.command.wheels));
      const bus::ControlState state = component::to_control_state(
          robot_, *pose_k_, stamp(*pose_k_), current_.task_id, current_.law.view(), out, overruns_);
      if (deferred_ != nullptr) {
        deferred_->push_back(state);
      } else {
        ctx_.write(control_state_, state);
      }
      if (out.ended) {
        running_ = false;
        if (!out.ok) failed_ = true;
        publish_status(current_, *pose_k_,
                       out.ok ? bus::TaskState::kSucceeded : bus::TaskState::kFailed, out.ended_by);
      }
    }
    return Pass::kStepped;
  }

  Context& ctx_;
  ControllerOptions options_;
  std::string robot_;
  double ts_;
  task::StepExecutor executor_;
  std::size_t index_;  ///< in the fleet (0 alone)
  component::RobotSource<bus::Task> task_;
  component::RobotSource<bus::Pose> pose_;
  component::RobotSource<bus::ReferenceSample> reference_;
  bus::Writer<bus::WheelCommand>& wheel_cmd_;
  bus::Writer<bus::ControlState>& control_state_;
  bus::Writer<bus::TaskStatus>& status_;

  std::deque<bus::Task> tasks_;  ///< received, not yet started (by arrival)
  bus::Task current_;
  bool running_ = false;
  bool done_ = false;
  bool failed_ = false;
  bus::Pose pose_msg_;
  std::optional<std::uint32_t> pose_k_;  ///< seq of the last pose taken
  Pose2 last_pose_;
  Twist2 last_velocity_;
  std::uint64_t stepped_ = 0;
  std::uint64_t steps_started_ = 0;
  std::optional<std::uint32_t> reference_k_;  ///< seq of the newest reference of the current step
  bool own_reference_ = false;        ///< the planner's references are stale: the step's own
  std::uint64_t own_references_ = 0;  ///< periods tracked on the step's own trajectory
  std::uint32_t overruns_ = 0;
  // Real time.
  steady_clock::time_point last_step_ = steady_clock::now();
  std::optional<ReferenceSample> rt_reference_;  ///< the newest reference of the current step
  // Started again by the launcher (docs/RELIABILITY.md): the task history (transient local)
  // holds every step sent so far, and may come in over several drains; only the newest is in
  // force. Once the newest pose is in, for 1 s, a task that began already is resumed if it is
  // newer than the one in force (same time and end as it began, the law afresh from the pose)
  // and dropped if older; an idle task, or one that has not begun, goes the usual way.
  bool resume_ = false;
  std::vector<bus::ControlState>* deferred_ = nullptr;
  std::optional<steady_clock::time_point> resume_until_;
  std::optional<std::pair<std::uint32_t, std::uint32_t>> resumed_;  ///< (start_period, step)
};

/// The servers of one topic prefix (a fleet, or one robot), run by one thread.
class Group {
 public:
  Group(Context& ctx, const ControllerOptions& o, const std::string& prefix,
        const std::vector<std::string>& robots, const std::vector<Pose2>& starts)
      : ctx_(ctx), endpoints_(ctx, prefix, robots) {
    for (std::size_t i = 0; i < robots.size(); ++i) {
      servers_.push_back(
          std::make_unique<RobotServer>(ctx, o, endpoints_, i, robots[i], starts[i]));
    }
  }

  /// Runs until the end (every robot's idle task, the clock or pose writer gone), a signal or a
  /// time-out. Exit code: 1 when a robot's step failed or its run ended mid-step.
  int run() {
    const int rc = ctx_.options.mode == component::Mode::kLockstep ? lockstep() : realtime();
    for (const auto& s : servers_) s->log_summary(servers_.size() == 1);
    if (servers_.size() > 1) {
      std::size_t failed = 0;
      for (const auto& s : servers_) failed += s->failed() ? 1 : 0;
      ctx_.log->info("{} robots served, {} with a failed step", servers_.size(), failed);
    }
    report_foreign(endpoints_.tasks);
    report_foreign(endpoints_.poses);
    report_foreign(endpoints_.references);
    component::flush_writers(ctx_, component::kFlushTimeout, endpoints_.wheel_cmd,
                             endpoints_.control_state, endpoints_.status);
    return rc;
  }

 private:
  template <class T>
  void report_foreign(const component::KeyedInbox<T>& inbox) const {
    if (inbox.foreign() == 0) return;
    ctx_.log->warn("{}: {} sample(s) of robots not served here (the first: '{}'): ignored",
                   inbox.topic(), inbox.foreign(), inbox.first_foreign());
  }

  [[nodiscard]] int exit_code() const {
    int rc = 0;
    for (const auto& s : servers_) rc = std::max(rc, s->exit_code());
    return rc;
  }

  int lockstep() {
    std::uint32_t k = 0;  // the next clock
    bus::Clock c;
    bool had_writer = false;
    while (!component::stop_requested()) {
      if (!endpoints_.clock.take(c)) {
        const int writers = endpoints_.clock.matched();
        if (writers > 0) had_writer = true;
        if (had_writer && writers == 0) {
          bool mid_step = false;
          for (const auto& s : servers_) mid_step = mid_step || (s->running() && !s->done());
          ctx_.log->info("the clock writer left{}", mid_step ? " in the middle of a step" : "");
          return exit_code();
        }
        endpoints_.clock.wait(kPoll);
        continue;
      }
      had_writer = true;         // its leaving ends the run
      if (c.step < k) continue;  // a repeat (transient local)
      if (c.step > k) {
        ctx_.log->error("clock {} after {}: a period was skipped", c.step, k - 1);
        return 1;
      }
      // One clock for all: each robot's period in turn (each waits for its own inputs).
      bool all_done = true;
      for (const auto& s : servers_) {
        if (s->done()) continue;
        const Wait w = s->period(c);
        if (w == Wait::kStop) return 0;
        if (w == Wait::kTimeout) return 1;
        all_done = all_done && s->done();
      }
      if (all_done) return exit_code();
      ++k;
    }
    return 0;
  }

  int realtime() {
    // One pass takes what came for every robot at once: the readers are drained once a pass,
    // not once per robot.
    endpoints_.tasks.set_auto_drain(false);
    endpoints_.poses.set_auto_drain(false);
    endpoints_.references.set_auto_drain(false);
    // Every robot's command of a pass goes out before the pass's telemetry.
    std::vector<bus::ControlState> states;
    for (const auto& s : servers_) s->defer_control_state(&states);
    bool had_writer = false;
    while (!component::stop_requested()) {
      endpoints_.tasks.drain();
      endpoints_.references.drain();
      endpoints_.poses.drain();
      bool fresh = false;
      bool all_done = true;
      for (const auto& s : servers_) {
        if (s->done()) continue;
        fresh = s->realtime_once() == Pass::kStepped || fresh;
        all_done = all_done && s->done();
      }
      for (const auto& m : states) ctx_.write(endpoints_.control_state, m);
      states.clear();
      if (all_done) return exit_code();
      if (fresh) {
        had_writer = true;
        continue;
      }
      const int writers = endpoints_.pose.matched();
      if (writers > 0) had_writer = true;
      if (had_writer && writers == 0) return 0;
      endpoints_.poses.wait(std::chrono::milliseconds(5));
    }
    return 0;
  }

  Context& ctx_;
  Endpoints endpoints_;
  std::vector<std::unique_ptr<RobotServer>> servers_;
};

}  // namespace

int run(Context& ctx, const ControllerOptions& options) {
  std::vector<Pose2> starts;
  for (std::size_t i = 0; i < ctx.options.robots.size(); ++i) {
    starts.push_back(ctx.options.fleet ? ctx.options.fleet->robots[i].plan.initial_pose
                                       : options.initial_pose);
  }
  // A fleet: one group on the fleet's topics. Robots named by --robot: one group each, on its
  // own topics, each on its own thread.
  std::vector<std::unique_ptr<Group>> groups;
  if (ctx.options.fleet) {
    groups.push_back(
        std::make_unique<Group>(ctx, options, ctx.options.fleet->name, ctx.options.robots, starts));
  } else {
    for (std::size_t i = 0; i < ctx.options.robots.size(); ++i) {
      groups.push_back(std::make_unique<Group>(ctx, options, ctx.options.robots[i],
                                               std::vector{ctx.options.robots[i]},
                                               std::vector{starts[i]}));
    }
  }
  ctx.log->info("serving {} robot(s)", ctx.options.robots.size());
  if (groups.size() == 1) return groups.front()->run();
  std::vector<int> codes(groups.size(), 0);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    threads.emplace_back([&, i] { codes[i] = groups[i]->run(); });
  }
  for (auto& t : threads) t.join();
  int rc = 0;
  for (int c : codes) rc = std::max(rc, c);
  return rc;
}

}  // namespace wmr::controller_app
