#include "test_support.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace wmr::bus::test {

std::string backend_under_test() {
  const char* env = std::getenv("WMR_BACKEND");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string("fastdds");
}

std::uint32_t suite_domain(Domain d) {
  return static_cast<std::uint32_t>(d) +
         (backend_under_test() == "cyclonedds" ? kCycloneOffset : 0);
}

ParticipantOptions options(std::uint32_t domain, const std::string& backend) {
  ParticipantOptions o;
  o.backend = backend;
  o.domain_id = domain;
  o.name = "wmr_bus_test";
  return o;
}

bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return pred();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

TempFile::TempFile(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("wmr_bus_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  path_ = (dir / name).string();
  std::ofstream(path_) << text;
}

TempFile::~TempFile() {
  std::error_code ec;
  const auto dir = std::filesystem::path(path_).parent_path();
  std::filesystem::remove(path_, ec);
  std::filesystem::remove(dir, ec);  // only if empty
}

namespace {
double d(int i, int field) {
  return 0.125 * field + 1000.0 * i + 0.0001 * field * field;
}
std::uint32_t u(int i, int field) {
  return static_cast<std::uint32_t>(100 * i + field);
}
std::int64_t stamp(int i) {
  return 1'700'000'000'123'456'789LL + 50'000'000LL * i;
}
/// Above 2^32 (field << 40), so that a counter cut to 32 bits is seen.
std::uint64_t u64(int i, int field) {
  return (static_cast<std::uint64_t>(field) << 40) + 1000u * static_cast<std::uint64_t>(i) +
         static_cast<std::uint64_t>(field);
}
}  // namespace

template <>
WheelCommand make_sample<WheelCommand>(int i) {
  WheelCommand m;
  m.robot = "mario";
  m.seq = u(i, 1);
  m.stamp_ns = stamp(i);
  m.omega_right = d(i, 3);
  m.omega_left = -d(i, 4);
  return m;
}

template <>
EncoderSample make_sample<EncoderSample>(int i) {
  EncoderSample m;
  m.robot = "mario";
  m.seq = u(i, 1);
  m.stamp_ns = stamp(i);
  m.dphi_right = d(i, 3);
  m.dphi_left = -d(i, 4);
  m.ticks_right = static_cast<std::uint16_t>(65530 + i);  // wraps
  m.ticks_left = static_cast<std::uint16_t>(1234 + 7 * i);
  return m;
}

template <>
Pose make_sample<Pose>(int i) {
  Pose m;
  m.robot = "mario";
  m.seq = u(i, 1);
  m.stamp_ns = stamp(i);
  m.x = d(i, 3);
  m.y = -d(i, 4);
  m.theta = 0.5 + 0.01 * i;
  m.v = d(i, 6);
  m.omega = -d(i, 7);
  return m;
}

template <>
GroundTruth make_sample<GroundTruth>(int i) {
  GroundTruth m;
  m.robot = "luigi";
  m.seq = u(i, 1);
  m.stamp_ns = stamp(i);
  m.x = d(i, 3);
  m.y = -d(i, 4);
  m.theta = -0.5 - 0.01 * i;
  m.v = d(i, 6);
  m.omega = -d(i, 7);
  return m;
}

template <>
ReferenceSample make_sample<ReferenceSample>(int i) {
  ReferenceSample m;
  m.robot = "mario";
  m.seq = u(i, 1);
  m.stamp_ns = stamp(i);
  m.task_id = u(i, 3);
  m.step = u(i, 4);
  m.t = 0.05 * i;
  m.x = d(i, 5);
  m.y = d(i, 6);
  m.theta = d(i, 7);
  m.v = d(i, 8);
  m.omega = d(i, 9);
  m.x_dot = d(i, 10);
  m.y_dot = d(i, 11);
  m.x_ddot = d(i, 12);
  m.y_ddot = d(i, 13);
  return m;
}

template <>
ControlState make_sample<ControlState>(int i) {
  ControlState m;
  m.robot = "mario";
  m.seq = u(i, 1);
  m.stamp_ns = stamp(i);
  m.task_id = u(i, 3);
  m.law = "dfl_posture";
  m.phase = u(i, 5);
  m.status = static_cast<std::uint8_t>(3);
  m.e1 = d(i, 7);
  m.e2 = d(i, 8);
  m.e3 = d(i, 9);
  m.xi = d(i, 10);
  m.v_nominal = d(i, 11);
  m.omega_nominal = d(i, 12);
  m.v_cmd = d(i, 13);
  m.omega_cmd = d(i, 14);
  m.sigma = 1.0 + d(i, 15);
  m.v_scaled = d(i, 17);
  m.omega_scaled = -d(i, 18);
  m.v_saturated = true;
  m.omega_saturated = true;
  m.task_t = 0.05 * i + 0.01;
  m.ref_x = d(i, 19);
  m.ref_y = -d(i, 20);
  m.ref_theta = d(i, 21);
  m.ref_v = d(i, 22);
  m.ref_omega = -d(i, 23);
  m.overruns = u(i, 16);
  return m;
}

template <>
Task make_sample<Task>(int i) {
  Task m;
  m.robot = "mario";
  m.task_id = u(i, 1);
  m.step = u(i, 2);
  m.steps_total = u(i, 10);
  m.start_period = u(i, 11);
  m.label = "park at the origin";
  m.kind = TaskKind::kPosture;
  m.law = "nonsmooth_tv";
  m.params = {{"k1", d(i, 5)}, {"zeta", 0.7}, {"b", -d(i, 6)}};
  m.goal = {d(i, 7), -d(i, 8), 0.25};
  m.trajectory.type = "eight";
  m.trajectory.timing = "smooth_start";
  m.trajectory.params = {{"rate", 10.0}, {"ramp_s", 20.0}, {"amplitude_m", d(i, 9)}};
  m.trajectory.waypoints = {{1.0, 2.0, 0.1}, {-1.0, -2.0, -0.1 * i}};
  m.trajectory.backward = true;
  m.has_xi0 = true;
  m.xi0 = -0.3;
  m.timeout_s = 125.7;
  m.timeout_fails = true;
  m.terminal_bounds = true;
  m.within_distance_m = 0.05 + d(i, 12);
  return m;
}

template <>
TaskStatus make_sample<TaskStatus>(int i) {
  TaskStatus m;
  m.robot = "mario";
  m.source = "controller";
  m.task_id = u(i, 3);
  m.step = u(i, 4);
  m.stamp_ns = stamp(i);
  m.period = u(i, 5);
  m.state = TaskState::kFailed;
  m.progress = 0.25 + 0.01 * i;
  m.message = "forbidden xi(0) = 0 of (6.15)";
  return m;
}

template <>
Clock make_sample<Clock>(int i) {
  Clock m;
  m.seq = u(i, 1);
  m.sim_time_ns = 50'000'000LL * (i + 3);
  m.step = u(i, 3);
  m.measured = true;
  m.unmeasured = {static_cast<std::uint16_t>(i + 1), 999};
  return m;
}

template <>
RobotStatus make_sample<RobotStatus>(int i) {
  RobotStatus m;
  m.robot = "mario";
  m.seq = u(i, 1);
  m.stamp_ns = stamp(i);
  m.period = u(i, 3);
  m.driver = "serial";
  m.device = "/dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A9K3L2QX-if00-port0";
  m.link_state = kLinkDown;
  m.link_reason = "/dev/ttyUSB0: no encoder frame for " + std::to_string(i + 5) + " periods";
  m.accepted = u64(i, 8);
  m.non_finite = u64(i, 9);
  m.out_of_range = u64(i, 10);
  m.out_of_sequence = u64(i, 11);
  m.stale = u64(i, 12);
  m.watchdog_stops = u64(i, 13);
  m.estopped = u64(i, 27);
  m.limited = u64(i, 28);
  m.estop_engaged = true;
  m.estop_period = u(i, 29);
  m.estop_seq = u(i, 30);
  m.estop_source = "estop@bench-" + std::to_string(i);
  m.frames_rx = u64(i, 14);
  m.frames_tx = u64(i, 15);
  m.bytes_rx = u64(i, 16);
  m.bytes_tx = u64(i, 17);
  m.crc_errors = u64(i, 18);
  m.bad_frames = u64(i, 19);
  m.resyncs = u64(i, 20);
  m.seq_gaps = u64(i, 21);
  m.duplicates = u64(i, 22);
  m.frames_lost = u64(i, 23);
  m.superseded = u64(i, 24);
  m.link_downs = u64(i, 25);
  m.reconnects = 0x8000'0000'0000'0000ULL + u64(i, 26);  // the top bit: unsigned end to end
  return m;
}

template <>
EmergencyStop make_sample<EmergencyStop>(int i) {
  EmergencyStop m;
  m.robot = "mario";
  m.engaged = true;
  m.seq = u(i, 1);
  m.stamp_ns = stamp(i);
  m.source = "estop@operator-" + std::to_string(i);
  m.reason = "person in the arena (" + std::to_string(i) + ")";
  return m;
}

}  // namespace wmr::bus::test
