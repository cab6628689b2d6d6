#pragma once
/// @file The dynamic compensator (5.15) of Sec. 5.4, shared by `dfl` and `dfl_posture`, which
/// only compute u (their PD):  v = ξ,  ω = (u2 cos θ − u1 sin θ) / ξ,  ξ̇ = u1 cos θ + u2 sin θ.
///
/// Step k: begin() advances ξ to ξ_k over the time since step k−1 (its dt, or
/// LawInput::elapsed_s after lost reports) as that step scheduled; command() gives (v, ω) for u
/// held over dt and schedules the next advance. DflStep: kEuler, ω of (5.15) and ξ += h ξ̇;
/// kVelocityChain, (ẋ, ẏ) = ξ (cos θ, sin θ) advanced exactly, (ẋ, ẏ) + u h, ξ = ±‖·‖ with the sign
/// kept and ω the heading change to it over dt (no division by ξ). DflThreshold below xi_min:
/// kReset, the law sets ξ = ±xi_min when |ξ| < xi_min or ξ crossed 0 (below_threshold(),
/// reset_to()); kCreep, when ‖(ẋ, ẏ) + u τ‖ < xi_min, τ = creep_horizon_s, ω = 0 and ξ += h ξ̇
/// (it may pass 0). τ is fixed, not the period: at rest a y error is steered for
/// |y| >= xi_min / (kp2 τ) whatever the period.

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
  enum class Advance : std::uint8_t { kNone, kRate, kChain };  ///< what command() scheduled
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
