#include "wmr/control/laws/polar_coordinates.hpp"

#include <cmath>

#include "wmr/control/tracking_error.hpp"

namespace wmr::control {

void PolarCoordinatesParams::validate() const {
  if (!(k1 > 0.0)) throw_bad_param(PolarCoordinates::kName, "k1", k1, "k1 > 0 (Theorem 6.3)");
  if (!(k2 > 0.0)) throw_bad_param(PolarCoordinates::kName, "k2", k2, "k2 > 0 (Theorem 6.3)");
  if (!(k3 > 0.0)) {
    throw_bad_param(PolarCoordinates::kName, "k3", k3,
                    "k3 > 0, else V = (rho^2 + gamma^2 + k3 delta^2)/2 is no Lyapunov function "
                    "(Theorem 6.3)");
  }
  if (!(rho_min_m > 0.0)) {
    throw_bad_param(PolarCoordinates::kName, "rho_min_m", rho_min_m,
                    "rho_min_m > 0: the angles of (6.10) are undefined at rho = 0");
  }
}

PolarCoordinates::PolarCoordinates(const Params& params)
    : LawBase(params), polar_(this->params().rho_min_m) {}

void PolarCoordinates::on_reset(const LawStart& /*start*/) {
  polar_.reset();
}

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
