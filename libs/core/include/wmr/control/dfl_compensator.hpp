#pragma once
/// @file The dynamic compensator (5.15) of dynamic feedback linearisation, Sec. 5.4, as both DFL
/// laws use it (`dfl` tracking, `dfl_posture`): the state ξ, the map from the Cartesian
/// accelerations (u1, u2) of (5.17) to (v, ω), the advance of ξ over the time that really
/// elapsed, and what happens near the singularity ξ = 0. The laws only compute u (their PD).
///
///   v = ξ,   ω = (u2 cos θ − u1 sin θ) / ξ,   ξ̇ = u1 cos θ + u2 sin θ                (5.15)
///
/// One step, k: begin() advances ξ_{k−1} to ξ_k over the time since step k−1 (the hold that step
/// planned, or LawInput::elapsed_s when reports were lost) by the rule that step scheduled; the
/// law computes u from ξ_k; command() gives (v, ω) held over dt and schedules the advance to
/// ξ_{k+1}. Two discretisations (DflStep):
/// - kEuler: ω as (5.15) and ξ_{k+1} = ξ_k + h ξ̇_k (explicit Euler over the elapsed h).
/// - kVelocityChain: the velocity (ẋ, ẏ) = ξ (cos θ, sin θ) of (5.16) advances exactly under u,
///   (ẋ, ẏ) + u h; ξ_{k+1} = ±‖(ẋ, ẏ) + u h‖ with the sign of ξ_k, and ω turns the heading to
///   that velocity over dt. No division by ξ; the direction of motion is kept.
/// and two rules below the threshold xi_min (DflThreshold):
/// - kReset: the law resets ξ to ±xi_min before using it when |ξ| < xi_min or ξ crossed 0 since
///   the previous step (below_threshold(), reset_to()); ξ is never below xi_min in (5.15).
/// - kCreep: when the velocity the chain would reach creep_horizon_s ahead,
///   ‖(ẋ, ẏ) + u τ‖, is below xi_min, the heading is not steered (ω = 0) and ξ follows ξ̇ by
///   Euler, so it may pass through 0. The test looks a fixed τ ahead, not one period: a y error
///   at rest asks for ‖u τ‖ = kp2 |y| τ, so it is corrected for |y| >= xi_min / (kp2 τ) whatever
///   the period (with dt in place of τ that bound grows as the period shrinks).

#include <cstdint>
#include <optional>

#include "wmr/kinematics/types.hpp"

namespace wmr::control {

enum class DflStep : std::uint8_t { kEuler, kVelocityChain };
enum class DflThreshold : std::uint8_t { kReset, kCreep };

struct DflCompensatorConfig {
  DflStep step = DflStep::kEuler;
  DflThreshold threshold = DflThreshold::kReset;
  double xi_min_mps = 0.02;       ///< m/s, > 0: the threshold of either rule
  double creep_horizon_s = 0.05;  ///< s, > 0: look-ahead τ of the kCreep test
};

class DflCompensator {
 public:
  /// @pre config.xi_min_mps > 0 and config.creep_horizon_s > 0 (the laws validate their params).
  explicit DflCompensator(const DflCompensatorConfig& config) : config_(config) {}

  /// ξ(0) = xi0_mps; nothing scheduled, no previous step, no resets counted.
  void reset(double xi0_mps);

  /// Starts a step: advances ξ over `elapsed_s` (none: the dt of the previous command()) by the
  /// rule the previous command() scheduled, and returns ξ_k. Nothing scheduled: ξ unchanged.
  double begin(std::optional<double> elapsed_s) noexcept;

  /// kReset: |ξ_k| < xi_min, or ξ changed sign since the ξ the previous step used.
  [[nodiscard]] bool below_threshold() const noexcept;
  /// ξ_k = direction · xi_min (direction ±1), counted in resets().
  void reset_to(double direction) noexcept;

  /// (v, ω) for the accelerations (u1, u2) of (5.17) at heading θ (in the frame of u), held over
  /// dt, and schedules the advance to ξ_{k+1}. None (nothing scheduled, ξ stays ξ_k) when ω or
  /// ξ_{k+1} is not finite, e.g. ξ_k = 0 with kEuler.
  [[nodiscard]] std::optional<Twist2> command(double u1, double u2, double theta,
                                              double dt) noexcept;

  /// ξ_k, m/s: the ξ of this step's v (after begin()).
  [[nodiscard]] double xi() const { return xi_; }
  /// ξ (m/s) the next step will use if it comes one dt after the last command().
  [[nodiscard]] double next_xi() const { return advanced(dt_); }
  /// The ξ the previous step used (0 before the first step).
  [[nodiscard]] double previous_xi() const { return xi_prev_; }
  [[nodiscard]] std::uint32_t resets() const { return resets_; }

 private:
  /// What command() scheduled: ξ_{k+1} as a function of the elapsed time h.
  enum class Advance : std::uint8_t { kNone, kRate, kChain };
  [[nodiscard]] double advanced(double h) const noexcept;

  DflCompensatorConfig config_;
  double xi_ = 0.0;       ///< ξ_k
  double xi_prev_ = 0.0;  ///< ξ used by the previous step
  std::uint32_t resets_ = 0;
  Advance advance_ = Advance::kNone;
  double dt_ = 0.0;    ///< planned hold of the last command
  double rate_ = 0.0;  ///< kRate: ξ̇_k
  double x_dot_ = 0.0, y_dot_ = 0.0, u1_ = 0.0, u2_ = 0.0, sign_ = 1.0;  ///< kChain
};

}  // namespace wmr::control
