#include "wmr/control/laws/polar_coordinates.hpp"

#include <cmath>

#include "wmr/control/tracking_error.hpp"

namespace wmr::control {

LawOutput PolarCoordinates::on_step(const LawInput& in) noexcept {
  const auto& p = params();
  const kinematics::PolarState s = polar_.update(to_frame(in.reference.pose, in.pose));
  LawOutput out;
  if (polar_.retained()) {
    out.command = {0.0, p.k2 * s.gamma};
    out.internals.phase = 1;
  } else {
    const double c = std::cos(s.gamma);
    out.command = {p.k1 * s.rho * c,
                   p.k2 * s.gamma + p.k1 * c * sinc(s.gamma) * (s.gamma + p.k3 * s.delta)};
  }
  out.internals.error = {s.rho, s.gamma, s.delta};
  return out;
}

}  // namespace wmr::control
