#include "fastdds_convert.hpp"

#include <cstring>
#include <exception>

namespace wmr::bus::fastdds {

namespace {

template <std::size_t N, std::size_t M>
void put(const BoundedString<N>& in, eprosima::fastrtps::fixed_string<M>& out) noexcept {
  static_assert(N == M, "IDL string bound and plain bound differ");
  // Not assign(ptr, n): it does not write the terminating NUL, so a shorter string written over a
  // longer one in a reused sample went out with the old tail ("time" over "distance" →
  // "timeance"). `in` is NUL-terminated; operator= copies up to the NUL and sets the length.
  out = in.c_str();
}

template <std::size_t N, std::size_t M>
void get(const eprosima::fastrtps::fixed_string<M>& in, BoundedString<N>& out) noexcept {
  static_assert(N == M, "IDL string bound and plain bound differ");
  out.assign_truncated(std::string_view(in.c_str(), ::strnlen(in.c_str(), M)));
}

}  // namespace

bool to_fastdds(const WheelCommand& in, wmr::msg::WheelCommand& out) noexcept {
  put(in.robot, out.robot());
  out.seq(in.seq);
  out.stamp_ns(in.stamp_ns);
  out.omega_right(in.omega_right);
  out.omega_left(in.omega_left);
  return true;
}
bool from_fastdds(const wmr::msg::WheelCommand& in, WheelCommand& out) noexcept {
  get(in.robot(), out.robot);
  out.seq = in.seq();
  out.stamp_ns = in.stamp_ns();
  out.omega_right = in.omega_right();
  out.omega_left = in.omega_left();
  return true;
}

bool to_fastdds(const EncoderSample& in, wmr::msg::EncoderSample& out) noexcept {
  put(in.robot, out.robot());
  out.seq(in.seq);
  out.stamp_ns(in.stamp_ns);
  out.dphi_right(in.dphi_right);
  out.dphi_left(in.dphi_left);
  out.ticks_right(in.ticks_right);
  out.ticks_left(in.ticks_left);
  return true;
}
bool from_fastdds(const wmr::msg::EncoderSample& in, EncoderSample& out) noexcept {
  get(in.robot(), out.robot);
  out.seq = in.seq();
  out.stamp_ns = in.stamp_ns();
  out.dphi_right = in.dphi_right();
  out.dphi_left = in.dphi_left();
  out.ticks_right = in.ticks_right();
  out.ticks_left = in.ticks_left();
  return true;
}

namespace {
template <class Plain, class Gen>
void put_pose_like(const Plain& in, Gen& out) noexcept {
  put(in.robot, out.robot());
  out.seq(in.seq);
  out.stamp_ns(in.stamp_ns);
  out.x(in.x);
  out.y(in.y);
  out.theta(in.theta);
  out.v(in.v);
  out.omega(in.omega);
}
template <class Gen, class Plain>
void get_pose_like(const Gen& in, Plain& out) noexcept {
  get(in.robot(), out.robot);
  out.seq = in.seq();
  out.stamp_ns = in.stamp_ns();
  out.x = in.x();
  out.y = in.y();
  out.theta = in.theta();
  out.v = in.v();
  out.omega = in.omega();
}
}  // namespace

bool to_fastdds(const Pose& in, wmr::msg::Pose& out) noexcept {
  put_pose_like(in, out);
  return true;
}
bool from_fastdds(const wmr::msg::Pose& in, Pose& out) noexcept {
  get_pose_like(in, out);
  return true;
}
bool to_fastdds(const GroundTruth& in, wmr::msg::GroundTruth& out) noexcept {
  put_pose_like(in, out);
  return true;
}
bool from_fastdds(const wmr::msg::GroundTruth& in, GroundTruth& out) noexcept {
  get_pose_like(in, out);
  return true;
}

bool to_fastdds(const ReferenceSample& in, wmr::msg::ReferenceSample& out) noexcept {
  put(in.robot, out.robot());
  out.seq(in.seq);
  out.stamp_ns(in.stamp_ns);
  out.task_id(in.task_id);
  out.step(in.step);
  out.t(in.t);
  out.x(in.x);
  out.y(in.y);
  out.theta(in.theta);
  out.v(in.v);
  out.omega(in.omega);
  out.x_dot(in.x_dot);
  out.y_dot(in.y_dot);
  out.x_ddot(in.x_ddot);
  out.y_ddot(in.y_ddot);
  return true;
}
bool from_fastdds(const wmr::msg::ReferenceSample& in, ReferenceSample& out) noexcept {
  get(in.robot(), out.robot);
  out.seq = in.seq();
  out.stamp_ns = in.stamp_ns();
  out.task_id = in.task_id();
  out.step = in.step();
  out.t = in.t();
  out.x = in.x();
  out.y = in.y();
  out.theta = in.theta();
  out.v = in.v();
  out.omega = in.omega();
  out.x_dot = in.x_dot();
  out.y_dot = in.y_dot();
  out.x_ddot = in.x_ddot();
  out.y_ddot = in.y_ddot();
  return true;
}

bool to_fastdds(const ControlState& in, wmr::msg::ControlState& out) noexcept {
  put(in.robot, out.robot());
  out.seq(in.seq);
  out.stamp_ns(in.stamp_ns);
  out.task_id(in.task_id);
  put(in.law, out.law());
  out.phase(in.phase);
  out.status(in.status);
  out.e1(in.e1);
  out.e2(in.e2);
  out.e3(in.e3);
  out.xi(in.xi);
  out.v_nominal(in.v_nominal);
  out.omega_nominal(in.omega_nominal);
  out.v_cmd(in.v_cmd);
  out.omega_cmd(in.omega_cmd);
  out.sigma(in.sigma);
  out.overruns(in.overruns);
  return true;
}
bool from_fastdds(const wmr::msg::ControlState& in, ControlState& out) noexcept {
  get(in.robot(), out.robot);
  out.seq = in.seq();
  out.stamp_ns = in.stamp_ns();
  out.task_id = in.task_id();
  get(in.law(), out.law);
  out.phase = in.phase();
  out.status = in.status();
  out.e1 = in.e1();
  out.e2 = in.e2();
  out.e3 = in.e3();
  out.xi = in.xi();
  out.v_nominal = in.v_nominal();
  out.omega_nominal = in.omega_nominal();
  out.v_cmd = in.v_cmd();
  out.omega_cmd = in.omega_cmd();
  out.sigma = in.sigma();
  out.overruns = in.overruns();
  return true;
}

bool to_fastdds(const Task& in, wmr::msg::Task& out) noexcept {
  if (!within_bounds(in)) return false;
  try {
    put(in.robot, out.robot());
    out.task_id(in.task_id);
    out.step(in.step);
    out.steps_total(in.steps_total);
    out.start_period(in.start_period);
    put(in.label, out.label());
    out.kind(static_cast<wmr::msg::TaskKind>(in.kind));
    put(in.law, out.law());
    auto& params = out.params();
    params.resize(in.params.size());
    for (std::size_t i = 0; i < in.params.size(); ++i) {
      put(in.params[i].name, params[i].name());
      params[i].value(in.params[i].value);
    }
    out.goal().x(in.goal.x);
    out.goal().y(in.goal.y);
    out.goal().theta(in.goal.theta);
    auto& traj = out.trajectory();
    put(in.trajectory.type, traj.type());
    put(in.trajectory.timing, traj.timing());
    auto& tparams = traj.params();
    tparams.resize(in.trajectory.params.size());
    for (std::size_t i = 0; i < tparams.size(); ++i) {
      put(in.trajectory.params[i].name, tparams[i].name());
      tparams[i].value(in.trajectory.params[i].value);
    }
    auto& wps = traj.waypoints();
    wps.resize(in.trajectory.waypoints.size());
    for (std::size_t i = 0; i < wps.size(); ++i) {
      wps[i].x(in.trajectory.waypoints[i].x);
      wps[i].y(in.trajectory.waypoints[i].y);
      wps[i].theta(in.trajectory.waypoints[i].theta);
    }
    traj.backward(in.trajectory.backward);
    out.has_xi0(in.has_xi0);
    out.xi0(in.xi0);
    out.timeout_s(in.timeout_s);
    out.timeout_fails(in.timeout_fails);
    out.terminal_bounds(in.terminal_bounds);
    out.within_distance_m(in.within_distance_m);
  } catch (const std::exception&) {  // bad_alloc
    return false;
  }
  return true;
}
bool from_fastdds(const wmr::msg::Task& in, Task& out) noexcept {
  if (static_cast<std::uint32_t>(in.kind()) >= kTaskKindCount) return false;
  try {
    get(in.robot(), out.robot);
    out.task_id = in.task_id();
    out.step = in.step();
    out.steps_total = in.steps_total();
    out.start_period = in.start_period();
    get(in.label(), out.label);
    out.kind = static_cast<TaskKind>(in.kind());
    get(in.law(), out.law);
    out.params.resize(in.params().size());
    for (std::size_t i = 0; i < out.params.size(); ++i) {
      get(in.params()[i].name(), out.params[i].name);
      out.params[i].value = in.params()[i].value();
    }
    out.goal = {in.goal().x(), in.goal().y(), in.goal().theta()};
    const auto& traj = in.trajectory();
    get(traj.type(), out.trajectory.type);
    get(traj.timing(), out.trajectory.timing);
    out.trajectory.params.resize(traj.params().size());
    for (std::size_t i = 0; i < out.trajectory.params.size(); ++i) {
      get(traj.params()[i].name(), out.trajectory.params[i].name);
      out.trajectory.params[i].value = traj.params()[i].value();
    }
    out.trajectory.waypoints.resize(traj.waypoints().size());
    for (std::size_t i = 0; i < traj.waypoints().size(); ++i) {
      const auto& w = traj.waypoints()[i];
      out.trajectory.waypoints[i] = {w.x(), w.y(), w.theta()};
    }
    out.trajectory.backward = traj.backward();
    out.has_xi0 = in.has_xi0();
    out.xi0 = in.xi0();
    out.timeout_s = in.timeout_s();
    out.timeout_fails = in.timeout_fails();
    out.terminal_bounds = in.terminal_bounds();
    out.within_distance_m = in.within_distance_m();
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

bool to_fastdds(const TaskStatus& in, wmr::msg::TaskStatus& out) noexcept {
  put(in.robot, out.robot());
  put(in.source, out.source());
  out.task_id(in.task_id);
  out.step(in.step);
  out.stamp_ns(in.stamp_ns);
  out.period(in.period);
  out.state(static_cast<wmr::msg::TaskState>(in.state));
  out.progress(in.progress);
  put(in.message, out.message());
  return true;
}
bool from_fastdds(const wmr::msg::TaskStatus& in, TaskStatus& out) noexcept {
  if (static_cast<std::uint32_t>(in.state()) >= kTaskStateCount) return false;
  get(in.robot(), out.robot);
  get(in.source(), out.source);
  out.task_id = in.task_id();
  out.step = in.step();
  out.stamp_ns = in.stamp_ns();
  out.period = in.period();
  out.state = static_cast<TaskState>(in.state());
  out.progress = in.progress();
  get(in.message(), out.message);
  return true;
}

bool to_fastdds(const Clock& in, wmr::msg::Clock& out) noexcept {
  out.seq(in.seq);
  out.sim_time_ns(in.sim_time_ns);
  out.step(in.step);
  out.measured(in.measured);
  return true;
}
bool from_fastdds(const wmr::msg::Clock& in, Clock& out) noexcept {
  out.seq = in.seq();
  out.sim_time_ns = in.sim_time_ns();
  out.step = in.step();
  out.measured = in.measured();
  return true;
}

bool to_fastdds(const RobotStatus& in, wmr::msg::RobotStatus& out) noexcept {
  put(in.robot, out.robot());
  out.seq(in.seq);
  out.stamp_ns(in.stamp_ns);
  out.period(in.period);
  put(in.driver, out.driver());
  put(in.device, out.device());
  out.link_state(in.link_state);
  put(in.link_reason, out.link_reason());
  out.accepted(in.accepted);
  out.non_finite(in.non_finite);
  out.out_of_range(in.out_of_range);
  out.out_of_sequence(in.out_of_sequence);
  out.stale(in.stale);
  out.watchdog_stops(in.watchdog_stops);
  out.frames_rx(in.frames_rx);
  out.frames_tx(in.frames_tx);
  out.bytes_rx(in.bytes_rx);
  out.bytes_tx(in.bytes_tx);
  out.crc_errors(in.crc_errors);
  out.bad_frames(in.bad_frames);
  out.resyncs(in.resyncs);
  out.seq_gaps(in.seq_gaps);
  out.duplicates(in.duplicates);
  out.frames_lost(in.frames_lost);
  out.superseded(in.superseded);
  out.link_downs(in.link_downs);
  out.reconnects(in.reconnects);
  return true;
}
bool from_fastdds(const wmr::msg::RobotStatus& in, RobotStatus& out) noexcept {
  get(in.robot(), out.robot);
  out.seq = in.seq();
  out.stamp_ns = in.stamp_ns();
  out.period = in.period();
  get(in.driver(), out.driver);
  get(in.device(), out.device);
  out.link_state = in.link_state();
  get(in.link_reason(), out.link_reason);
  out.accepted = in.accepted();
  out.non_finite = in.non_finite();
  out.out_of_range = in.out_of_range();
  out.out_of_sequence = in.out_of_sequence();
  out.stale = in.stale();
  out.watchdog_stops = in.watchdog_stops();
  out.frames_rx = in.frames_rx();
  out.frames_tx = in.frames_tx();
  out.bytes_rx = in.bytes_rx();
  out.bytes_tx = in.bytes_tx();
  out.crc_errors = in.crc_errors();
  out.bad_frames = in.bad_frames();
  out.resyncs = in.resyncs();
  out.seq_gaps = in.seq_gaps();
  out.duplicates = in.duplicates();
  out.frames_lost = in.frames_lost();
  out.superseded = in.superseded();
  out.link_downs = in.link_downs();
  out.reconnects = in.reconnects();
  return true;
}

}  // namespace wmr::bus::fastdds
