#pragma once
/// @file The plain C++ form of every topic type in `idl/`, one struct per IDL struct, field for
/// field, in the same order and with the same units. Components use these; each backend converts
/// them to and from its generated type. No vendor header is needed here.
///
/// Mapping (see docs/BUS.md): `string<N>` → BoundedString<N>; bounded `sequence<T, N>` →
/// std::vector<T> (checked against N when written: WriteResult::kInvalid); `unsigned long` →
/// std::uint32_t; `long long` → std::int64_t; `unsigned long long` → std::uint64_t;
/// `unsigned short` → std::uint16_t; `octet` → std::uint8_t; IDL enums → enum classes with the same
/// order. `@key` fields are listed in `kKeys` (documentation; the IDL is the source of truth).

#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <tuple>
#include <vector>

#include "wmr/bus/bounded_string.hpp"
#include "wmr/bus/reflection.hpp"

namespace wmr::bus {

inline constexpr std::size_t kRobotNameMax = 32;       ///< `string<32>` robot names (the key)
inline constexpr std::size_t kNameMax = 32;            ///< `string<32>` law, parameter, type names
inline constexpr std::size_t kStatusMessageMax = 128;  ///< `string<128>` TaskStatus::message
inline constexpr std::size_t kDriverNameMax = 16;      ///< `string<16>` RobotStatus::driver
inline constexpr std::size_t kDevicePathMax = 64;      ///< `string<64>` RobotStatus::device
inline constexpr std::size_t kLinkReasonMax = 128;     ///< `string<128>` RobotStatus::link_reason
inline constexpr std::size_t kTaskParamsMax = 32;      ///< Task::params
inline constexpr std::size_t kTrajectoryParamsMax = 16;  ///< TrajectorySpec::params
inline constexpr std::size_t kWaypointsMax = 64;         ///< TrajectorySpec::waypoints

using RobotName = BoundedString<kRobotNameMax>;
using Name = BoundedString<kNameMax>;

/// One value per topic type, for the type-erased backends.
enum class MessageKind : std::uint8_t {
  kWheelCommand,
  kEncoderSample,
  kPose,
  kGroundTruth,
  kReferenceSample,
  kControlState,
  kTask,
  kTaskStatus,
  kClock,
  kRobotStatus,
};

/// `idl/wheel_command.idl`. Topic `<robot>/wheel_cmd`, QoS `radio`.
struct WheelCommand {
  static constexpr MessageKind kKind = MessageKind::kWheelCommand;
  static constexpr std::string_view kTypeName = "wmr::msg::WheelCommand";
  RobotName robot;            ///< key
  std::uint32_t seq = 0;      ///< +1 per command
  std::int64_t stamp_ns = 0;  ///< ns
  double omega_right = 0.0;   ///< rad/s
  double omega_left = 0.0;    ///< rad/s
  friend bool operator==(const WheelCommand&, const WheelCommand&) = default;
};

/// `idl/encoder_sample.idl`. Topic `<robot>/encoders`, QoS `radio`.
struct EncoderSample {
  static constexpr MessageKind kKind = MessageKind::kEncoderSample;
  static constexpr std::string_view kTypeName = "wmr::msg::EncoderSample";
  RobotName robot;  ///< key
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;      ///< ns
  double dphi_right = 0.0;        ///< rad since the previous sample
  double dphi_left = 0.0;         ///< rad since the previous sample
  std::uint16_t ticks_right = 0;  ///< raw 16-bit counter (wraps)
  std::uint16_t ticks_left = 0;   ///< raw 16-bit counter (wraps)
  friend bool operator==(const EncoderSample&, const EncoderSample&) = default;
};

/// `idl/pose.idl`. Topic `<robot>/pose`, QoS `state`.
struct Pose {
  static constexpr MessageKind kKind = MessageKind::kPose;
  static constexpr std::string_view kTypeName = "wmr::msg::Pose";
  RobotName robot;  ///< key
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;  ///< ns
  double x = 0.0;             ///< m
  double y = 0.0;             ///< m
  double theta = 0.0;         ///< rad
  double v = 0.0;             ///< m/s
  double omega = 0.0;         ///< rad/s
  friend bool operator==(const Pose&, const Pose&) = default;
};

/// `idl/ground_truth.idl`. Topic `<robot>/ground_truth`, QoS `telemetry`.
struct GroundTruth {
  static constexpr MessageKind kKind = MessageKind::kGroundTruth;
  static constexpr std::string_view kTypeName = "wmr::msg::GroundTruth";
  RobotName robot;  ///< key
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;  ///< ns
  double x = 0.0;             ///< m
  double y = 0.0;             ///< m
  double theta = 0.0;         ///< rad
  double v = 0.0;             ///< m/s
  double omega = 0.0;         ///< rad/s
  friend bool operator==(const GroundTruth&, const GroundTruth&) = default;
};

/// `idl/reference_sample.idl`. Topic `<robot>/reference`, QoS `state`.
struct ReferenceSample {
  static constexpr MessageKind kKind = MessageKind::kReferenceSample;
  static constexpr std::string_view kTypeName = "wmr::msg::ReferenceSample";
  RobotName robot;  ///< key
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;  ///< ns
  std::uint32_t task_id = 0;  ///< 0: none
  std::uint32_t step = 0;     ///< the task's step
  double t = 0.0;             ///< s, trajectory time
  double x = 0.0;             ///< m
  double y = 0.0;             ///< m
  double theta = 0.0;         ///< rad
  double v = 0.0;             ///< m/s
  double omega = 0.0;         ///< rad/s
  double x_dot = 0.0;         ///< m/s
  double y_dot = 0.0;         ///< m/s
  double x_ddot = 0.0;        ///< m/s²
  double y_ddot = 0.0;        ///< m/s²
  friend bool operator==(const ReferenceSample&, const ReferenceSample&) = default;
};

/// `idl/control_state.idl`. Topic `<robot>/control_state`, QoS `telemetry`.
struct ControlState {
  static constexpr MessageKind kKind = MessageKind::kControlState;
  static constexpr std::string_view kTypeName = "wmr::msg::ControlState";
  RobotName robot;  ///< key
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;  ///< ns
  std::uint32_t task_id = 0;
  Name law;                 ///< registry name of the law
  std::uint32_t phase = 0;  ///< law-specific
  std::uint8_t status = 0;  ///< wmr::control::LawStatus value
  double e1 = 0.0;
  double e2 = 0.0;
  double e3 = 0.0;
  double xi = 0.0;             ///< m/s
  double v_nominal = 0.0;      ///< m/s
  double omega_nominal = 0.0;  ///< rad/s
  double v_cmd = 0.0;          ///< m/s
  double omega_cmd = 0.0;      ///< rad/s
  double sigma = 1.0;          ///< ≥ 1
  std::uint32_t overruns = 0;
  friend bool operator==(const ControlState&, const ControlState&) = default;
};

/// IDL `wmr::msg::TaskKind`, same order.
enum class TaskKind : std::uint32_t { kIdle = 0, kTrack = 1, kPosture = 2, kWait = 3 };
inline constexpr std::uint32_t kTaskKindCount = 4;

/// IDL `wmr::msg::TaskParam`.
struct TaskParam {
  Name name;
  double value = 0.0;
  friend bool operator==(const TaskParam&, const TaskParam&) = default;
};

/// IDL `wmr::msg::Pose2D`: m, m, rad.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  friend bool operator==(const Pose2D&, const Pose2D&) = default;
};

