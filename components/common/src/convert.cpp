#include "wmr/component/convert.hpp"

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace wmr::component {

namespace {

template <std::size_t N>
void put(bus::BoundedString<N>& out, std::string_view value, std::string_view what) {
  if (!out.assign(value)) {
    throw std::invalid_argument("task message: " + std::string(what) + " '" + std::string(value) +
                                "' has " + std::to_string(value.size()) + " characters; at most " +
                                std::to_string(N) + " fit");
  }
}

void check_count(std::size_t n, std::size_t max, std::string_view what) {
  if (n > max) {
    throw std::invalid_argument("task message: " + std::to_string(n) + " " + std::string(what) +
                                "; at most " + std::to_string(max) + " fit");
  }
}

template <class Map>
Map params_from(const std::vector<bus::TaskParam>& params, std::string_view what) {
  Map out;
  for (const auto& p : params) {
    if (!out.emplace(std::string(p.name.view()), p.value).second) {
      throw std::invalid_argument("task message: duplicate " + std::string(what) + " '" +
                                  std::string(p.name.view()) + "'");
    }
  }
  return out;
}

}  // namespace

bus::Task to_message(const task::PlanStep& step, const TaskHeader& header) {
  bus::Task m;
  put(m.robot, header.robot, "robot");
  m.task_id = header.task_id;
  m.step = header.step;
  m.steps_total = header.steps_total;
  m.start_period = header.start_period;
  put(m.label, step.label, "label");
  switch (step.kind) {
    case task::StepKind::kTrack:
      m.kind = bus::TaskKind::kTrack;
      break;
    case task::StepKind::kPosture:
      m.kind = bus::TaskKind::kPosture;
      break;
    case task::StepKind::kWait:
      m.kind = bus::TaskKind::kWait;
      break;
  }
  put(m.law, step.task.law, "law");
  check_count(step.task.params.size(), bus::kTaskParamsMax, "law parameters");
  m.params.reserve(step.task.params.size());
  for (const auto& [name, value] : step.task.params) {
    bus::TaskParam p;
    put(p.name, name, "law parameter");
    p.value = value;
    m.params.push_back(p);
  }
  m.goal = {step.goal.x, step.goal.y, step.goal.theta};
  const trajectory::TrajectorySpec& t = step.trajectory;
  put(m.trajectory.type, t.path, "trajectory path");
  put(m.trajectory.timing, t.timing, "trajectory timing");
  check_count(t.params.size(), bus::kTrajectoryParamsMax, "trajectory parameters");
  for (const auto& [name, value] : t.params) {
    bus::TaskParam p;
    put(p.name, name, "trajectory parameter");
    p.value = value;
    m.trajectory.params.push_back(p);
  }
  check_count(t.waypoints.size(), bus::kWaypointsMax, "way points");
  for (const auto& w : t.waypoints) m.trajectory.waypoints.push_back({w.x(), w.y(), 0.0});
  m.trajectory.backward = t.backward;
  m.has_xi0 = step.task.xi0.has_value();
  m.xi0 = step.task.xi0.value_or(0.0);
  m.timeout_s = step.end.max_duration_s;
  m.timeout_fails = step.end.timeout_fails;
  m.terminal_bounds = step.end.terminal_bounds;
  m.within_distance_m = step.end.within_distance_m.value_or(0.0);
  return m;
}

bus::Task idle_task(const TaskHeader& header) {
  bus::Task m;
  put(m.robot, header.robot, "robot");
  m.task_id = header.task_id;
  m.step = header.step;
  m.steps_total = header.steps_total;
  m.start_period = header.start_period;
  m.kind = bus::TaskKind::kIdle;
  return m;
}

task::PlanStep to_plan_step(const bus::Task& m) {
  task::PlanStep s;
  switch (m.kind) {
    case bus::TaskKind::kTrack:
      s.kind = task::StepKind::kTrack;
      break;
    case bus::TaskKind::kPosture:
      s.kind = task::StepKind::kPosture;
      break;
    case bus::TaskKind::kWait:
      s.kind = task::StepKind::kWait;
      break;
    case bus::TaskKind::kIdle:
      throw std::invalid_argument("task message: an idle task is not a plan step");
    default:
      throw std::invalid_argument("task message: unknown kind " +
                                  std::to_string(static_cast<std::uint32_t>(m.kind)) +
                                  "; expected idle, track, posture or wait");
  }
  check_count(m.params.size(), bus::kTaskParamsMax, "law parameters");
  check_count(m.trajectory.params.size(), bus::kTrajectoryParamsMax, "trajectory parameters");
  check_count(m.trajectory.waypoints.size(), bus::kWaypointsMax, "way points");
  if (!(std::isfinite(m.timeout_s) && m.timeout_s > 0.0)) {
    throw std::invalid_argument("task message: timeout_s = " + std::to_string(m.timeout_s) +
                                ": expected a duration > 0 s");
  }
  s.label = std::string(m.label.view());
  s.task.law = std::string(m.law.view());
  s.task.params = params_from<control::ParamMap>(m.params, "law parameter");
  if (m.has_xi0) s.task.xi0 = m.xi0;
  s.goal = {m.goal.x, m.goal.y, m.goal.theta};
  s.trajectory.path = std::string(m.trajectory.type.view());
  s.trajectory.timing = std::string(m.trajectory.timing.view());
  s.trajectory.params =
      params_from<decltype(s.trajectory.params)>(m.trajectory.params, "trajectory parameter");
  for (const auto& w : m.trajectory.waypoints) s.trajectory.waypoints.emplace_back(w.x, w.y);
  s.trajectory.backward = m.trajectory.backward;
  s.end.max_duration_s = m.timeout_s;
  s.end.timeout_fails = m.timeout_fails;
  s.end.terminal_bounds = m.terminal_bounds;
  if (m.within_distance_m > 0.0) s.end.within_distance_m = m.within_distance_m;
  return s;
}

bus::RobotStatus to_status(std::string_view robot, std::uint32_t seq, std::uint32_t period,
                           std::int64_t stamp_ns, std::string_view driver, std::string_view device,
                           const robot::GuardCounters& guard, const robot::LinkStatus& link) {
  bus::RobotStatus m;
  m.robot.assign_truncated(robot);
  m.seq = seq;
  m.stamp_ns = stamp_ns;
  m.period = period;
  m.driver.assign_truncated(driver);
  m.device.assign_truncated(device);
  m.link_state = link.state == robot::LinkState::kUp ? bus::kLinkUp : bus::kLinkDown;
  m.link_reason.assign_truncated(link.reason);
  m.accepted = guard.accepted;
  m.non_finite = guard.non_finite;
  m.out_of_range = guard.out_of_range;
  m.out_of_sequence = guard.out_of_sequence;
  m.stale = guard.stale;
  m.watchdog_stops = guard.watchdog_stops;
  m.estopped = guard.estopped;
  m.limited = guard.limited;
  const robot::LinkCounters& c = link.counters;
  m.frames_rx = c.frames_rx;
  m.frames_tx = c.frames_tx;
  m.bytes_rx = c.bytes_rx;
  m.bytes_tx = c.bytes_tx;
  m.crc_errors = c.crc_errors;
  m.bad_frames = c.bad_frames;
  m.resyncs = c.resyncs;
  m.seq_gaps = c.seq_gaps;
  m.duplicates = c.duplicates;
  m.frames_lost = c.frames_lost;
  m.superseded = c.superseded;
  m.link_downs = c.link_downs;
  m.reconnects = c.reconnects;
  return m;
}

bus::EncoderSample to_message(const robot::EncoderSample& sample, std::string_view robot) {
  bus::EncoderSample m;
  m.robot.assign_truncated(robot);
  m.seq = sample.seq;
  m.stamp_ns = std::llround(sample.stamp_s * 1e9);
  m.dphi_right = sample.dphi_right_rad;
  m.dphi_left = sample.dphi_left_rad;
  m.ticks_right = sample.ticks_right;
  m.ticks_left = sample.ticks_left;
  return m;
}

robot::EncoderSample from_message(const bus::EncoderSample& m, double tick_s) {
  robot::EncoderSample s;
  s.seq = m.seq;
  if (tick_s > 0.0) {
    const double ticks = std::round(static_cast<double>(m.stamp_ns) / (tick_s * 1e9));
    s.stamp_s = ticks * tick_s;  // as the emulator computes it: steps · T_c
  } else {
    s.stamp_s = static_cast<double>(m.stamp_ns) * 1e-9;
  }
  s.dphi_right_rad = m.dphi_right;
  s.dphi_left_rad = m.dphi_left;
  s.ticks_right = m.ticks_right;
  s.ticks_left = m.ticks_left;
  return s;
}

namespace {
/// Pose and GroundTruth carry the same fields: robot, seq, stamp, (x, y, θ), (v, ω).
template <class M>
M pose_like(std::string_view robot, std::uint32_t seq, std::int64_t stamp_ns, const Pose2& pose,
            const Twist2& twist) {
  M m;
  m.robot.assign_truncated(robot);
  m.seq = seq;
  m.stamp_ns = stamp_ns;
  m.x = pose.x;
  m.y = pose.y;
  m.theta = pose.theta;
  m.v = twist.v;
  m.omega = twist.omega;
  return m;
}
}  // namespace

bus::Pose to_pose_message(std::string_view robot, std::uint32_t seq, std::int64_t stamp_ns,
                          const Pose2& pose, const Twist2& velocity) {
  return pose_like<bus::Pose>(robot, seq, stamp_ns, pose, velocity);
}
Pose2 pose_of(const bus::Pose& m) {
  return {m.x, m.y, m.theta};
}
Twist2 velocity_of(const bus::Pose& m) {
  return {m.v, m.omega};
}

bus::GroundTruth to_ground_truth(std::string_view robot, std::uint32_t seq, std::int64_t stamp_ns,
                                 const Pose2& pose, const Twist2& twist) {
  return pose_like<bus::GroundTruth>(robot, seq, stamp_ns, pose, twist);
}

bus::ReferenceSample to_message(const ReferenceSample& r, std::string_view robot, std::uint32_t seq,
                                std::int64_t stamp_ns, std::uint32_t task_id) {
  bus::ReferenceSample m;
  m.robot.assign_truncated(robot);
  m.seq = seq;
  m.stamp_ns = stamp_ns;
  m.task_id = task_id;
  m.t = r.t;
  m.x = r.pose.x;
  m.y = r.pose.y;
  m.theta = r.pose.theta;
  m.v = r.feedforward.v;
  m.omega = r.feedforward.omega;
  m.x_dot = r.x_dot;
  m.y_dot = r.y_dot;
  m.x_ddot = r.x_ddot;
  m.y_ddot = r.y_ddot;
  return m;
}

ReferenceSample from_message(const bus::ReferenceSample& m) {
  ReferenceSample r;
  r.t = m.t;
  r.pose = {m.x, m.y, m.theta};
  r.feedforward = {m.v, m.omega};
  r.x_dot = m.x_dot;
  r.y_dot = m.y_dot;
  r.x_ddot = m.x_ddot;
  r.y_ddot = m.y_ddot;
  return r;
}

bus::WheelCommand to_wheel_command(std::string_view robot, std::uint32_t seq, std::int64_t stamp_ns,
                                   const WheelSpeeds& wheels) {
  bus::WheelCommand m;
  m.robot.assign_truncated(robot);
  m.seq = seq;
  m.stamp_ns = stamp_ns;
  m.omega_right = wheels.right;
  m.omega_left = wheels.left;
  return m;
}
WheelSpeeds wheels_of(const bus::WheelCommand& m) {
  return {m.omega_right, m.omega_left};
}

bus::ControlState to_control_state(std::string_view robot, std::uint32_t seq, std::int64_t stamp_ns,
                                   std::uint32_t task_id, std::string_view law,
                                   const task::PeriodOutput& period, std::uint32_t overruns) {
  const control::ControllerOutput& out = period.output;
  bus::ControlState m;
  m.robot.assign_truncated(robot);
  m.seq = seq;
  m.stamp_ns = stamp_ns;
  m.task_id = task_id;
  m.law.assign_truncated(law);
  m.phase = out.law.internals.phase;
  m.status = static_cast<std::uint8_t>(out.law.status);
  m.e1 = out.law.internals.error[0];
  m.e2 = out.law.internals.error[1];
  m.e3 = out.law.internals.error[2];
  m.xi = out.law.internals.xi;
  m.v_nominal = out.law.command.v;
  m.omega_nominal = out.law.command.omega;
  m.v_cmd = out.command.filtered.v;
  m.omega_cmd = out.command.filtered.omega;
  m.sigma = out.command.scaled.sigma;
  m.v_scaled = out.command.scaled.command.v;
  m.omega_scaled = out.command.scaled.command.omega;
  m.v_saturated = out.command.scaled.v_saturated;
  m.omega_saturated = out.command.scaled.omega_saturated;
  m.task_t = period.task_t;
  m.ref_x = period.reference.pose.x;
  m.ref_y = period.reference.pose.y;
  m.ref_theta = period.reference.pose.theta;
  m.ref_v = period.reference.feedforward.v;
  m.ref_omega = period.reference.feedforward.omega;
  m.overruns = overruns;
  return m;
}

std::int64_t period_stamp_ns(std::uint64_t period, double period_s) {
  return static_cast<std::int64_t>(period) * std::llround(period_s * 1e9);
}

}  // namespace wmr::component
