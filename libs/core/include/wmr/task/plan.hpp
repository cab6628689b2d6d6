#pragma once
/// @file A task plan: the initial posture and an ordered list of steps — track a trajectory with
/// law L, stabilise to a posture with law L (and ξ(0)), or wait — each with its end condition and
/// what to do when it fails. Task files (deploy/tasks/*.yaml), the supervisor and the simulator's
/// scenarios all produce this.

#include <optional>
#include <string>
#include <vector>

#include "wmr/control/controller.hpp"
#include "wmr/kinematics/types.hpp"
#include "wmr/trajectory/spec.hpp"

namespace wmr::task {

enum class StepKind { kTrack, kPosture, kWait };

/// The longest a step may last: one day (the paper's longest experiment is 125 s). A longer one
/// is a typo (`timeout_s: 1e19`) and would overflow the period count; validate() refuses it.
inline constexpr double kMaxStepDurationS = 86400.0;

/// When a step ends, whichever comes first.
struct StepEnd {
  double max_duration_s = 60.0;             ///< always bounded: (0, kMaxStepDurationS]
  std::optional<double> within_distance_m;  ///< posture: position this close to the goal
  bool terminal_bounds = false;             ///< posture: the terminal bounds of Sec. 6.1 hold
  /// Reaching max_duration_s is a failure (a task file's `timeout_s`), not the planned end
  /// (the simulator's fixed-length experiments, a tracking step, a wait).
  bool timeout_fails = false;
};

enum class OnFailure { kAbort, kContinue };

struct PlanStep {
  std::string label;
  StepKind kind = StepKind::kPosture;
  control::TaskSpec task;                 ///< law, parameters, ξ(0) (not for kWait)
  trajectory::TrajectorySpec trajectory;  ///< kTrack
  Pose2 goal;                             ///< kPosture
  StepEnd end;
  OnFailure on_failure = OnFailure::kAbort;
};

struct Plan {
  std::string name;    ///< scenario or task-file name
  std::string law;     ///< the main law (for reports); steps carry their own
  Pose2 initial_pose;  ///< where the (emulated) robot starts
  std::vector<PlanStep> steps;
};

/// The terminal bounds of Sec. 6.1 on a posture error (goal frame): |x|, |y| < 0.2 cm, |θ| < 0.02
/// rad.
bool within_terminal_bounds(const Pose2& error);

/// Checks what can be checked without running: every step's law exists, is of the step's kind and
/// accepts its parameters; every trajectory builds; durations are in (0, kMaxStepDurationS].
/// @throws std::invalid_argument naming the step (1-based) and the problem.
void validate(const Plan& plan);

}  // namespace wmr::task
