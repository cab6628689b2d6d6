#pragma once
/// @file Nonlinear trajectory tracking, (5.11)–(5.12), after Samson [26].
///
///   v = v_d cos e3 + k1 e1
///   ω = ω_d + k̄2 v_d (sin e3 / e3) e2 + k3 e3,
///
/// with e of (5.5) and the gains of Sec. 5.3: k1 = k3 = 2ζ √(ω_d² + b v_d²), k̄2 = b.
/// Theorem 5.1: V = k̄2/2 (e1² + e2²) + e3²/2 never increases (V̇ = −k1 k̄2 e1² − k3 e3²), and e → 0
/// globally for persistent references.
/// Internals: error = (e1, e2, e3).

#include <array>
#include <string_view>

#include "wmr/control/law_base.hpp"

namespace wmr::control {

struct NonlinearTrackingParams {
  double zeta = 0.7;  ///< ζ ∈ (0, 1), damping of the scheduled gains
  double b = 10.0;    ///< b > 0, 1/m²: scheduling factor and k̄2

  static constexpr std::array<Field<NonlinearTrackingParams>, 2> fields() {
    return {{{"zeta", &NonlinearTrackingParams::zeta, "-", "damping ζ in (0,1) of k1 = k3 (5.12)",
              Rule::kFraction},
             {"b", &NonlinearTrackingParams::b, "1/m^2", "gain factor b > 0; k̄2 = b (5.12)"}}};
  }
};

/// The command (5.12) for given error and gains; also used by the smooth time-varying law (6.1).
Twist2 nonlinear_tracking_command(const std::array<double, 3>& e, const Twist2& feedforward,
                                  double k1, double k2bar, double k3);

class NonlinearTracking final : public LawBase<NonlinearTracking, NonlinearTrackingParams> {
 public:
  static constexpr std::string_view kName = "nonlinear";
  static constexpr LawKind kKind = LawKind::kTracking;
  using LawBase::LawBase;

 private:
  LawOutput on_step(const LawInput& in) noexcept override;
};

}  // namespace wmr::control
