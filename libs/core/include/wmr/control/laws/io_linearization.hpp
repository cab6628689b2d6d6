#pragma once
/// @file Trajectory tracking of a point B ahead of the wheel axle by static input-output
/// linearisation, Sec. 3.3.
///
///   outputs:  y1 = x + b cos θ,   y2 = y + b sin θ   (b ≠ 0)
///   [v; ω] = [cos θ, sin θ; −sin θ / b, cos θ / b] u     ⇒   ẏ1 = u1, ẏ2 = u2
///   u_i = ẏ_B,d,i + k_i (y_B,d,i − y_i),
///
/// with the desired point-B trajectory taken on the state reference q_d (5.4):
///   y_B,d = (x_d + b cos θ_d, y_d + b sin θ_d),
///   ẏ_B,d = (v_d cos θ_d − b ω_d sin θ_d, v_d sin θ_d + b ω_d cos θ_d).
/// Claim of Sec. 3.3: each point-B error obeys ė_i = −k_i e_i, so e_i(t) = e_i(0) exp(−k_i t),
/// for any reference (no persistency needed), and the internal state θ stays bounded.
/// Interpretation (the paper gives only the output map): ẋ_d, ẏ_d of ẏ_B,d are written
/// v_d cos θ_d, v_d sin θ_d ((3.3) along q_d), so that the law needs only q_d and (v_d, ω_d) and a
/// matched start gives exactly the feedforward (v_d, ω_d). The internal dynamics is
/// θ̇ = (ẏ_B2 cos θ − ẏ_B1 sin θ)/b; with B on its reference it linearises about θ_d to
/// δθ̇ = −(v_d / b) δθ, so θ → θ_d (and the whole posture converges) when b has the sign of v_d;
/// with the other sign only B is tracked and the robot turns around. Choose b < 0 for backward
/// references.
/// Internals: error = (y_B,d1 − y1, y_B,d2 − y2, θ_d − θ wrapped), in m, m, rad.

#include <array>
#include <string_view>

#include "wmr/control/law_base.hpp"

namespace wmr::control {

struct IoLinearizationParams {
  double b_m = 0.1;  ///< m, signed distance of point B along the robot's axis, ≠ 0
  double k1 = 1.0;   ///< 1/s, > 0: rate of the point-B error on the world x axis
  double k2 = 1.0;   ///< 1/s, > 0: rate of the point-B error on the world y axis

  static constexpr std::array<Field<IoLinearizationParams>, 3> fields() {
    return {{{"b_m", &IoLinearizationParams::b_m, "m",
              "offset b != 0 of point B along the axis (Sec. 3.3); sign(b) = sign(v_d)",
              Rule::kNonZero},
             {"k1", &IoLinearizationParams::k1, "1/s", "gain > 0 on the x error of point B"},
             {"k2", &IoLinearizationParams::k2, "1/s", "gain > 0 on the y error of point B"}}};
  }
};

class IoLinearization final : public LawBase<IoLinearization, IoLinearizationParams> {
 public:
  static constexpr std::string_view kName = "io_linearization";
  static constexpr LawKind kKind = LawKind::kTracking;
  using LawBase::LawBase;

 private:
  LawOutput on_step(const LawInput& in) noexcept override;
};

}  // namespace wmr::control