/// IDL `wmr::msg::TrajectorySpec`.
struct TrajectorySpec {
  Name type;                      ///< path type, e.g. "eight"
  Name timing;                    ///< timing law, e.g. "constant"
  std::vector<TaskParam> params;  ///< by name, ≤ kTrajectoryParamsMax
  std::vector<Pose2D> waypoints;  ///< ≤ kWaypointsMax
  bool backward = false;          ///< k = 1 of (5.4)
  friend bool operator==(const TrajectorySpec&, const TrajectorySpec&) = default;
};

/// `idl/task.idl`. Topic `<robot>/task`, QoS `command`.
struct Task {
  static constexpr MessageKind kKind = MessageKind::kTask;
  static constexpr std::string_view kTypeName = "wmr::msg::Task";
  RobotName robot;  ///< key
  std::uint32_t task_id = 0;
  std::uint32_t step = 0;
  std::uint32_t steps_total = 0;   ///< steps of the task file
  std::uint32_t start_period = 0;  ///< lockstep: period k at which the step starts
  Name label;                      ///< the step's label
  TaskKind kind = TaskKind::kIdle;
  Name law;
  std::vector<TaskParam> params;  ///< ≤ kTaskParamsMax
  Pose2D goal;
  TrajectorySpec trajectory;
  bool has_xi0 = false;
  double xi0 = 0.0;                ///< m/s
  double timeout_s = 0.0;          ///< s, the step's maximum duration
  bool timeout_fails = false;      ///< reaching timeout_s fails the step
  bool terminal_bounds = false;    ///< posture: ends within the terminal bounds of Sec. 6.1
  double within_distance_m = 0.0;  ///< posture: ends this close to the goal, m (0: none)
  friend bool operator==(const Task&, const Task&) = default;
};

