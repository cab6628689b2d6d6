#include "wmr/control/laws/nonlinear_tracking.hpp"

#include <cmath>

#include "wmr/control/tracking_error.hpp"

namespace wmr::control {

Twist2 nonlinear_tracking_command(const std::array<double, 3>& e, const Twist2& feedforward,
                                  double k1, double k2bar, double k3) {
  const double vd = feedforward.v;
  return {vd * std::cos(e[2]) + k1 * e[0],
          feedforward.omega + k2bar * vd * sinc(e[2]) * e[1] + k3 * e[2]};
}

LawOutput NonlinearTracking::on_step(const LawInput& in) noexcept {
  const Twist2& ff = in.reference.feedforward;
  const double k = 2.0 * params().zeta * std::sqrt(ff.omega * ff.omega + params().b * ff.v * ff.v);
  const auto e = tracking_error(in.pose, in.reference.pose);
  return {.command = nonlinear_tracking_command(e, ff, k, params().b, k),
          .internals = {.error = e}};
}

}  // namespace wmr::control
