#include "supervisor.hpp"

#include <algorithm>
#include <stdexcept>

#include "wmr/component/convert.hpp"

namespace wmr::supervisor {

bool is_end_reason(std::string_view m) {
  return m == "time" || m == "timeout" || m == "distance" || m == "terminal_bounds";
}

std::optional<StepReport> to_report(const bus::TaskStatus& s) {
  if (s.state != bus::TaskState::kSucceeded && s.state != bus::TaskState::kFailed) {
    return std::nullopt;
  }
  StepReport r;
  r.step = s.step;
  r.period = s.period;
  r.ok = s.state == bus::TaskState::kSucceeded;
  const std::string message(s.message.view());
  r.refused = !r.ok && !is_end_reason(message);
  r.ended_by = r.refused && message.rfind("error: ", 0) != 0 ? "error: " + message : message;
  return r;
}

Sequencer::Sequencer(const task::Plan& plan, std::string robot, std::uint32_t task_id)
    : plan_(plan), robot_(std::move(robot)), task_id_(task_id) {
  if (plan_.steps.empty()) throw std::invalid_argument(plan_.name + ": the task has no steps");
  for (std::uint32_t i = 0; i < plan_.steps.size(); ++i) {
    try {
      (void)step_task(i, 0);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(plan_.name + ": step " + std::to_string(i + 1) + ": " + e.what());
    }
  }
}

bus::Task Sequencer::step_task(std::uint32_t step, std::uint32_t start_period) const {
  component::TaskHeader h;
  h.robot = robot_;
  h.task_id = task_id_;
  h.step = step;
  h.steps_total = steps_total();
  h.start_period = start_period;
  return component::to_message(plan_.steps[step], h);
}

bus::Task Sequencer::first() const {
  return step_task(0, 0);
}

std::optional<bus::Task> Sequencer::on_report(const StepReport& r) {
  if (done_ || r.step != current_) return std::nullopt;
  reports_.push_back(r);
  const task::PlanStep& step = plan_.steps[current_];
  if (!r.ok) ok_ = false;
  const bool abort = !r.ok && (r.refused || step.on_failure == task::OnFailure::kAbort);
  const std::uint32_t next_start = r.period + 1;
  if (abort || current_ + 1 >= steps_total()) {
    done_ = true;
    component::TaskHeader h;
    h.robot = robot_;
    h.task_id = task_id_;
    h.step = steps_total();
    h.steps_total = steps_total();
    h.start_period = next_start;
    return component::idle_task(h);
  }
  ++current_;
  return step_task(current_, next_start);
}

std::vector<std::string> missing_components(const std::vector<std::string>& expected,
                                            std::vector<std::string> seen) {
  std::vector<std::string> missing;
  for (const auto& e : expected) {
    const auto it = std::find(seen.begin(), seen.end(), e);
    if (it == seen.end()) {
      missing.push_back(e);
    } else {
      seen.erase(it);  // one participant answers for one expected component
    }
  }
  return missing;
}

std::string describe_components(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    const auto at = n.rfind('@');
    out += at == std::string::npos ? n : n.substr(0, at) + " (on host " + n.substr(at + 1) + ")";
  }
  return out;
}

}  // namespace wmr::supervisor
