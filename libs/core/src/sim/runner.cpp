#include "wmr/sim/runner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wmr/control/params.hpp"
#include "wmr/robot/robot_core.hpp"
#include "wmr/task/executor.hpp"

namespace wmr::sim {

namespace {

void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("run config: ") + name + " = " +
                                control::format_number(value) + ": expected " + rule);
  }
}

/// What to reserve for the trace: the planned periods, at most kMaxReservedRows (a longer run
/// grows the vector as it goes). Safe for any duration, even one validate() would refuse.
std::size_t reserved_rows(const Plan& plan, double period_s) {
  constexpr double kMaxReservedRows = 1 << 20;
  double total = 0.0;
  for (const auto& s : plan.steps) {
    const double n = s.end.max_duration_s / period_s;
    if (std::isfinite(n) && n > 0.0) total += n;
  }
  return static_cast<std::size_t>(std::min(total, kMaxReservedRows));
}

}  // namespace

void RunConfig::validate() const {
  require(std::isfinite(period_s) && period_s > 0.0, "period_s", period_s, "a period > 0 s");
  robot.validate();
  const double ratio = period_s / robot.inner_period_s;
  require(std::abs(ratio - std::round(ratio)) < 1e-9 && ratio >= 1.0, "period_s", period_s,
          "a whole multiple of the robot's inner period T_c");
  odometry.validate();
  command_path.validate();
  if (uplink) uplink->validate();
  if (downlink) downlink->validate();
  require(watchdog_periods >= 1 && watchdog_periods <= 1000, "watchdog_periods", watchdog_periods,
          "1..1000 periods");
  wheel_limits.validate();
  check_link_budget(*this);
}

void check_link_budget(const RunConfig& c) {
  if (!c.uplink || !c.downlink) return;
  const auto ms = [](double s) { return control::format_number(s * 1e3) + " ms"; };
  const auto fit = [&](const link::RadioLinkConfig& l, std::size_t bytes, const char* frame,
                       const char* direction) {
    const double t = l.transmission_time_s(bytes);
    if (t > c.period_s) {
      throw std::invalid_argument(
          "run config: period_s = " + control::format_number(c.period_s) + ": the " +
          std::to_string(bytes) + "-byte " + frame + " frame needs " + ms(t) + " of the " +
          control::format_number(l.bit_rate_bps) + " bit/s " + direction +
          ", longer than the period (" + ms(c.period_s) +
          "): the link cannot carry one a period, and every command would arrive stale. Use "
          "period_s >= " +
          control::format_number(t) + " or a faster radio.bit_rate_bps");
    }
    return t + l.extra_latency_s;
  };
  const double up = fit(*c.uplink, c.encoder_frame_bytes, "report", "uplink");
  const double down = fit(*c.downlink, c.command_frame_bytes, "command", "downlink");
  const auto max_age = robot::CommandGuardConfig{}.max_age_periods;
  const double allowed = static_cast<double>(max_age) * c.period_s;
  if (up + down > allowed) {
    throw std::invalid_argument("run config: period_s = " + control::format_number(c.period_s) +
                                ": a report and its "
                                "command take " +
                                ms(up + down) +
                                " on the radio (frames and latency, both ways), more "
                                "than the robot's command age limit of " +
                                std::to_string(max_age) + " periods (" + ms(allowed) +
                                "): every command would be refused as stale");
  }
}

RunConfig make_run_config(std::string_view profile, std::uint64_t seed) {
  RunConfig c;
  c.profile = std::string(profile);
  c.robot = robot::make_profile(profile);
  c.robot.seed = seed;
  // The nominal geometry (what odometry and the command mapping believe) is SuperMARIO's.
  const kinematics::DiffDriveGeometry nominal{};
  c.odometry.geometry = nominal;
  c.command_path.geometry = nominal;
  if (c.robot.ideal) {
    c.odometry.source = odometry::Source::kAngles;
    c.odometry.integration = odometry::Integration::kExact;
    c.command_path.filter_tau_s = 0.0;
  } else {
    c.odometry.source = odometry::Source::kTicks;
    c.odometry.integration = odometry::Integration::kRk2;
    c.command_path.filter_tau_s = 0.1;  // Sec. 4.2: first-order filters on (v, ω); τ is ours
    link::RadioLinkConfig radio;
    radio.extra_latency_s = 0.005;
    radio.seed = seed * 2 + 1;
    c.uplink = radio;
    radio.seed = seed * 2 + 2;
    c.downlink = radio;
  }
  return c;
}

robot::RobotCoreConfig robot_config(const RunConfig& c) {
  robot::RobotCoreConfig r;
  r.emulator = c.robot;
  r.period_s = c.period_s;
  r.uplink = c.uplink;
  r.downlink = c.downlink;
  r.encoder_frame_bytes = c.encoder_frame_bytes;
  r.command_frame_bytes = c.command_frame_bytes;
  r.guard.watchdog_periods = c.watchdog_periods;
  r.limiter = c.wheel_limits;
  return r;
}

