#pragma once
/// @file Linear trajectory tracking, (5.10) with the gain scheduling (5.9), after [9].
///
///   v = v_d cos e3 + k1 e1
///   ω = ω_d + k2 sign(v_d) e2 + k3 e3,
///
/// with e of (5.5) and k1 = k3 = 2ζ √(ω_d² + b v_d²), k2 = b |v_d| (so k2 sign(v_d) = b v_d).
/// Design claim of Sec. 5.2: the tangent linearisation (3.6) of the error dynamics (5.7) under
/// (5.8) has, at every frozen t, the characteristic polynomial (λ + 2ζa)(λ² + 2ζaλ + a²) with
/// a = √(ω_d² + b v_d²): one real eigenvalue −2ζa and a pair of natural frequency a and damping ζ.
/// The paper stresses that this is no stability proof (the system is time-varying); it is
/// exact for constant (v_d, ω_d), i.e. lines and circles at constant speed (Sec. 3.2).
/// Interpretation: sign(0) = 0 (k2 = 0 there anyway); e3 is wrapped to (−π, π] as in (5.5).
/// Internals: error = (e1, e2, e3).

#include <array>
#include <string_view>

#include "wmr/control/law_base.hpp"

namespace wmr::control {

struct LinearTrackingParams {
  double zeta = 0.7;  ///< ζ ∈ (0, 1), damping of the closed-loop complex pair (5.9)
  double b = 10.0;    ///< b > 0, 1/m²: gain-scheduling factor of (5.9)

  static constexpr std::array<Field<LinearTrackingParams>, 2> fields() {
    return {{{"zeta", &LinearTrackingParams::zeta, "-", "damping ζ in (0,1) of k1 = k3 (5.9)",
              Rule::kFraction},
             {"b", &LinearTrackingParams::b, "1/m^2", "gain factor b > 0; k2 = b |v_d| (5.9)"}}};
  }
};

class LinearTracking final : public LawBase<LinearTracking, LinearTrackingParams> {
 public:
  static constexpr std::string_view kName = "linear";
  static constexpr LawKind kKind = LawKind::kTracking;
  using LawBase::LawBase;

 private:
  LawOutput on_step(const LawInput& in) noexcept override;
};

}  // namespace wmr::control
