#pragma once
/// @file Nonsmooth time-varying posture stabilisation on the chained form, (6.4)–(6.9), after
/// Sørdalen and Egeland [32].
///
/// On the chained form (3.9) of the posture in the goal frame, with the state sampled at
/// t_h = hT and held over [t_h, t_{h+1}):
///
///   u1 = k(z(t_h)) f(t)                                                 (6.4)
///   f(t) = (1 − cos ωt) / 2,   ω = 2π / T                                (6.5)
///   k(z(t_h)) = −β [z1(t_h) + sgn(z1(t_h)) γ(‖z23(t_h)‖)],  sgn(0) = 1    (6.6)
///   β = 1 / ∫ f over a period = 2 / T,   γ(‖z23‖) = κ ‖z23‖^(1/2)
///   u2 = −(λ2 + λ3 f³) z2 − λ3 (λ2 f² + 2 f ḟ) z3 / k(z(t_h))             (6.9)
///
/// and (v, ω) = (u2 + z3 u1, u1) by (3.8); κ, λ2, λ3, T > 0.
/// Theorem 6.2: z = 0 is K-exponentially stable, ‖z(t)‖ <= h_z(‖z(0)‖, T) e^(−λ_z t). The paper
/// finds the convergence "somewhat improved but still quite slow" (Figs. 6.5–6.8).
///
/// Decisions:
/// - Sign of u1. (6.4) reads u1 = k f, the summary (6.9) u1 = −k f. Over one period
///   z1(t_{h+1}) = z1(t_h) ± k / β: with u1 = +k f this is −sgn(z1(t_h)) γ(‖z23(t_h)‖), which
///   goes to 0 with z23 (the design); with −k f it is 2 z1(t_h) + sgn(z1) γ, which diverges.
///   z2^d = −λ3 f³ z3 / u1 = −λ3 f² z3 / k of (6.8) and the u2 of (6.9) are also derived from
///   u1 = +k f. So u1 = +k f; the minus sign in (6.9) is a typo. Tests check both claims.
/// - |k| = β (|z1(t_h)| + γ(‖z23(t_h)‖)), so k = 0 only when z(t_h) = 0 (the goal): then u1 = 0
///   and the z3/k term is dropped, so the command at the goal is zero (and finite everywhere).
/// - t_h are the multiples of T in task time (in.t); the state is sampled at the first step of
///   each interval, h = floor(t / T) (with a 1e-9 margin so that t = hT computed in floating
///   point samples at hT).
/// Internals: error = (z1, z2, z3) at this step; xi = 0; phase = h, the sampling interval.

#include <array>
#include <string_view>

#include "wmr/control/law_base.hpp"
#include "wmr/kinematics/chained_form.hpp"

namespace wmr::control {

struct NonsmoothTimeVaryingParams {
  double period_s = 6.0;  ///< T > 0, s: sampling interval and period of f (6.4)–(6.5)
  double kappa = 0.8;     ///< κ > 0, rad/m^(1/2): γ(‖z23‖) = κ ‖z23‖^(1/2) (6.6)
  double lambda2 = 0.4;   ///< λ2 > 0, 1/s: convergence of z2 to z2^d (6.9)
  double lambda3 = 0.4;   ///< λ3 > 0, 1/s: convergence of z3 (6.8)

  static constexpr std::array<Field<NonsmoothTimeVaryingParams>, 4> fields() {
    return {{{"period_s", &NonsmoothTimeVaryingParams::period_s, "s",
              "sampling interval T > 0 of z(t_h) and period of f (6.4)-(6.5)"},
             {"kappa", &NonsmoothTimeVaryingParams::kappa, "rad/m^0.5",
              "kappa > 0 in gamma(|z23|) = kappa |z23|^(1/2) (6.6)"},
             {"lambda2", &NonsmoothTimeVaryingParams::lambda2, "1/s",
              "lambda2 > 0, rate of z2 -> z2^d (6.9)"},
             {"lambda3", &NonsmoothTimeVaryingParams::lambda3, "1/s",
              "lambda3 > 0, rate of z3 -> 0 (6.8)"}}};
  }
};

/// k(z(t_h)) of (6.6), rad/s.
double nonsmooth_sampled_gain(const kinematics::ChainedState& z_h,
                              const NonsmoothTimeVaryingParams& p);

class NonsmoothTimeVarying final
    : public LawBase<NonsmoothTimeVarying, NonsmoothTimeVaryingParams> {
 public:
  static constexpr std::string_view kName = "nonsmooth_tv";
  static constexpr LawKind kKind = LawKind::kPosture;
  using LawBase::LawBase;
  /// k(z(t_h)) of the current interval (rad/s).
  [[nodiscard]] double sampled_gain() const { return k_; }

 private:
  /// Forgets the sampled state: the first step samples z.
  void on_reset(const LawStart& /*start*/) override {
    h_ = -1.0;
    k_ = 0.0;
  }
  LawOutput on_step(const LawInput& in) noexcept override;

  double h_ = -1.0;  ///< current sampling interval; −1: none sampled since reset
  double k_ = 0.0;
};

}  // namespace wmr::control
