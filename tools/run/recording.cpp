#include "run/recording.hpp"

#include <map>
#include <optional>

#include "wmr/component/convert.hpp"
#include "wmr/component/fleet.hpp"
#include "wmr/telemetry/reader.hpp"
#include "wmr/util/format.hpp"

namespace wmr::run {

namespace fs = std::filesystem;

namespace {

struct EndRow {
  std::uint32_t period = 0;
  bool ok = false;
  std::string message;
};

template <class M>
Pose2 pose_of(const M& m) {
  return {m.x, m.y, m.theta};
}

bool is_end_reason(const std::string& m) {
  return m == "time" || m == "timeout" || m == "distance" || m == "terminal_bounds";
}

/// The samples of `who` on its topic `suffix`: on a fleet's topics, those of its key.
template <class T>
std::vector<telemetry::Stamped<T>> read_of(const telemetry::Recording& rec, const RobotOf& who,
                                           const std::string& suffix) {
  auto all = rec.read<T>(who.prefix, suffix);
  if constexpr (requires(const T& m) { m.robot.view(); }) {
    if (who.prefix != who.robot) {
      std::erase_if(all, [&](const auto& s) { return s.msg.robot.view() != who.robot; });
    }
  }
  return all;
}

/// Samples by seq (the newest of a seq wins: a swapped robot may restart its count).
template <class T>
std::map<std::uint64_t, T> by_seq(const std::vector<telemetry::Stamped<T>>& v) {
  std::map<std::uint64_t, T> out;
  for (const auto& s : v) out[s.msg.seq] = s.msg;
  return out;
}

/// The reference control_state says the law was given (pose and feed-forward, at its task time).
ReferenceSample reference_of(const bus::ControlState& m) {
  ReferenceSample r;
  r.t = m.task_t;
  r.pose = {m.ref_x, m.ref_y, m.ref_theta};
  r.feedforward = {m.ref_v, m.ref_omega};
  return r;
}

std::string pose_text(double x, double y, double theta) {
  return "(" + format_number(x) + ", " + format_number(y) + ", " + format_number(theta) + ")";
}

/// The row's law output, σ-scaled and sent command, as the controller published them.
void fill_command(const bus::ControlState& m, sim::TraceRow& row) {
  row.law.command = {m.v_nominal, m.omega_nominal};
  row.law.status = static_cast<control::LawStatus>(m.status);
  row.law.internals.error = {m.e1, m.e2, m.e3};
  row.law.internals.xi = m.xi;
  row.law.internals.phase = m.phase;
  row.scaled = {{m.v_scaled, m.omega_scaled}, m.sigma, m.v_saturated, m.omega_saturated};
  row.sent = {m.v_cmd, m.omega_cmd};
}

}  // namespace

Rebuilt rebuild(const fs::path& file, const RobotOf& who, const task::Plan& plan,
                const sim::RunConfig& config, bool strict, const TruthSource& truth_source) {
  Rebuilt out;
  std::map<std::string, std::uint64_t> skipped;  // lenient: periods without a sample, by topic
  const double ts = config.period_s;
  const auto rec = telemetry::Recording::open(file);
  const auto tasks = read_of<bus::Task>(rec, who, "task");
  const auto statuses = read_of<bus::TaskStatus>(rec, who, "task_status");
  std::map<std::uint64_t, Pose2> truth;
  if (truth_source.by_period) {
    truth = *truth_source.by_period;
  } else if (!truth_source.estimate) {
    for (const auto& [k, m] : by_seq(read_of<bus::GroundTruth>(rec, who, "ground_truth")))
      truth[k] = pose_of(m);
  }
  const auto clock = by_seq(read_of<bus::Clock>(rec, who, "clock"));
  const auto cs = by_seq(read_of<bus::ControlState>(rec, who, "control_state"));
  std::map<std::uint64_t, Pose2> pose;
  for (const auto& p : read_of<bus::Pose>(rec, who, "pose")) pose[p.msg.seq] = pose_of(p.msg);

  // The task of this run: the newest task message's id.
  if (tasks.empty()) throw std::runtime_error("recording: no task message in " + file.string());
  const std::uint32_t task_id = tasks.back().msg.task_id;
  std::map<std::uint32_t, std::uint32_t> start_of;  // step → start_period
  for (const auto& [_, t] : tasks) {
    if (t.task_id == task_id && t.kind != bus::TaskKind::kIdle)
      start_of.emplace(t.step, t.start_period);
  }
  std::map<std::uint32_t, EndRow> end_of;  // step → its end
  std::map<std::uint32_t, EndRow> end_by_supervisor;
  for (const auto& [_, st] : statuses) {
    if (st.task_id != task_id) continue;
    if (st.state != bus::TaskState::kSucceeded && st.state != bus::TaskState::kFailed) continue;
    // The controller's status first; the supervisor repeats it (it outlives the controller).
    auto& ends = st.source.view() == "supervisor" ? end_by_supervisor : end_of;
    ends.emplace(st.step, EndRow{st.period, st.state == bus::TaskState::kSucceeded,
                                 std::string(st.message.view())});
  }
  for (const auto& [step, end] : end_by_supervisor) end_of.emplace(step, end);
  std::map<std::pair<std::uint64_t, std::uint64_t>, bus::ReferenceSample> ref;  // (step, seq)
  for (const auto& [_, m] : read_of<bus::ReferenceSample>(rec, who, "reference")) {
    if (m.task_id == task_id) ref[{m.step, m.seq}] = m;
  }

  auto estimate_at = [&](std::uint64_t k) -> Pose2 {
    // The newest estimate at or before k; the initial pose if none.
    auto it = pose.upper_bound(k);
    if (it == pose.begin()) return plan.initial_pose;
    --it;
    return it->second;
  };

  sim::RunResult& r = out.result;
  r.plan = plan;
  r.config = config;
  r.ok = true;
  std::uint64_t unmeasured = 0;
  std::optional<bus::ControlState>
      last_cs;  // lenient: the previous one stands in for a missing one
  for (std::uint32_t i = 0; i < plan.steps.size(); ++i) {
    const auto s = start_of.find(i);
    if (s == start_of.end()) break;  // not started: the run ended before
    const auto e = end_of.find(i);
    if (e == end_of.end()) {
      throw std::runtime_error("recording: step " + std::to_string(i + 1) +
                               " started and has no end status (the run was cut short)");
    }
    const task::PlanStep& step = plan.steps[i];
    const std::uint64_t start = s->second;
    sim::StepOutcome outcome{step.label, static_cast<double>(start) * ts, 0.0, e->second.message,
                             e->second.ok};
    const bool refused = !e->second.ok && !is_end_reason(e->second.message);
    if (refused) {
      // The law refused to start: no period of the step ran (sim::run stops there).
      if (outcome.ended_by.rfind("error: ", 0) != 0)
        outcome.ended_by = "error: " + outcome.ended_by;
      outcome.t_end = outcome.t_start;
      r.steps.push_back(outcome);
      r.ok = false;
      break;
    }
    const std::uint64_t end = e->second.period;
    if (end < start)
      throw std::runtime_error("recording: step " + std::to_string(i + 1) +
                               " ends before it starts");
    for (std::uint64_t k = start; k <= end; ++k) {
      sim::TraceRow row;
      row.t = static_cast<double>(k) * ts;
      row.task_t = static_cast<double>(k - start) * ts;
      row.step = i;
      auto missing = [&](const std::string& what) {
        if (strict) {
          throw std::runtime_error("recording: no " + what + " for period " + std::to_string(k));
        }
        ++skipped[what];
      };
      if (!truth_source.estimate) {
        const auto tr = truth.find(k);
        if (tr == truth.end()) {
          missing("ground_truth");
          continue;
        }
        row.truth = tr->second;
      }
      const auto ck = clock.find(k);
      if (ck != clock.end()) {
        row.measured = component::robot_measured(ck->second, who.index);
      } else {
        // Real time only: pose{k} exists exactly when period k was measured (the odometry
        // answers every encoders{k}).
        missing("clock");
        row.measured = pose.count(k) != 0;
      }
      if (!row.measured) ++unmeasured;
      if (row.measured && pose.count(k) == 0) missing("pose");
      row.estimate = estimate_at(k);
      if (truth_source.estimate) row.truth = row.estimate;
      // Everything below comes from what the controller published (control_state): the law's
      // output, σ and its flags, the scaled and the sent command, and the reference it was given.
      const auto c = cs.find(k);
      if (c == cs.end()) {
        missing("control_state");  // lenient: the previous one is used
        if (!last_cs) continue;    // none yet: nothing to report for this period
      } else {
        last_cs = c->second;
      }
      const bus::ControlState& m = *last_cs;
      if (step.kind != task::StepKind::kTrack) {
        row.reference = reference_of(m);  // the goal, or the held pose while waiting
      } else {
        // The planner's sample the law was given (with its derivatives): reference{j} for the
        // newest j <= k whose pose is the one control_state reports — j = k in lockstep, j < k
        // in real time when reference{k} came after the pose.
        const auto rk = ref.find({i, k});
        const bus::ReferenceSample* used = nullptr;
        bool unrecorded = false;  // some reference{j}, j <= k, is not in the recording
        for (std::uint64_t j = k + 1; c != cs.end() && j-- > start && k - j < 100;) {
          const auto rf = ref.find({i, j});
          if (rf == ref.end()) {
            unrecorded = true;
          } else if (rf->second.x == m.ref_x && rf->second.y == m.ref_y &&
                     rf->second.theta == m.ref_theta) {
            used = &rf->second;
            break;
          }
        }
        if (used == nullptr && c == cs.end()) {
          // Lenient, control_state{k} missing (the previous one is used): reference{k} itself.
          if (rk == ref.end()) {
            missing("reference");
            continue;
          }
          used = &rk->second;
        }
        if (used != nullptr) {
          row.reference = component::from_message(*used);
        } else if (rk != ref.end() && (strict || !unrecorded)) {
          const bus::ReferenceSample& q = rk->second;
          throw std::runtime_error("recording: period " + std::to_string(k) +
                                   ": control_state says the law was given "
                                   "the reference " +
                                   pose_text(m.ref_x, m.ref_y, m.ref_theta) +
                                   ", which is no reference{j <= k} of step " +
                                   std::to_string(i + 1) + " (reference{k} is " +
                                   pose_text(q.x, q.y, q.theta) +
                                   "): the planner and the controller disagree");
        } else {
          // Real time: the one it used is among those the recorder missed (the first periods
          // may pass before it listens): the pose and feed-forward control_state reports.
          missing("the planner's reference the law was given");
          row.reference = reference_of(m);
        }
      }
      fill_command(m, row);
      r.trace.push_back(row);
    }
    outcome.t_end = static_cast<double>(end + 1) * ts;
    r.steps.push_back(outcome);
    if (!outcome.ok) {
      r.ok = false;
      if (step.on_failure == task::OnFailure::kAbort) break;
    }
  }
  for (const auto& [what, n] : skipped) {
    out.warnings.push_back(
        std::to_string(n) + " periods without " + what +
        (what == "ground_truth" || what == "reference" ? " (left out of the trace)"
         : what == "clock"                             ? " (measured = a pose exists)"
         : what.rfind("the planner", 0) == 0 ? " (its pose and feed-forward from control_state)"
                                             : " (the previous sample is used)"));
  }
  if (truth_source.estimate) {
    out.warnings.push_back(
        "no ground truth (a real driver): the truth columns (path, final_true, odo_err) are the "
        "odometry's estimate");
  }
  if (r.steps.empty()) throw std::runtime_error("recording: no step of the task started");
  r.metrics = sim::compute_metrics(plan, r.trace, ts);
  r.metrics.frames_lost = unmeasured;
  // The robot's command guard: its last robot_status (published at its exit with the final
  // counters), so that a run whose commands were all refused does not look like a success.
  const auto rs = read_of<bus::RobotStatus>(rec, who, "robot_status");
  if (rs.empty()) {
    out.warnings.push_back("no robot_status: the guard's counters are unknown (0 in the report)");
  } else {
    const auto last = std::max_element(rs.begin(), rs.end(), [](const auto& a, const auto& b) {
      return std::make_pair(a.msg.period, a.msg.seq) < std::make_pair(b.msg.period, b.msg.seq);
    });
    const bus::RobotStatus& m = last->msg;
    r.guard = {m.accepted, m.non_finite,     m.out_of_range, m.out_of_sequence,
               m.stale,    m.watchdog_stops, m.estopped,     m.limited};
  }
  return out;
}

}  // namespace wmr::run
