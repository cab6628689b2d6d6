#pragma once
/// @file The supervisor's sequencing (docs/COMPONENTS.md), apart from the bus so that it can be
/// tested alone: which task to send next after the status of the running step.
///
/// Step 0 starts at period 0. When step i ends at period e: a success, or a failure of a step
/// with on_failure: continue, sends step i+1 with start_period e + 1; the last step, an aborting
/// failure, or a step whose law refused to start (as sim::run, which stops there whatever
/// on_failure says) sends an idle task with start_period e + 1 and ends the task.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wmr/bus/messages.hpp"
#include "wmr/task/plan.hpp"

namespace wmr::supervisor {

/// How one step ended, as reported by the controller.
struct StepReport {
  std::uint32_t step = 0;
  std::uint32_t period = 0;  ///< the period k of the end
  bool ok = false;
  std::string ended_by;  ///< "time", "timeout", "distance", "terminal_bounds" or "error: ..."
  bool refused = false;  ///< the law refused to start (no period of the step ran)
};

/// The end reasons the executor gives; any other message of a FAILED status is a refusal.
bool is_end_reason(std::string_view message);

/// A task_status as a report (nullopt for a state that is not an end).
std::optional<StepReport> to_report(const bus::TaskStatus& status);

class Sequencer {
 public:
  /// @throws std::invalid_argument if a step does not fit a task message (names > 32
  /// characters, too many parameters), so that nothing starts.
  Sequencer(const task::Plan& plan, std::string robot, std::uint32_t task_id);

  /// The first task: step 0, start_period 0.
  [[nodiscard]] bus::Task first() const;

  /// The report of the running step; returns the next task (a step or the final idle task).
  /// A report for another step than the running one is ignored (nullopt).
  std::optional<bus::Task> on_report(const StepReport& report);

  [[nodiscard]] bool done() const { return done_; }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::uint32_t current() const { return current_; }
  [[nodiscard]] const std::vector<StepReport>& reports() const { return reports_; }
  [[nodiscard]] std::uint32_t steps_total() const {
    return static_cast<std::uint32_t>(plan_.steps.size());
  }

 private:
  [[nodiscard]] bus::Task step_task(std::uint32_t step, std::uint32_t start_period) const;

  task::Plan plan_;
  std::string robot_;
  std::uint32_t task_id_;
  std::uint32_t current_ = 0;
  bool done_ = false;
  bool ok_ = true;
  std::vector<StepReport> reports_;
};

/// The expected components (participant names "component@host", a name once per participant)
/// that `seen` (the remote participants discovered) does not hold, in the order expected.
std::vector<std::string> missing_components(const std::vector<std::string>& expected,
                                            std::vector<std::string> seen);

/// "controller (on host desk), robot (on host robot_pc)" for names "component@host".
std::string describe_components(const std::vector<std::string>& names);

/// The process's main (wmr-supervisor, or one thread of wmr-compose): parses `argv` and runs until
/// the end. Exit code as docs/COMPONENTS.md says.
int main(int argc, char** argv);

}  // namespace wmr::supervisor
