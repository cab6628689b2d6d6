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
#include "wmr/task/executor.hpp"

namespace wmr::controller_app {

namespace {

using component::Context;
using std::chrono::steady_clock;

constexpr auto kPoll = std::chrono::milliseconds(20);

/// Why a wait ended.
enum class Wait { kOk, kStop, kTimeout };

/// The server of one robot.
class RobotServer {
 public:
  RobotServer(Context& ctx, const ControllerOptions& o, std::string robot)
      : ctx_(ctx),
        options_(o),
        robot_(std::move(robot)),
        ts_(ctx.run_config.period_s),
        executor_(ctx.run_config.command_path, ts_),
        task_(*ctx.participant, topic(bus::topics::kTask), bus::qos::kCommand),
        clock_(*ctx.participant, topic(bus::topics::kClock), ctx.qos(bus::topics::kClock)),
        pose_(*ctx.participant, topic(bus::topics::kPose), ctx.qos(bus::topics::kPose)),
        reference_(*ctx.participant, topic(bus::topics::kReference),
                   ctx.qos(bus::topics::kReference)),
        wheel_cmd_(*ctx.participant, topic(bus::topics::kWheelCmd), ctx.link_qos()),
        control_state_(*ctx.participant, topic(bus::topics::kControlState),
                       ctx.qos(bus::topics::kControlState)),
        status_(*ctx.participant, topic(bus::topics::kTaskStatus), bus::qos::kCommand),
        last_pose_(o.initial_pose) {
    pose_.on_event(component::writer_watch(
        ctx, pose_.topic(), "no command is sent: the robot's watchdog stops the wheels"));
    reference_.on_event(component::writer_watch(
        ctx, reference_.topic(), "tracking goes on along the step's own trajectory"));
  }

  /// Runs until the end (idle task, clock writer gone), a signal or a time-out. Exit code.
  int run() {
    const int rc = ctx_.options.mode == component::Mode::kLockstep ? lockstep() : realtime();
    ctx_.log->info(
        "{}: {} periods stepped, {} steps, {} overruns, {} on the step's own reference; last pose "
        "{:.17g} {:.17g} {:.17g}",
        robot_, stepped_, steps_started_, overruns_, own_references_, last_pose_.x, last_pose_.y,
        last_pose_.theta);
    component::flush_writers(ctx_, component::kFlushTimeout, wheel_cmd_, control_state_, status_);
    return rc;
  }

 private:
  std::string topic(std::string_view suffix) const { return bus::topic_name(robot_, suffix); }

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

  int lockstep() {
    std::uint32_t k = 0;  // the next clock
    bus::Clock c;
    bool had_writer = false;
    while (!component::stop_requested()) {
      if (!clock_.take(c)) {
        const int writers = clock_.matched();
        if (writers > 0) had_writer = true;
        if (had_writer && writers == 0) {
          ctx_.log->info("{}: the clock writer left{}", robot_,
                         running_ ? " in the middle of a step" : "");
          return failed_ || running_ ? 1 : 0;
        }
        clock_.wait(kPoll);
        continue;
      }
      had_writer = true;         // its leaving ends the run
      if (c.step < k) continue;  // a repeat (transient local)
      if (c.step > k) {
        ctx_.log->error("{}: clock {} after {}: a period was skipped", robot_, c.step, k - 1);
        return 1;
      }
      const Wait w = period(c);
      if (w == Wait::kStop) return 0;
      if (w == Wait::kTimeout) return 1;
      if (done_) return failed_ ? 1 : 0;
      ++k;
    }
    return 0;
  }

  /// One clock of lockstep.
  Wait period(const bus::Clock& c) {
    const std::uint32_t k = c.step;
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
      if (!pose_k_ && c.measured) {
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
        if (c.measured) send_zero(k);
        return Wait::kOk;  // the next clock waits for the task of period k + 1
      }
    }

    task::PeriodInput in;
    in.period = k;
    in.measured = c.measured;
    if (c.measured) {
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

  int realtime() {
    bus::Task t;
    bus::ReferenceSample rm;
    std::optional<ReferenceSample> reference;
    bool had_writer = false;
    auto last_step = steady_clock::now();
    // Started again by the launcher (docs/RELIABILITY.md): the task history (transient local)
    // holds every step sent so far, and may come in over several drains; only the newest is in
    // force. Once the newest pose is in, for 1 s, a task that began already is resumed if it is
    // newer than the one in force (same time and end as it began, the law afresh from the pose)
    // and dropped if older; an idle task, or one that has not begun, goes the usual way.
    bool resume = ctx_.options.restart != 0;
    std::optional<steady_clock::time_point> resume_until;
    std::optional<std::pair<std::uint32_t, std::uint32_t>> resumed;  ///< (start_period, step)
    while (!component::stop_requested()) {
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
          return failed_ ? 1 : 0;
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
        had_writer = true;
        pose_k_ = pose_msg_.seq;
        last_pose_ = component::pose_of(pose_msg_);
        last_velocity_ = component::velocity_of(pose_msg_);
      }
      if (!fresh) {
        const int writers = pose_.matched();
        if (writers > 0) had_writer = true;
        if (had_writer && writers == 0) return 0;
        pose_.wait(std::chrono::milliseconds(5));
        continue;
      }
      // An overrun: more than 1.5 T_s since the previous pose (a missed or late cycle).
      const auto now = steady_clock::now();
      if (stepped_ > 0 && now - last_step > std::chrono::duration<double>(1.5 * ts_)) ++overruns_;
      last_step = now;
      if (!running_) {
        send_zero(*pose_k_);
        continue;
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
      ctx_.write(control_state_,
                 component::to_control_state(robot_, *pose_k_, stamp(*pose_k_), current_.task_id,
                                             current_.law.view(), out, overruns_));
      if (out.ended) {
        running_ = false;
        if (!out.ok) failed_ = true;
        publish_status(current_, *pose_k_,
                       out.ok ? bus::TaskState::kSucceeded : bus::TaskState::kFailed, out.ended_by);
      }
    }
    return 0;
  }

  Context& ctx_;
  ControllerOptions options_;
  std::string robot_;
  double ts_;
  task::StepExecutor executor_;
  bus::Reader<bus::Task> task_;
  bus::Reader<bus::Clock> clock_;
  bus::Reader<bus::Pose> pose_;
  bus::Reader<bus::ReferenceSample> reference_;
  bus::Writer<bus::WheelCommand> wheel_cmd_;
  bus::Writer<bus::ControlState> control_state_;
  bus::Writer<bus::TaskStatus> status_;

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
};

}  // namespace

int run(Context& ctx, const ControllerOptions& options) {
  std::vector<std::unique_ptr<RobotServer>> servers;
  for (const auto& robot : ctx.options.robots) {
    servers.push_back(std::make_unique<RobotServer>(ctx, options, robot));
  }
  ctx.log->info("serving {} robot(s)", servers.size());
  if (servers.size() == 1) return servers.front()->run();
  std::vector<int> codes(servers.size(), 0);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < servers.size(); ++i) {
    threads.emplace_back([&, i] { codes[i] = servers[i]->run(); });
  }
  for (auto& t : threads) t.join();
  int rc = 0;
  for (int c : codes) rc = std::max(rc, c);
  return rc;
}

}  // namespace wmr::controller_app
