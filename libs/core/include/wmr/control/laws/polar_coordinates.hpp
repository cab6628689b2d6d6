#pragma once
/// @file Posture stabilisation in polar coordinates, (6.10)–(6.11), after Aicardi et al. [1].
///
/// With (ρ, γ, δ) of (6.10) for the posture in the goal frame (wmr/kinematics/polar.hpp):
///
///   v = k1 ρ cos γ
///   ω = k2 γ + k1 (sin γ cos γ / γ) (γ + k3 δ)                           (6.11)
///
/// Theorem 6.3 (k1, k2 > 0): V = ½ (ρ² + γ² + k3 δ²) has V̇ = −k1 cos²γ ρ² − k2 γ² <= 0 and the
/// closed loop converges globally to (ρ, γ, δ) = 0. V is a Lyapunov function only for k3 > 0,
/// which is therefore required too. The final approach is always forward, after at most one
/// backup maneuver; the behaviour is discontinuous in the start on the positive x axis (Sec. 6.3).
///
/// Decisions (the angles are undefined at ρ = 0, where the paper says to retain "the values
/// assumed in the final approaching phase"):
/// - Below rho_min_m the goal bearing δ is retained (the last one seen with ρ >= rho_min_m; 0 if
///   none, i.e. the goal axis) and γ = δ − θ follows the measured orientation (RetainedPolar).
///   Retaining γ as well would freeze ω = k2 γ + ... and make the robot spin.
/// - Below rho_min_m the law commands (v, ω) = (0, k2 γ): the robot stops translating and turns
///   to the retained bearing. Keeping v = k1 ρ cos γ with a frozen bearing drives the robot past
///   the goal (it no longer steers towards it), out beyond rho_min_m, where the real bearing is
///   about π away: a turn at ~k2 π rad/s and a motion inversion, repeated forever (seen in
///   simulation). With v = 0, ρ and δ are constant, the ω-term that cancels (sin γ / ρ) v in γ̇
///   has nothing to cancel, and V̇ = −k2 γ² <= 0 still holds. The residual errors are ρ < rho_min_m
///   and θ → δ_retained, which is of the order of ρ on the final approach.
/// Internals: error = (ρ, γ, δ) as used; xi = 0; phase = 1 while the angles are retained, else 0.

#include <array>
#include <string_view>

#include "wmr/control/law_base.hpp"
#include "wmr/kinematics/polar.hpp"

namespace wmr::control {

struct PolarCoordinatesParams {
  double k1 = 1.0;          ///< 1/s, > 0 (6.11)
  double k2 = 3.0;          ///< 1/s, > 0 (6.11)
  double k3 = 2.0;          ///< -, > 0: weight of δ in V (Theorem 6.3)
  double rho_min_m = 1e-4;  ///< m, > 0: below it the goal bearing is retained, v = 0

  static constexpr std::array<Field<PolarCoordinatesParams>, 4> fields() {
    return {{{"k1", &PolarCoordinatesParams::k1, "1/s", "gain k1 > 0 on rho (6.11)"},
             {"k2", &PolarCoordinatesParams::k2, "1/s", "gain k2 > 0 on gamma (6.11)"},
             {"k3", &PolarCoordinatesParams::k3, "-",
              "gain k3 > 0 on delta (6.11); V = (rho^2 + gamma^2 + k3 delta^2)/2 (Theorem 6.3)"},
             {"rho_min_m", &PolarCoordinatesParams::rho_min_m, "m",
              "below this distance the goal bearing is retained and v = 0 (Sec. 6.3)"}}};
  }
};

class PolarCoordinates final : public LawBase<PolarCoordinates, PolarCoordinatesParams> {
 public:
  static constexpr std::string_view kName = "polar";
  static constexpr LawKind kKind = LawKind::kPosture;
  using LawBase::LawBase;

 private:
  /// Forgets the retained bearing.
  void on_reset(const LawStart& /*start*/) override { polar_.reset(); }
  LawOutput on_step(const LawInput& in) noexcept override;

  kinematics::RetainedPolar polar_{params().rho_min_m};
};

}  // namespace wmr::control
