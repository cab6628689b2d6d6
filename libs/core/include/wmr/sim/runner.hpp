#pragma once
/// @file The in-process runner: the loop of Fig. 4.2 in one process with no network — planner
/// (reference), controller (law + command path), radio link, robot emulator (10 inner steps of
/// T_c per T_s), odometry feeding the controller. It is the reference a distributed lockstep run
/// must reproduce bit for bit.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/control/controller.hpp"
#include "wmr/link/radio_link.hpp"
#include "wmr/odometry/odometry.hpp"
#include "wmr/robot/emulator.hpp"
#include "wmr/robot/robot_core.hpp"
#include "wmr/sim/scenario.hpp"

namespace wmr::sim {

struct RunConfig {
  std::string profile = "ideal";
  double period_s = 0.05;  ///< T_s of the high-level loop
  robot::EmulatorConfig robot;
  odometry::OdometryConfig odometry;
  control::CommandPathConfig command_path;
  /// The radio, robot → server (encoder frames) and server → robot (command frames); none = ideal.
  std::optional<link::RadioLinkConfig> uplink;
  std::optional<link::RadioLinkConfig> downlink;
  std::size_t encoder_frame_bytes = 10;
  std::size_t command_frame_bytes = 8;
  /// Robot-side watchdog: wheels stop when no command arrived for this many periods.
  int watchdog_periods = 3;
  /// Robot-side wheel acceleration and jerk limits (robot::WheelLimiter, docs/SECURITY.md).
  robot::WheelLimiterConfig wheel_limits;
  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// The radio can carry the period: each direction's frame fits in one period (report uplink,
/// command downlink: at 4800 bit/s 8N1 the 10-byte report needs 20.8 ms, the 8-byte command
/// 16.7 ms), and a report plus its command (frames and extra latency) arrive within the robot's
/// command age limit (CommandGuardConfig::max_age_periods): otherwise every command would be
/// refused as stale and the robot would never move. No radio: nothing to check.
/// @throws std::invalid_argument naming the period, the frame, its time and the bit rate.
void check_link_budget(const RunConfig& config);

/// The robot side of `config`, as the robot process builds it.
robot::RobotCoreConfig robot_config(const RunConfig& config);

/// The configuration of a named profile (`ideal` or `supermario`), seeded.
/// ideal: exact kinematics, no command filter, exact odometry from the increments, no radio.
/// supermario: the emulated SuperMARIO, command filter, RK2 odometry from the 16-bit counters,
/// the 4800 bit/s radio both ways.
/// @throws std::invalid_argument for an unknown profile.
RunConfig make_run_config(std::string_view profile, std::uint64_t seed = 1);

/// One control period of a run.
struct TraceRow {
  double t = 0.0;             ///< s since the start of the run
  double task_t = 0.0;        ///< s since the start of the current step
  std::uint32_t step = 0;     ///< index of the plan step
  Pose2 truth;                ///< true pose (emulator)
  Pose2 estimate;             ///< odometry
  ReferenceSample reference;  ///< reference (tracking) or goal (posture)
  control::LawOutput law;
  control::ScaledCommand scaled;
  Twist2 sent;           ///< after the filter: the command sent to the robot
  bool measured = true;  ///< false when the encoder frame of this period was lost
};

struct StepOutcome {
  std::string label;
  double t_start = 0.0;
  double t_end = 0.0;
  std::string ended_by;  ///< "time", "timeout", "distance", "terminal_bounds", or "error: ..."
  bool ok = true;        ///< false on a timeout that fails the step, or a step that did not start
};

struct RunMetrics {
  double duration_s = 0.0;
  std::optional<double> mean_ep_m;  ///< tracking: mean ‖e_p‖ (odometry vs reference)
  std::optional<double> max_ep_m;
  std::optional<double> settle_s;  ///< posture: first time after which the bounds hold for good
  int inversions = 0;              ///< sign changes of the sent v
  double path_m = 0.0;             ///< true path length
  double sat_v_s = 0.0;            ///< seconds with v at its bound (σ = |v|/v_max > 1)
  double sat_w_s = 0.0;
  Pose2 final_estimate;
  Pose2 final_truth;
  Pose2 final_error;              ///< posture: final estimate in the goal frame
  double odometry_error_m = 0.0;  ///< ‖truth − estimate‖ at the end
  std::uint64_t frames_lost = 0;  ///< radio frames lost, both directions
};

struct RunResult {
  Plan plan;
  RunConfig config;
  std::vector<TraceRow> trace;
  std::vector<StepOutcome> steps;
  RunMetrics metrics;
  bool ok = true;              ///< every step succeeded
  robot::GuardCounters guard;  ///< the robot's command guard
  /// The largest wheel acceleration and jerk the run commanded (before the limiter).
  robot::WheelRatePeaks wheel_peaks;
};

/// Runs `plan` under `config`. Deterministic: the same inputs give the same result bit for bit.
/// A step that fails — its law refuses to start (e.g. a start in Q*), or it times out where that
/// is a failure — makes ok false; the run stops there unless the step says to continue.
RunResult run(const Plan& plan, const RunConfig& config);

/// The metrics of a trace (also used on recordings of distributed runs).
RunMetrics compute_metrics(const Plan& plan, const std::vector<TraceRow>& trace, double period_s);

}  // namespace wmr::sim
