#pragma once
/// @file Posture stabilisation by dynamic feedback linearisation, Theorem 6.4, after Oriolo,
/// De Luca and Vendittelli [14].
///
/// The compensator (5.15) with a PD on the Cartesian error in the goal frame:
///
///   ξ̇ = u1 cos θ + u2 sin θ,   v = ξ,   ω = (u2 cos θ − u1 sin θ) / ξ     (5.15)
///   u1 = −kp1 x − kd1 ẋ,   u2 = −kp2 y − kd2 ẏ,   (ẋ, ẏ) = ξ (cos θ, sin θ)   (6.12), (5.16)
///
/// so that ẍ = u1, ÿ = u2 (5.17). Theorem 6.4: exponential convergence to the goal from any
/// q(0) ∉ Q* = {x = 0, cos θ >= 0} ∪ {y = 0, cos θ = −1}, with no motion inversion, if
///   A1: kd1² − 4 kp1 = kd2² − 4 kp2 > 0 (6.13),   kd2 − kd1 > 2 sqrt(kd2² − 4 kp2) (6.14),
///   A2: ξ(0) < 0 in Q^r (x >= 0), ξ(0) > 0 in Q^l (x < 0), and ξ(0) not the value (6.15).
/// From Q* a via point is needed (Sec. 6.4): reset() refuses such a start and says so.
///
/// Decisions:
/// - (6.13) equality is enforced (relative tolerance 1e-6). The paper's remark says it is only
///   needed for the closed form (6.15), but reset() relies on exactly that closed form to refuse
///   a forbidden ξ(0): without it a forbidden ξ(0) could not be refused.
/// - (6.15) as printed, ξ(0) = 2 (kp1 x sin θ − kp2 y cos θ) / (kd2 − kd1), is missing a factor:
///   with equal discriminants both velocities ẋ, ẏ vanish at the same t̄ > 0 iff
///     ξ(0) sin θ(0) cos θ(0) = 2 (kp1 x(0) sin θ(0) − kp2 y(0) cos θ(0)) / (kd2 − kd1)
///   (the proof's own root has the denominator (1 − α) sin θ(0) cos θ(0)). That corrected value is
///   refused, and only when ξ would vanish at a t̄ > 0 (dfl_forbidden_xi0). A test integrates
///   (5.17) from both values: the corrected one gives ξ(t̄) = 0, the printed one does not.
/// - A2 is not sufficient near Q*: if |ξ(0)| cos θ(0) >= |λ1f| |x(0)|, with λ1f = the fast root
///   of s² + kd1 s + kp1, the slow mode of x(t) has the wrong sign, x changes sign, and the robot
///   reaches the goal with θ = π (Q* is the limit x(0) → 0 of this). reset() refuses such a ξ(0)
///   too, unless refuse_wrong_approach = 0 (the paper's A2 only); a test shows the θ = π arrival.
/// - Discretisation: DflCompensator (wmr/control/dfl_compensator.hpp) with kVelocityChain: no
///   division by ξ, the direction of motion kept (as the theorem proves for the continuous loop),
///   (5.15) to first order in dt (tested), so kSingular is never returned. Euler on (5.15) with
///   50 ms steps was seen in simulation to invert the motion twice from (0.5, 0.3, −2.5) and to
///   ask up to twice the ω.
/// - ξ → 0 at the goal, where ω of (5.15) is 0/0 (the theorem: ω → 0): kCreep, xi_min_mps = 1 mm/s
///   (under SuperMARIO's v_m ≈ 7.8 mm/s). A residual error behind the robot (an overshoot from
///   actuator lag) is taken out by a sub-mm/s backup, not a turn on the spot by up to π (seen
///   with the supermario profile: the robot turned to θ = −π/2 and stayed there). At rest near
///   θ = 0, ξ settles at −kp1 x / kd1, so the law steers again only for |x| > kd1 xi_min / kp1 =
///   1.5 mm or |y| > xi_min / (kp2 creep_horizon_s) = 1.7 mm: inside the terminal bounds at any
///   period (tested at 10 ms; testing one period ahead left |y| < 8.3 mm at 10 ms).
/// - The proof orders the roots λ11 < λ12 < λ21 < λ22 < 0 (x roots first); (6.14) and the
///   paper's gains (x: −2, −1; y: −4, −3) make the y roots the faster ones, as the proof's
///   "y approaches zero faster than x" needs. (6.14) is read that way; the printed order is not
///   used.
/// - A start at the goal (|x|, |y| <= qstar_tol_m, |θ| <= qstar_tol_rad) is not in Q* for this
///   law: it holds a zero command until the next reset.
/// - xi0_mps (the paper's v_max = 0.3 m/s) is |ξ(0)| when LawStart::xi0 is not given; its sign
///   then follows A2.
/// Internals: error = (x, y, θ) in the goal frame; xi = ξ used for this step's v; phase = 0.

#include <array>
#include <optional>
#include <string_view>

#include "wmr/control/dfl_compensator.hpp"
#include "wmr/control/law_base.hpp"