/// IDL `wmr::msg::TaskState`, same order.
enum class TaskState : std::uint32_t {
  kPending = 0,
  kRunning = 1,
  kSucceeded = 2,
  kFailed = 3,
  kCancelled = 4
};
inline constexpr std::uint32_t kTaskStateCount = 5;

/// `idl/task_status.idl`. Topic `<robot>/task_status`, QoS `command`.
struct TaskStatus {
  static constexpr MessageKind kKind = MessageKind::kTaskStatus;
  static constexpr std::string_view kTypeName = "wmr::msg::TaskStatus";
  RobotName robot;  ///< key
  Name source;      ///< key: reporting component
  std::uint32_t task_id = 0;
  std::uint32_t step = 0;
  std::int64_t stamp_ns = 0;  ///< ns
  std::uint32_t period = 0;   ///< period k at which the state was reached
  TaskState state = TaskState::kPending;
  double progress = 0.0;  ///< [0, 1]
  BoundedString<kStatusMessageMax> message;
  friend bool operator==(const TaskStatus&, const TaskStatus&) = default;
};

/// `idl/clock.idl`. Topic `<robot>/clock`, QoS `command`. Keyless.
struct Clock {
  static constexpr MessageKind kKind = MessageKind::kClock;
  static constexpr std::string_view kTypeName = "wmr::msg::Clock";
  std::uint32_t seq = 0;
  std::int64_t sim_time_ns = 0;  ///< ns
  std::uint32_t step = 0;
  bool measured = false;  ///< the encoder report of this period reached the server
  friend bool operator==(const Clock&, const Clock&) = default;
};

/// RobotStatus::link_state (robot::LinkState, same values).
inline constexpr std::uint8_t kLinkUp = 0;
inline constexpr std::uint8_t kLinkDown = 1;

/// `idl/robot_status.idl`. Topic `<robot>/robot_status`, QoS `state`: published by the robot about
/// once a second and whenever its link state changes (not per period). Counters count since the
/// robot process started: the command guard's (robot::GuardCounters), then the link's
/// (robot::LinkCounters).
struct RobotStatus {
  static constexpr MessageKind kKind = MessageKind::kRobotStatus;
  static constexpr std::string_view kTypeName = "wmr::msg::RobotStatus";
  RobotName robot;                            ///< key
  std::uint32_t seq = 0;                      ///< +1 per status
  std::int64_t stamp_ns = 0;                  ///< ns, the stamp of its period
  std::uint32_t period = 0;                   ///< the robot's current control period k
  BoundedString<kDriverNameMax> driver;       ///< "emulator" or "serial"
  BoundedString<kDevicePathMax> device;       ///< serial device path ("" for the emulator)
  std::uint8_t link_state = kLinkUp;          ///< kLinkUp, kLinkDown
  BoundedString<kLinkReasonMax> link_reason;  ///< why the link is down ("" while up)
  // the command guard
  std::uint64_t accepted = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t out_of_sequence = 0;
  std::uint64_t stale = 0;
  std::uint64_t watchdog_stops = 0;  ///< periods in which the watchdog stopped the wheels
  // the link
  std::uint64_t frames_rx = 0;
  std::uint64_t frames_tx = 0;
  std::uint64_t bytes_rx = 0;
  std::uint64_t bytes_tx = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t bad_frames = 0;
  std::uint64_t resyncs = 0;
  std::uint64_t seq_gaps = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t frames_lost = 0;
  std::uint64_t superseded = 0;
  std::uint64_t link_downs = 0;
  std::uint64_t reconnects = 0;
  friend bool operator==(const RobotStatus&, const RobotStatus&) = default;
};

