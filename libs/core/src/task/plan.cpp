#include "wmr/task/plan.hpp"

#include <cmath>
#include <stdexcept>

#include "wmr/control/registry.hpp"
#include "wmr/util/format.hpp"

namespace wmr::task {

bool within_terminal_bounds(const Pose2& e) {
  return std::abs(e.x) < 0.002 && std::abs(e.y) < 0.002 && std::abs(e.theta) < 0.02;
}

void validate(const Plan& plan) {
  if (plan.steps.empty()) throw std::invalid_argument("plan '" + plan.name + "' has no steps");
  if (!is_finite(plan.initial_pose)) {
    throw std::invalid_argument("plan '" + plan.name + "': initial pose is not finite");
  }
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const PlanStep& s = plan.steps[i];
    const std::string where = "step " + std::to_string(i + 1) + " ('" + s.label + "'): ";
    try {
      if (!(std::isfinite(s.end.max_duration_s) && s.end.max_duration_s > 0.0)) {
        throw std::invalid_argument("duration " + format_number(s.end.max_duration_s) +
                                    " s: expected > 0 s");
      }
      if (s.end.max_duration_s > kMaxStepDurationS) {
        throw std::invalid_argument("duration " + format_number(s.end.max_duration_s) +
                                    " s: expected at most " + format_number(kMaxStepDurationS) +
                                    " s (one day)");
      }
      if (s.kind == StepKind::kWait) continue;
      const auto& law = control::find_law(s.task.law);
      const auto want =
          s.kind == StepKind::kTrack ? control::LawKind::kTracking : control::LawKind::kPosture;
      if (law.kind != want) {
        throw std::invalid_argument(
            "law '" + s.task.law + "' is a " + std::string(control::to_string(law.kind)) +
            " law; this step needs a " + std::string(control::to_string(want)) + " law");
      }
      (void)law.make(s.task.params);
      if (s.task.xi0 && !std::isfinite(*s.task.xi0)) {
        throw std::invalid_argument("xi0 is not finite");
      }
      if (s.kind == StepKind::kTrack) (void)trajectory::make_trajectory(s.trajectory);
      if (s.kind == StepKind::kPosture && !is_finite(s.goal)) {
        throw std::invalid_argument("goal is not finite");
      }
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("plan '" + plan.name + "', " + where + e.what());
    }
  }
}

}  // namespace wmr::task