namespace wmr::control {

struct DflPostureParams {
  double kp1 = 2.0;                    ///< 1/s², > 0: PD on x (6.12)
  double kd1 = 3.0;                    ///< 1/s, > 0
  double kp2 = 12.0;                   ///< 1/s², > 0: PD on y (6.12)
  double kd2 = 7.0;                    ///< 1/s, > 0
  double xi0_mps = 0.3;                ///< m/s, > 0: |ξ(0)| when LawStart::xi0 is not given
  double qstar_tol_m = 1e-3;           ///< m, > 0: |x| or |y| this small counts as 0 for Q*
  double qstar_tol_rad = 1e-3;         ///< rad, > 0: angular tolerance of the Q* conditions
  double xi0_tol_mps = 1e-3;           ///< m/s, > 0: ξ(0) this close to (6.15) is refused
  double xi_min_mps = 1e-3;            ///< m/s, > 0: below it the robot creeps, ω = 0
  double creep_horizon_s = 0.05;       ///< s, > 0: look-ahead of the creep test
  double refuse_wrong_approach = 1.0;  ///< 1: refuse a ξ(0) that reaches the goal with θ = π

  static constexpr std::array<Field<DflPostureParams>, 11> fields() {
    return {{{"kp1", &DflPostureParams::kp1, "1/s^2", "P gain on x (6.12)"},
             {"kd1", &DflPostureParams::kd1, "1/s", "D gain on x (6.12)"},
             {"kp2", &DflPostureParams::kp2, "1/s^2", "P gain on y (6.12)"},
             {"kd2", &DflPostureParams::kd2, "1/s", "D gain on y (6.12)"},
             {"xi0_mps", &DflPostureParams::xi0_mps, "m/s",
              "|xi(0)| when the task gives none; sign by A2 (Theorem 6.4)"},
             {"qstar_tol_m", &DflPostureParams::qstar_tol_m, "m",
              "|x| or |y| below it counts as 0 in Q* (Sec. 6.4)"},
             {"qstar_tol_rad", &DflPostureParams::qstar_tol_rad, "rad",
              "angular tolerance of cos(theta) >= 0 and cos(theta) = -1 in Q*"},
             {"xi0_tol_mps", &DflPostureParams::xi0_tol_mps, "m/s",
              "xi(0) within this of the forbidden value (6.15) is refused"},
             {"xi_min_mps", &DflPostureParams::xi_min_mps, "m/s",
              "below this |xi| the heading is not steered (omega = 0) and xi follows (5.15)"},
             {"creep_horizon_s", &DflPostureParams::creep_horizon_s, "s",
              "the creep test looks this far ahead: |y| >= xi_min / (kp2 creep_horizon_s) is "
              "corrected at any period"},
             {"refuse_wrong_approach", &DflPostureParams::refuse_wrong_approach, "0/1",
              "1: refuse an xi(0) with which x changes sign and theta -> pi", Rule::kFlag}}};
  }
  /// @throws std::invalid_argument for a field that breaks its rule (check_fields()) or gains
  ///         that break (6.13)–(6.14).
  void validate() const;
};

/// Roots fast < slow < 0 of s² + kd s + kp (1/s). @pre kd² > 4 kp, kp > 0, kd > 0.
struct DflChainRoots {
  double fast = 0.0;
  double slow = 0.0;
};
DflChainRoots dfl_chain_roots(double kp, double kd);

/// The forbidden ξ(0) of (6.15) (corrected, see the file comment) for the start `e0` (goal
/// frame), with the time t̄ > 0 at which ξ would vanish; none when no ξ(0) makes ξ vanish at a
/// t > 0 (in particular when sin θ(0) cos θ(0) = 0). @pre params valid.
struct DflForbiddenXi0 {
  double xi0_mps = 0.0;
  double t_s = 0.0;
};
std::optional<DflForbiddenXi0> dfl_forbidden_xi0(const DflPostureParams& params, const Pose2& e0);

class DflPosture final : public LawBase<DflPosture, DflPostureParams> {
 public:
  static constexpr std::string_view kName = "dfl_posture";
  static constexpr LawKind kKind = LawKind::kPosture;
  using LawBase::LawBase;

  /// ξ (m/s) for the next step, if it comes one dt after the last.
  [[nodiscard]] double xi_mps() const { return compensator_.next_xi(); }

 private:
  /// Sets ξ(0) from start.xi0 or the rule A2.
  /// @throws std::invalid_argument (naming the values and the rule) for a non-finite start, a
  ///         start in Q* (use a via point, Sec. 6.4), a ξ(0) of the wrong sign for the region
  ///         (A2), the forbidden ξ(0) (6.15), or, with refuse_wrong_approach, a ξ(0) that would
  ///         reach the goal with θ = π.
  void on_reset(const LawStart& start) override;
  LawOutput on_step(const LawInput& in) noexcept override;

  DflCompensator compensator_{{DflStep::kVelocityChain, DflThreshold::kCreep, params().xi_min_mps,
                               params().creep_horizon_s}};
  bool hold_ = false;  ///< started at the goal: zero command
};

}  // namespace wmr::control