/// Every topic type, in MessageKind order.
using AllMessages = std::tuple<WheelCommand, EncoderSample, Pose, GroundTruth, ReferenceSample,
                               ControlState, Task, TaskStatus, Clock, RobotStatus>;

/// A topic type: one of AllMessages.
template <class T>
concept Message = requires {
  { T::kKind } -> std::convertible_to<MessageKind>;
  { T::kTypeName } -> std::convertible_to<std::string_view>;
};

/// The IDL type name of a kind, e.g. "wmr::msg::WheelCommand".
std::string_view type_name(MessageKind kind) noexcept;

/// True when every bounded sequence of `m` is within its IDL bound (strings are bounded by type).
template <class T>
bool within_bounds(const T&) noexcept {
  return true;
}
inline bool within_bounds(const TrajectorySpec& t) noexcept {
  return t.params.size() <= kTrajectoryParamsMax && t.waypoints.size() <= kWaypointsMax;
}
inline bool within_bounds(const Task& t) noexcept {
  return t.params.size() <= kTaskParamsMax && within_bounds(t.trajectory);
}

// ---- field tables (names as in the IDL), used to print, compare and record samples ----

constexpr auto fields_of(const WheelCommand*) {
  using T = WheelCommand;
  return std::tuple{field("robot", &T::robot), field("seq", &T::seq),
                    field("stamp_ns", &T::stamp_ns), field("omega_right", &T::omega_right),
                    field("omega_left", &T::omega_left)};
}
constexpr auto fields_of(const EncoderSample*) {
  using T = EncoderSample;
  return std::tuple{field("robot", &T::robot),          field("seq", &T::seq),
                    field("stamp_ns", &T::stamp_ns),    field("dphi_right", &T::dphi_right),
                    field("dphi_left", &T::dphi_left),  field("ticks_right", &T::ticks_right),
                    field("ticks_left", &T::ticks_left)};
}
constexpr auto fields_of(const Pose*) {
  using T = Pose;
  return std::tuple{
      field("robot", &T::robot), field("seq", &T::seq),    field("stamp_ns", &T::stamp_ns),
      field("x", &T::x),         field("y", &T::y),        field("theta", &T::theta),
      field("v", &T::v),         field("omega", &T::omega)};
}
constexpr auto fields_of(const GroundTruth*) {
  using T = GroundTruth;
  return std::tuple{
      field("robot", &T::robot), field("seq", &T::seq),    field("stamp_ns", &T::stamp_ns),
      field("x", &T::x),         field("y", &T::y),        field("theta", &T::theta),
      field("v", &T::v),         field("omega", &T::omega)};
}
constexpr auto fields_of(const ReferenceSample*) {
  using T = ReferenceSample;
  return std::tuple{field("robot", &T::robot),
                    field("seq", &T::seq),
                    field("stamp_ns", &T::stamp_ns),
                    field("task_id", &T::task_id),
                    field("step", &T::step),
                    field("t", &T::t),
                    field("x", &T::x),
                    field("y", &T::y),
                    field("theta", &T::theta),
                    field("v", &T::v),
                    field("omega", &T::omega),
                    field("x_dot", &T::x_dot),
                    field("y_dot", &T::y_dot),
                    field("x_ddot", &T::x_ddot),
                    field("y_ddot", &T::y_ddot)};
}
constexpr auto fields_of(const ControlState*) {
  using T = ControlState;
  return std::tuple{field("robot", &T::robot),
                    field("seq", &T::seq),
                    field("stamp_ns", &T::stamp_ns),
                    field("task_id", &T::task_id),
                    field("law", &T::law),
                    field("phase", &T::phase),
                    field("status", &T::status),
                    field("e1", &T::e1),
                    field("e2", &T::e2),
                    field("e3", &T::e3),
                    field("xi", &T::xi),
                    field("v_nominal", &T::v_nominal),
                    field("omega_nominal", &T::omega_nominal),
                    field("v_cmd", &T::v_cmd),
                    field("omega_cmd", &T::omega_cmd),
                    field("sigma", &T::sigma),
                    field("overruns", &T::overruns)};
}
constexpr auto fields_of(const TaskParam*) {
  return std::tuple{field("name", &TaskParam::name), field("value", &TaskParam::value)};
}
constexpr auto fields_of(const Pose2D*) {
  return std::tuple{field("x", &Pose2D::x), field("y", &Pose2D::y), field("theta", &Pose2D::theta)};
}
constexpr auto fields_of(const TrajectorySpec*) {
  using T = TrajectorySpec;
  return std::tuple{field("type", &T::type), field("timing", &T::timing),
                    field("params", &T::params), field("waypoints", &T::waypoints),
                    field("backward", &T::backward)};
}
constexpr auto fields_of(const Task*) {
  using T = Task;
  return std::tuple{field("robot", &T::robot),
                    field("task_id", &T::task_id),
                    field("step", &T::step),
                    field("steps_total", &T::steps_total),
                    field("start_period", &T::start_period),
                    field("label", &T::label),
                    field("kind", &T::kind),
                    field("law", &T::law),
                    field("params", &T::params),
                    field("goal", &T::goal),
                    field("trajectory", &T::trajectory),
                    field("has_xi0", &T::has_xi0),
                    field("xi0", &T::xi0),
                    field("timeout_s", &T::timeout_s),
                    field("timeout_fails", &T::timeout_fails),
                    field("terminal_bounds", &T::terminal_bounds),
                    field("within_distance_m", &T::within_distance_m)};
}
constexpr auto fields_of(const TaskStatus*) {
  using T = TaskStatus;
  return std::tuple{
      field("robot", &T::robot), field("source", &T::source),     field("task_id", &T::task_id),
      field("step", &T::step),   field("stamp_ns", &T::stamp_ns), field("period", &T::period),
      field("state", &T::state), field("progress", &T::progress), field("message", &T::message)};
}
constexpr auto fields_of(const Clock*) {
  using T = Clock;
  return std::tuple{field("seq", &T::seq), field("sim_time_ns", &T::sim_time_ns),
                    field("step", &T::step), field("measured", &T::measured)};
}
constexpr auto fields_of(const RobotStatus*) {
  using T = RobotStatus;
  return std::tuple{field("robot", &T::robot),
                    field("seq", &T::seq),
                    field("stamp_ns", &T::stamp_ns),
                    field("period", &T::period),
                    field("driver", &T::driver),
                    field("device", &T::device),
                    field("link_state", &T::link_state),
                    field("link_reason", &T::link_reason),
                    field("accepted", &T::accepted),
                    field("non_finite", &T::non_finite),
                    field("out_of_range", &T::out_of_range),
                    field("out_of_sequence", &T::out_of_sequence),
                    field("stale", &T::stale),
                    field("watchdog_stops", &T::watchdog_stops),
                    field("frames_rx", &T::frames_rx),
                    field("frames_tx", &T::frames_tx),
                    field("bytes_rx", &T::bytes_rx),
                    field("bytes_tx", &T::bytes_tx),
                    field("crc_errors", &T::crc_errors),
                    field("bad_frames", &T::bad_frames),
                    field("resyncs", &T::resyncs),
                    field("seq_gaps", &T::seq_gaps),
                    field("duplicates", &T::duplicates),
                    field("frames_lost", &T::frames_lost),
                    field("superseded", &T::superseded),
                    field("link_downs", &T::link_downs),
                    field("reconnects", &T::reconnects)};
}

std::string_view to_string(TaskKind k) noexcept;
std::string_view to_string(TaskState s) noexcept;

/// Calls f.template operator()<T>() with the message type T of `kind` (the backends build their
/// typed endpoints with it, the recorder its typed readers).
template <class F>
auto dispatch(MessageKind kind, F&& f) {
  switch (kind) {
    case MessageKind::kWheelCommand:
      return f.template operator()<WheelCommand>();
    case MessageKind::kEncoderSample:
      return f.template operator()<EncoderSample>();
    case MessageKind::kPose:
      return f.template operator()<Pose>();
    case MessageKind::kGroundTruth:
      return f.template operator()<GroundTruth>();
    case MessageKind::kReferenceSample:
      return f.template operator()<ReferenceSample>();
    case MessageKind::kControlState:
      return f.template operator()<ControlState>();
    case MessageKind::kTask:
      return f.template operator()<Task>();
    case MessageKind::kTaskStatus:
      return f.template operator()<TaskStatus>();
    case MessageKind::kClock:
      return f.template operator()<Clock>();
    case MessageKind::kRobotStatus:
      return f.template operator()<RobotStatus>();
  }
  throw std::invalid_argument("unknown message kind");
}

}  // namespace wmr::bus
