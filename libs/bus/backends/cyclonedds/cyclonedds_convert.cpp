#include "cyclonedds_convert.hpp"

#include <cstring>
#include <exception>

namespace wmr::bus::cyclonedds {

namespace {

template <std::size_t N, std::size_t M>
void put(const BoundedString<N>& in, char (&out)[M]) noexcept {
  static_assert(M == N + 1, "IDL string bound and plain bound differ");
  std::memcpy(out, in.c_str(), N + 1);  // NUL-terminated and zero-filled
}

template <std::size_t N, std::size_t M>
void get(const char (&in)[M], BoundedString<N>& out) noexcept {
  static_assert(M == N + 1, "IDL string bound and plain bound differ");
  out.assign_truncated(std::string_view(in, ::strnlen(in, N)));
}

template <class Plain, class Gen>
void put_pose_like(const Plain& in, Gen& out) noexcept {
  put(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.x = in.x;
  out.y = in.y;
  out.theta = in.theta;
  out.v = in.v;
  out.omega = in.omega;
}
template <class Gen, class Plain>
void get_pose_like(const Gen& in, Plain& out) noexcept {
  get(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.x = in.x;
  out.y = in.y;
  out.theta = in.theta;
  out.v = in.v;
  out.omega = in.omega;
}

template <class Seq, class Vec>
void point_at(Seq& seq, Vec& v) noexcept {
  seq._maximum = static_cast<std::uint32_t>(v.size());
  seq._length = static_cast<std::uint32_t>(v.size());
  seq._buffer = v.empty() ? nullptr : v.data();
  seq._release = false;
}

}  // namespace

bool to_cyclonedds(const WheelCommand& in, wmr_msg_WheelCommand& out,
                   Scratch<WheelCommand>&) noexcept {
  put(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.omega_right = in.omega_right;
  out.omega_left = in.omega_left;
  return true;
}
bool from_cyclonedds(const wmr_msg_WheelCommand& in, WheelCommand& out) noexcept {
  get(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.omega_right = in.omega_right;
  out.omega_left = in.omega_left;
  return true;
}

bool to_cyclonedds(const EncoderSample& in, wmr_msg_EncoderSample& out,
                   Scratch<EncoderSample>&) noexcept {
  put(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.dphi_right = in.dphi_right;
  out.dphi_left = in.dphi_left;
  out.ticks_right = in.ticks_right;
  out.ticks_left = in.ticks_left;
  return true;
}
bool from_cyclonedds(const wmr_msg_EncoderSample& in, EncoderSample& out) noexcept {
  get(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.dphi_right = in.dphi_right;
  out.dphi_left = in.dphi_left;
  out.ticks_right = in.ticks_right;
  out.ticks_left = in.ticks_left;
  return true;
}

bool to_cyclonedds(const Pose& in, wmr_msg_Pose& out, Scratch<Pose>&) noexcept {
  put_pose_like(in, out);
  return true;
}
bool from_cyclonedds(const wmr_msg_Pose& in, Pose& out) noexcept {
  get_pose_like(in, out);
  return true;
}
bool to_cyclonedds(const GroundTruth& in, wmr_msg_GroundTruth& out,
                   Scratch<GroundTruth>&) noexcept {
  put_pose_like(in, out);
  return true;
}
bool from_cyclonedds(const wmr_msg_GroundTruth& in, GroundTruth& out) noexcept {
  get_pose_like(in, out);
  return true;
}

bool to_cyclonedds(const ReferenceSample& in, wmr_msg_ReferenceSample& out,
                   Scratch<ReferenceSample>&) noexcept {
  put(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.task_id = in.task_id;
  out.step = in.step;
  out.t = in.t;
  out.x = in.x;
  out.y = in.y;
  out.theta = in.theta;
  out.v = in.v;
  out.omega = in.omega;
  out.x_dot = in.x_dot;
  out.y_dot = in.y_dot;
  out.x_ddot = in.x_ddot;
  out.y_ddot = in.y_ddot;
  return true;
}
bool from_cyclonedds(const wmr_msg_ReferenceSample& in, ReferenceSample& out) noexcept {
  get(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.task_id = in.task_id;
  out.step = in.step;
  out.t = in.t;
  out.x = in.x;
  out.y = in.y;
  out.theta = in.theta;
  out.v = in.v;
  out.omega = in.omega;
  out.x_dot = in.x_dot;
  out.y_dot = in.y_dot;
  out.x_ddot = in.x_ddot;
  out.y_ddot = in.y_ddot;
  return true;
}

bool to_cyclonedds(const ControlState& in, wmr_msg_ControlState& out,
                   Scratch<ControlState>&) noexcept {
  put(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.task_id = in.task_id;
  put(in.law, out.law);
  out.phase = in.phase;
  out.status = in.status;
  out.e1 = in.e1;
  out.e2 = in.e2;
  out.e3 = in.e3;
  out.xi = in.xi;
  out.v_nominal = in.v_nominal;
  out.omega_nominal = in.omega_nominal;
  out.v_cmd = in.v_cmd;
  out.omega_cmd = in.omega_cmd;
  out.sigma = in.sigma;
  out.overruns = in.overruns;
  return true;
}
bool from_cyclonedds(const wmr_msg_ControlState& in, ControlState& out) noexcept {
  get(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.task_id = in.task_id;
  get(in.law, out.law);
  out.phase = in.phase;
  out.status = in.status;
  out.e1 = in.e1;
  out.e2 = in.e2;
  out.e3 = in.e3;
  out.xi = in.xi;
  out.v_nominal = in.v_nominal;
  out.omega_nominal = in.omega_nominal;
  out.v_cmd = in.v_cmd;
  out.omega_cmd = in.omega_cmd;
  out.sigma = in.sigma;
  out.overruns = in.overruns;
  return true;
}

bool to_cyclonedds(const Task& in, wmr_msg_Task& out, Scratch<Task>& s) noexcept {
  if (!within_bounds(in)) return false;
  try {
    put(in.robot, out.robot);
    out.task_id = in.task_id;
    out.step = in.step;
    out.steps_total = in.steps_total;
    out.start_period = in.start_period;
    put(in.label, out.label);
    out.kind = static_cast<wmr_msg_TaskKind>(in.kind);
    put(in.law, out.law);
    s.params.resize(in.params.size());
    for (std::size_t i = 0; i < in.params.size(); ++i) {
      put(in.params[i].name, s.params[i].name);
      s.params[i].value = in.params[i].value;
    }
    point_at(out.params, s.params);
    out.goal = {in.goal.x, in.goal.y, in.goal.theta};
    put(in.trajectory.type, out.trajectory.type);
    put(in.trajectory.timing, out.trajectory.timing);
    s.trajectory_params.resize(in.trajectory.params.size());
    for (std::size_t i = 0; i < in.trajectory.params.size(); ++i) {
      put(in.trajectory.params[i].name, s.trajectory_params[i].name);
      s.trajectory_params[i].value = in.trajectory.params[i].value;
    }
    point_at(out.trajectory.params, s.trajectory_params);
    s.waypoints.resize(in.trajectory.waypoints.size());
    for (std::size_t i = 0; i < s.waypoints.size(); ++i) {
      const auto& w = in.trajectory.waypoints[i];
      s.waypoints[i] = {w.x, w.y, w.theta};
    }
    point_at(out.trajectory.waypoints, s.waypoints);
    out.trajectory.backward = in.trajectory.backward;
    out.has_xi0 = in.has_xi0;
    out.xi0 = in.xi0;
    out.timeout_s = in.timeout_s;
    out.timeout_fails = in.timeout_fails;
    out.terminal_bounds = in.terminal_bounds;
    out.within_distance_m = in.within_distance_m;
  } catch (const std::exception&) {  // bad_alloc
    return false;
  }
  return true;
}
bool from_cyclonedds(const wmr_msg_Task& in, Task& out) noexcept {
  if (static_cast<std::uint32_t>(in.kind) >= kTaskKindCount) return false;
  try {
    get(in.robot, out.robot);
    out.task_id = in.task_id;
    out.step = in.step;
    out.steps_total = in.steps_total;
    out.start_period = in.start_period;
    get(in.label, out.label);
    out.kind = static_cast<TaskKind>(in.kind);
    get(in.law, out.law);
    out.params.resize(in.params._length);
    for (std::size_t i = 0; i < out.params.size(); ++i) {
      get(in.params._buffer[i].name, out.params[i].name);
      out.params[i].value = in.params._buffer[i].value;
    }
    out.goal = {in.goal.x, in.goal.y, in.goal.theta};
    get(in.trajectory.type, out.trajectory.type);
    get(in.trajectory.timing, out.trajectory.timing);
    const auto& tp = in.trajectory.params;
    out.trajectory.params.resize(tp._length);
    for (std::size_t i = 0; i < tp._length; ++i) {
      get(tp._buffer[i].name, out.trajectory.params[i].name);
      out.trajectory.params[i].value = tp._buffer[i].value;
    }
    const auto& wp = in.trajectory.waypoints;
    out.trajectory.waypoints.resize(wp._length);
    for (std::size_t i = 0; i < wp._length; ++i) {
      out.trajectory.waypoints[i] = {wp._buffer[i].x, wp._buffer[i].y, wp._buffer[i].theta};
    }
    out.trajectory.backward = in.trajectory.backward;
    out.has_xi0 = in.has_xi0;
    out.xi0 = in.xi0;
    out.timeout_s = in.timeout_s;
    out.timeout_fails = in.timeout_fails;
    out.terminal_bounds = in.terminal_bounds;
    out.within_distance_m = in.within_distance_m;
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

bool to_cyclonedds(const TaskStatus& in, wmr_msg_TaskStatus& out, Scratch<TaskStatus>&) noexcept {
  put(in.robot, out.robot);
  put(in.source, out.source);
  out.task_id = in.task_id;
  out.step = in.step;
  out.stamp_ns = in.stamp_ns;
  out.period = in.period;
  out.state = static_cast<wmr_msg_TaskState>(in.state);
  out.progress = in.progress;
  put(in.message, out.message);
  return true;
}
bool from_cyclonedds(const wmr_msg_TaskStatus& in, TaskStatus& out) noexcept {
  if (static_cast<std::uint32_t>(in.state) >= kTaskStateCount) return false;
  get(in.robot, out.robot);
  get(in.source, out.source);
  out.task_id = in.task_id;
  out.step = in.step;
  out.stamp_ns = in.stamp_ns;
  out.period = in.period;
  out.state = static_cast<TaskState>(in.state);
  out.progress = in.progress;
  get(in.message, out.message);
  return true;
}

bool to_cyclonedds(const Clock& in, wmr_msg_Clock& out, Scratch<Clock>&) noexcept {
  out.seq = in.seq;
  out.sim_time_ns = in.sim_time_ns;
  out.step = in.step;
  out.measured = in.measured;
  return true;
}
bool from_cyclonedds(const wmr_msg_Clock& in, Clock& out) noexcept {
  out.seq = in.seq;
  out.sim_time_ns = in.sim_time_ns;
  out.step = in.step;
  out.measured = in.measured;
  return true;
}

namespace {
template <class From, class To>
void copy_robot_status_counters(const From& in, To& out) noexcept {
  out.accepted = in.accepted;
  out.non_finite = in.non_finite;
  out.out_of_range = in.out_of_range;
  out.out_of_sequence = in.out_of_sequence;
  out.stale = in.stale;
  out.watchdog_stops = in.watchdog_stops;
  out.frames_rx = in.frames_rx;
  out.frames_tx = in.frames_tx;
  out.bytes_rx = in.bytes_rx;
  out.bytes_tx = in.bytes_tx;
  out.crc_errors = in.crc_errors;
  out.bad_frames = in.bad_frames;
  out.resyncs = in.resyncs;
  out.seq_gaps = in.seq_gaps;
  out.duplicates = in.duplicates;
  out.frames_lost = in.frames_lost;
  out.superseded = in.superseded;
  out.link_downs = in.link_downs;
  out.reconnects = in.reconnects;
}
}  // namespace

bool to_cyclonedds(const RobotStatus& in, wmr_msg_RobotStatus& out,
                   Scratch<RobotStatus>&) noexcept {
  put(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.period = in.period;
  put(in.driver, out.driver);
  put(in.device, out.device);
  out.link_state = in.link_state;
  put(in.link_reason, out.link_reason);
  copy_robot_status_counters(in, out);
  return true;
}
bool from_cyclonedds(const wmr_msg_RobotStatus& in, RobotStatus& out) noexcept {
  get(in.robot, out.robot);
  out.seq = in.seq;
  out.stamp_ns = in.stamp_ns;
  out.period = in.period;
  get(in.driver, out.driver);
  get(in.device, out.device);
  out.link_state = in.link_state;
  get(in.link_reason, out.link_reason);
  copy_robot_status_counters(in, out);
  return true;
}

}  // namespace wmr::bus::cyclonedds
