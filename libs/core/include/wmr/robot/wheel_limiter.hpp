#pragma once
/// @file The robot side's wheel rate limiter (issue 12, docs/SECURITY.md): per wheel, the
/// change of the commanded speed is held to |acceleration| ≤ max_accel_radps2 and the change of
/// that acceleration between two periods to |jerk| ≤ max_jerk_radps3, as ros2_control's
/// diff-drive SpeedLimiter does for its (v, ω). It sits in robot::RobotCore between the command
/// guard and the driver: whatever the network sends, the boards never see a −20 → +20 rad/s step
/// in one period. A command within both limits passes unchanged (bit for bit: the defaults do
/// not act on the paper's experiments, docs/SECURITY.md "Robot-side limits"); a limited one
/// moves towards its target as fast as the limits allow, and no faster than it can still come
/// to rest at the target without breaking the jerk limit (no overshoot of a held target).
/// Safety stops (emergency stop, watchdog) bypass it: a stop is applied at once and the limiter
/// restarts from rest (reset()).

#include <cstdint>

#include "wmr/kinematics/types.hpp"

namespace wmr::robot {

/// The defaults do not act on any of the paper's experiments (docs/SECURITY.md, "Robot-side
/// limits": at T_s = 50 ms the largest commanded are 60.4 rad/s² and 1241 rad/s³, forward
/// parking with smooth_tv on the ideal robot; at T_s = 5 ms the matched eight's start from rest
/// is 225 rad/s² and 45 000 rad/s³), and a −20 → +20 rad/s step takes 3 periods at 50 ms.
/// The jerk limit is off by default: one that leaves the start from rest alone at 5 ms would
/// never bind at 50 ms; set it for a real robot (e.g. 4000 rad/s³, 3× the 50 ms maximum).
struct WheelLimiterConfig {
  /// Largest |dω/dt| of a wheel command, rad/s² (0: no acceleration limit).
  double max_accel_radps2 = 300.0;
  /// Largest |d²ω/dt²| of a wheel command, rad/s³ (0: no jerk limit).
  double max_jerk_radps3 = 0.0;
  /// @throws std::invalid_argument naming the bad value and the rule.
  void validate() const;
};

/// The largest rates seen, rad/s² and rad/s³ (for measuring what a run commands).
struct WheelRatePeaks {
  double accel_radps2 = 0.0;
  double jerk_radps3 = 0.0;
};

class WheelLimiter {
 public:
  /// @throws std::invalid_argument if `config` is invalid or `period_s` is not > 0.
  WheelLimiter(const WheelLimiterConfig& config, double period_s);

  /// The command to hand the driver for this period, given the guard's command `target` (the
  /// accepted one, or the held one). Call once a period. Does not allocate or throw.
  WheelSpeeds apply(const WheelSpeeds& target);

  /// The wheels were set to `now` outside the limiter (a safety stop): continue from there, at
  /// rest.
  void reset(const WheelSpeeds& now = {});

  /// True if the last apply() changed the command.
  [[nodiscard]] bool acted() const { return acted_; }
  /// Periods in which apply() changed the command.
  [[nodiscard]] std::uint64_t count() const { return count_; }
  /// The largest rates of the targets as they came (before limiting), per period.
  [[nodiscard]] const WheelRatePeaks& target_peaks() const { return peaks_; }
  [[nodiscard]] const WheelLimiterConfig& config() const { return config_; }

 private:
  struct Wheel {
    double out = 0.0;     ///< the last command handed out, rad/s
    double rate = 0.0;    ///< its change over the last period, rad/s²
    double target = 0.0;  ///< the last target, rad/s
    double target_rate = 0.0;
  };
  double step(Wheel& w, double target);
  void measure(Wheel& w, double target);

  WheelLimiterConfig config_;
  double dt_;
  Wheel right_;
  Wheel left_;
  bool acted_ = false;
  std::uint64_t count_ = 0;
  WheelRatePeaks peaks_;
};

}  // namespace wmr::robot
