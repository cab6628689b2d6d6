#pragma once
/// @file The server side of one plan step, as the controller process and the in-process runner both
/// run it: start the step's law, step it once per period on the latest estimate, and decide when
/// the step ends (its end condition, evaluated on the estimate after every period).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "wmr/control/controller.hpp"
#include "wmr/task/plan.hpp"
#include "wmr/trajectory/trajectory.hpp"

namespace wmr::task {

/// What the server knows in period k.
struct PeriodInput {
  std::uint64_t period = 0;  ///< global period index k (t = k·T_s)
  bool measured = true;      ///< a new estimate arrived this period (else: no step, no command)
  Pose2 pose;                ///< estimate (used when measured)
  Twist2 velocity;           ///< estimated (v, ω)
  /// Tracking: the planner's reference for this period; none: computed from the step's trajectory.
  std::optional<ReferenceSample> reference;
};

struct PeriodOutput {
  bool stepped = false;              ///< the law ran and a command is to be sent
  control::ControllerOutput output;  ///< valid when stepped
  ReferenceSample reference;         ///< what the law was given (or would have been)
  double task_t = 0.0;               ///< s since the step started
  bool ended = false;                ///< the step ended with this period
  std::string ended_by;              ///< "time", "timeout", "distance", "terminal_bounds"
  bool ok = true;                    ///< false when it ended by a failing timeout
};

/// The time since the law's previous step, for LawInput::elapsed_s: the periods passed since
/// `previous` times period_s, e.g. 2 T_s after one lost report (1 · T_s is T_s exactly: a run
/// without losses gives the same numbers as a law stepped with dt alone); a period not after the
/// previous one (a repeated estimate) counts as one. None at a task's first step (no previous).
/// The in-process runner and the controller process both get it through StepExecutor::period().
std::optional<double> elapsed_since(std::optional<std::uint64_t> previous, std::uint64_t period,
                                    double period_s) noexcept;

class StepExecutor {
 public:
  /// @throws std::invalid_argument if `path` is invalid or period_s <= 0.
  StepExecutor(const control::CommandPathConfig& path, double period_s);

  /// Starts `step` at period `start_period` from the latest estimate.
  /// @throws std::invalid_argument when the trajectory does not build or the law refuses the start.
  void start(const PlanStep& step, std::uint64_t start_period, const Pose2& pose,
             const Twist2& velocity);

  /// Resumes `step`, started at `start_period`, at period `now` ≥ start_period (a controller
  /// started again, docs/RELIABILITY.md): the step keeps its time and its end (both count from
  /// `start_period`); the law starts afresh from the latest estimate with the reference of `now`.
  /// @throws std::invalid_argument as start() does, or when `now` < start_period.
  void resume(const PlanStep& step, std::uint64_t start_period, std::uint64_t now,
              const Pose2& pose, const Twist2& velocity);

  /// No step: later periods command zero (a wait step does the same while it lasts).
  void stop();

  /// One period. Does not throw.
  PeriodOutput period(const PeriodInput& in) noexcept;

  /// The reference of the active step at period k: the trajectory's (track) or the goal (posture).
  [[nodiscard]] ReferenceSample reference_at(std::uint64_t period) const;

  [[nodiscard]] bool active() const { return step_.has_value(); }
  [[nodiscard]] const PlanStep* step() const { return step_ ? &*step_ : nullptr; }
  [[nodiscard]] std::uint64_t start_period() const { return start_; }
  [[nodiscard]] long periods() const { return n_max_; }
  [[nodiscard]] const control::Controller& controller() const { return controller_; }

 private:
  void begin(const PlanStep& step, std::uint64_t start_period, std::uint64_t now, const Pose2& pose,
             const Twist2& velocity);

  control::Controller controller_;
  double period_s_;
  std::optional<PlanStep> step_;
  std::shared_ptr<const trajectory::Trajectory> trajectory_;
  std::uint64_t start_ = 0;
  long n_max_ = 0;
  std::optional<std::uint64_t> last_stepped_;  ///< period of the law's previous step in this step
  Pose2 last_pose_;
  control::ControllerOutput last_output_;
};

}  // namespace wmr::task
