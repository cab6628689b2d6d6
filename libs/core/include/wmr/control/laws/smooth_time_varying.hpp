#pragma once
/// @file Smooth time-varying posture stabilisation, (6.1)–(6.3), after Samson [26].
///
/// The nonlinear tracking law (5.11)–(5.12) applied to a fictitious reference vehicle that moves
/// along the goal's x axis only (y_d = θ_d = ω_d = 0) and is driven back to the goal:
///
///   v = v_d cos e3 + k1 e1
///   ω = k̄2 v_d (sin e3 / e3) e2 + k3 e3                                 (6.1) with (5.12)
///   ẋ_d = v_d = −k4 x_d + g(e, t),   x_d(0) = 0                          (6.2)
///   g(e, t) = (exp(k5 e2) − 1) / (exp(k5 e2) + 1) · sin t = tanh(k5 e2 / 2) · sin t   (6.3)
///
/// with e = R(θ)(q_d − q) of (5.5), q_d = (x_d, 0, 0), everything in the goal frame, and constant
/// gains k1, k̄2, k3, k4, k5 > 0 (constant, strictly positive k1, k3 are what (6.3) requires).
/// Theorem 6.1: e → 0 and x_d → 0 globally; V = k̄2/2 (e1² + e2²) + e3²/2 of Theorem 5.1 never
/// increases (the moving x_d is a feasible reference: V̇ = −k1 k̄2 e1² − k3 e3²). The paper finds the
/// final convergence extremely slow, with many motion inversions and x within (−1, 1) from the
/// baseline start (−1, −1, 0) (Figs. 6.1–6.4).
///
/// Decisions:
/// - g is evaluated as tanh(k5 e2 / 2) sin t, the same function without the overflow of exp.
///   Its amplitude is 1 m/s and its frequency 1 rad/s (t in s), as written in the paper.
/// - x_d is integrated inside step() by x_d += v_d h with the v_d the previous step used as
///   feedforward and h the time that really elapsed since (one dt, or LawInput::elapsed_s after
///   lost reports): the reference vehicle moves exactly as the robot does under the held command,
///   so e = 0 stays e = 0 (stable for k4 h < 2; 0.05 at the paper's T_s = 50 ms). t is the task
///   time in.t.
/// Internals: error = (e1, e2, e3) of (5.5) as for the nonlinear law; xi = 0 (there is no ξ of
/// (5.15); x_d is in m, not m/s, and is recovered from telemetry as x_d = x + e1 cos θ − e2 sin θ
/// in the goal frame, or read with x_d()); phase = 0.

#include <array>
#include <string_view>

#include "wmr/control/law_base.hpp"

namespace wmr::control {

struct SmoothTimeVaryingParams {
  double k1 = 0.5;     ///< 1/s, > 0: gain on e1 (5.11)
  double k2bar = 2.0;  ///< 1/m², > 0: gain k̄2 on v_d e2 (5.11)
  double k3 = 1.0;     ///< 1/s, > 0: gain on e3 (5.11)
  double k4 = 1.0;     ///< 1/s, > 0: decay of the reference x_d (6.2)
  double k5 = 50.0;    ///< 1/m, > 0: slope of the heating function in e2 (6.3)

  static constexpr std::array<Field<SmoothTimeVaryingParams>, 5> fields() {
    return {{{"k1", &SmoothTimeVaryingParams::k1, "1/s", "gain k1 > 0 on e1 (6.1)"},
             {"k2bar", &SmoothTimeVaryingParams::k2bar, "1/m^2", "gain k2bar > 0 on v_d e2 (6.1)"},
             {"k3", &SmoothTimeVaryingParams::k3, "1/s", "gain k3 > 0 on e3 (6.1)"},
             {"k4", &SmoothTimeVaryingParams::k4, "1/s", "decay k4 > 0 of x_d (6.2)"},
             {"k5", &SmoothTimeVaryingParams::k5, "1/m",
              "slope k5 > 0 of the heating function g (6.3)"}}};
  }
};

/// The heating function (6.3), g = tanh(k5 e2 / 2) sin t, in m/s; finite for every finite input.
double heating_function(double e2, double t, double k5);

class SmoothTimeVarying final : public LawBase<SmoothTimeVarying, SmoothTimeVaryingParams> {
 public:
  static constexpr std::string_view kName = "smooth_tv";
  static constexpr LawKind kKind = LawKind::kPosture;
  using LawBase::LawBase;
  /// The reference vehicle's position x_d (m, goal frame) for the next step.
  [[nodiscard]] double x_d() const { return x_d_ + dt_ * v_d_; }

 private:
  /// Sets x_d(0) = 0.
  void on_reset(const LawStart& /*start*/) override { x_d_ = v_d_ = dt_ = 0.0; }
  LawOutput on_step(const LawInput& in) noexcept override;

  double x_d_ = 0.0;  ///< x_d at the last step, m
  double v_d_ = 0.0;  ///< v_d of the last step, m/s: x_d advances by v_d over the elapsed time
  double dt_ = 0.0;   ///< planned hold of the last step, s
};

}  // namespace wmr::control