RunResult run(const Plan& plan, const RunConfig& config) {
  config.validate();
  RunResult result;
  result.plan = plan;
  result.config = config;
  const double ts = config.period_s;

  // The robot side and the server side of Fig. 4.2, in the order the processes run them.
  robot::RobotCore robot(robot_config(config), plan.initial_pose);
  odometry::Odometry odometry(config.odometry);
  odometry.reset(plan.initial_pose, robot.baseline());
  robot::EncoderSample last = robot.baseline();
  task::StepExecutor executor(config.command_path, ts);

  result.trace.reserve(reserved_rows(plan, ts));

  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const PlanStep& step = plan.steps[i];
    const double t_start = robot.time_s();
    StepOutcome outcome{step.label, t_start, t_start, "time", true};
    try {
      executor.start(step, robot.period(), odometry.pose(), odometry.velocity());
    } catch (const std::invalid_argument& e) {
      outcome.ended_by = std::string("error: ") + e.what();
      outcome.ok = false;
      result.steps.push_back(outcome);
      result.ok = false;
      break;
    }
    for (;;) {
      const robot::RobotCore::Report report = robot.begin_period();
      task::PeriodInput in;
      in.period = report.period;
      in.measured = report.delivered_at_s.has_value();
      if (in.measured && report.sample.stamp_s > last.stamp_s) {
        odometry.update(report.sample, report.sample.stamp_s - last.stamp_s);
        last = report.sample;
      }
      in.pose = odometry.pose();
      in.velocity = odometry.velocity();
      const task::PeriodOutput out = executor.period(in);
      if (out.stepped) {
        robot.receive_command(report.period, out.output.command.wheels, *report.delivered_at_s);
      }

      TraceRow row;
      row.t = static_cast<double>(report.period) * ts;
      row.task_t = out.task_t;
      row.step = static_cast<std::uint32_t>(i);
      row.truth = robot.emulator().true_pose();
      row.estimate = odometry.pose();
      row.reference = out.reference;
      row.law = out.output.law;
      row.scaled = out.output.command.scaled;
      row.sent = out.output.command.filtered;
      row.measured = in.measured;
      result.trace.push_back(row);

      robot.end_period();
      if (out.ended) {
        outcome.ended_by = out.ended_by;
        outcome.ok = out.ok;
        break;
      }
    }
    outcome.t_end = robot.time_s();
    result.steps.push_back(outcome);
    if (!outcome.ok) {
      result.ok = false;
      if (step.on_failure == task::OnFailure::kAbort) break;
    }
  }
  executor.stop();

  result.metrics = compute_metrics(plan, result.trace, ts);
  result.metrics.frames_lost = robot.frames_lost();
  result.guard = robot.counters();
  result.wheel_peaks = robot.limiter().target_peaks();
  return result;
}

RunMetrics compute_metrics(const Plan& plan, const std::vector<TraceRow>& trace, double period_s) {
  RunMetrics m;
  m.duration_s = static_cast<double>(trace.size()) * period_s;
  if (trace.empty()) return m;

  double ep_sum = 0.0;
  double ep_max = 0.0;
  long ep_n = 0;
  int last_sign = 0;
  constexpr double kMovingMps = 1e-3;  // |v| below this is standing still, not a direction
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const TraceRow& r = trace[i];
    const PlanStep& step = plan.steps[r.step];
    if (step.kind == StepKind::kTrack) {
      const double ep =
          std::hypot(r.reference.pose.x - r.estimate.x, r.reference.pose.y - r.estimate.y);
      ep_sum += ep;
      ep_max = std::max(ep_max, ep);
      ++ep_n;
    }
    if (std::abs(r.sent.v) > kMovingMps) {
      const int sign = r.sent.v > 0.0 ? 1 : -1;
      if (last_sign != 0 && sign != last_sign) ++m.inversions;
      last_sign = sign;
    }
    if (r.scaled.v_saturated) m.sat_v_s += period_s;
    if (r.scaled.omega_saturated) m.sat_w_s += period_s;
    if (i > 0) {
      m.path_m += std::hypot(r.truth.x - trace[i - 1].truth.x, r.truth.y - trace[i - 1].truth.y);
    }
  }
  if (ep_n > 0) {
    m.mean_ep_m = ep_sum / static_cast<double>(ep_n);
    m.max_ep_m = ep_max;
  }

  const TraceRow& end = trace.back();
  const PlanStep& last_step = plan.steps[end.step];
  m.final_estimate = end.estimate;
  m.final_truth = end.truth;
  m.odometry_error_m = std::hypot(end.truth.x - end.estimate.x, end.truth.y - end.estimate.y);
  if (last_step.kind == StepKind::kPosture) {
    m.final_error = to_frame(last_step.goal, end.estimate);
    // Settle: the start of the final run of in-bounds samples of the last step, if any.
    std::optional<double> settle;
    for (auto it = trace.rbegin(); it != trace.rend() && it->step == end.step; ++it) {
      if (!within_terminal_bounds(to_frame(last_step.goal, it->estimate))) break;
      settle = it->t;
    }
    m.settle_s = settle;
  } else {
    m.final_error = to_frame(end.reference.pose, end.estimate);
  }
  return m;
}

}  // namespace wmr::sim
