#include "wmr/task/executor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wmr/util/format.hpp"

namespace wmr::task {

std::optional<double> elapsed_since(std::optional<std::uint64_t> previous, std::uint64_t period,
                                    double period_s) noexcept {
  if (!previous) return std::nullopt;
  const std::uint64_t periods = period > *previous ? period - *previous : 1;
  return static_cast<double>(periods) * period_s;
}

StepExecutor::StepExecutor(const control::CommandPathConfig& path, double period_s)
    : controller_(path), period_s_(period_s) {
  if (!(std::isfinite(period_s) && period_s > 0.0)) {
    throw std::invalid_argument("step executor: period must be > 0 s");
  }
}

void StepExecutor::start(const PlanStep& step, std::uint64_t start_period, const Pose2& pose,
                         const Twist2& velocity) {
  begin(step, start_period, start_period, pose, velocity);
}

void StepExecutor::resume(const PlanStep& step, std::uint64_t start_period, std::uint64_t now,
                          const Pose2& pose, const Twist2& velocity) {
  if (now < start_period) {
    throw std::invalid_argument("step '" + step.label + "': resumed at period " +
                                std::to_string(now) + ", before its start " +
                                std::to_string(start_period));
  }
  begin(step, start_period, now, pose, velocity);
}

void StepExecutor::begin(const PlanStep& step, std::uint64_t start_period, std::uint64_t now,
                         const Pose2& pose, const Twist2& velocity) {
  std::shared_ptr<const trajectory::Trajectory> trajectory;
  if (step.kind == StepKind::kTrack) trajectory = trajectory::make_trajectory(step.trajectory);
  // The duration may come off the wire (a task message): bounded before it becomes a count.
  const double d = step.end.max_duration_s;
  if (!(std::isfinite(d) && d > 0.0 && d <= kMaxStepDurationS)) {
    throw std::invalid_argument("step '" + step.label + "': duration " + format_number(d) +
                                " s: expected (0, " + format_number(kMaxStepDurationS) + "] s");
  }
  const long n_max = std::max(1L, std::lround(d / period_s_));
  if (step.kind == StepKind::kWait) {
    controller_.stop();
  } else {
    const double t0 = static_cast<double>(now - start_period) * period_s_;
    const ReferenceSample r0 = trajectory ? trajectory->sample(t0) : goal_reference(step.goal, t0);
    controller_.start_task(step.task, {pose, r0, std::nullopt}, velocity);  // may throw
  }
  step_ = step;
  trajectory_ = std::move(trajectory);
  start_ = start_period;
  n_max_ = n_max;
  last_stepped_.reset();
  last_pose_ = pose;
}

void StepExecutor::stop() {
  controller_.stop();
  step_.reset();
  trajectory_.reset();
}

ReferenceSample StepExecutor::reference_at(std::uint64_t period) const {
  const double task_t = static_cast<double>(period - start_) * period_s_;
  if (!step_) return goal_reference(last_pose_, task_t);
  switch (step_->kind) {
    case StepKind::kTrack:
      return trajectory_->sample(task_t);
    case StepKind::kPosture:
      return goal_reference(step_->goal, task_t);
    case StepKind::kWait:
      break;
  }
  return goal_reference(last_pose_, task_t);
}

PeriodOutput StepExecutor::period(const PeriodInput& in) noexcept {
  PeriodOutput out;
  const long n = static_cast<long>(in.period - start_);
  out.task_t = static_cast<double>(n) * period_s_;
  out.reference = (in.reference && step_ && step_->kind == StepKind::kTrack)
                      ? *in.reference
                      : reference_at(in.period);
  if (in.measured) {
    last_pose_ = in.pose;
    control::LawInput law_in;
    law_in.t = out.task_t;
    law_in.dt = period_s_;
    law_in.elapsed_s = elapsed_since(last_stepped_, in.period, period_s_);
    last_stepped_ = in.period;
    law_in.pose = in.pose;
    law_in.velocity = in.velocity;
    law_in.reference = out.reference;
    last_output_ = controller_.step(law_in);
    out.stepped = true;
  }
  out.output = last_output_;
  if (!step_) return out;

  if (step_->kind == StepKind::kPosture) {
    const Pose2 e = to_frame(step_->goal, last_pose_);
    if (step_->end.within_distance_m && std::hypot(e.x, e.y) < *step_->end.within_distance_m) {
      out.ended = true;
      out.ended_by = "distance";
    } else if (step_->end.terminal_bounds && within_terminal_bounds(e)) {
      out.ended = true;
      out.ended_by = "terminal_bounds";
    }
  }
  if (!out.ended && n + 1 >= n_max_) {
    out.ended = true;
    out.ended_by = step_->end.timeout_fails ? "timeout" : "time";
    out.ok = !step_->end.timeout_fails;
  }
  return out;
}

}  // namespace wmr::task
