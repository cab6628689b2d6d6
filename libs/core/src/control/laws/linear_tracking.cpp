#include "wmr/control/laws/linear_tracking.hpp"

#include <cmath>

#include "wmr/control/tracking_error.hpp"

namespace wmr::control {

LawOutput LinearTracking::on_step(const LawInput& in) noexcept {
  const Twist2& ff = in.reference.feedforward;
  const double vd = ff.v;
  // Gain scheduling (5.9): a = √(ω_d² + b v_d²), k1 = k3 = 2ζa, k2 = b |v_d|.
  const double k13 = 2.0 * params().zeta * std::sqrt(ff.omega * ff.omega + params().b * vd * vd);
  const double k2 = params().b * std::abs(vd);
  const auto e = tracking_error(in.pose, in.reference.pose);
  return {.command = {vd * std::cos(e[2]) + k13 * e[0],
                      ff.omega + k2 * sign_of(vd) * e[1] + k13 * e[2]},
          .internals = {.error = e}};
}

}  // namespace wmr::control
