#include "wmr/control/laws/nonsmooth_time_varying.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wmr::control {

double nonsmooth_sampled_gain(const kinematics::ChainedState& z_h,
                              const NonsmoothTimeVaryingParams& p) {
  const double beta = 2.0 / p.period_s;
  const double sgn = z_h[0] >= 0.0 ? 1.0 : -1.0;
  const double gamma = p.kappa * std::sqrt(std::hypot(z_h[1], z_h[2]));
  return -beta * (z_h[0] + sgn * gamma);
}

LawOutput NonsmoothTimeVarying::on_step(const LawInput& in) noexcept {
  const auto& p = params();
  const kinematics::ChainedState z = kinematics::to_chained(to_frame(in.reference.pose, in.pose));
  const double h = std::max(0.0, std::floor(in.t / p.period_s + 1e-9));
  if (h != h_) {  // first step of a sampling interval: z(t_h)
    h_ = h;
    k_ = nonsmooth_sampled_gain(z, p);
  }
  const double w = 2.0 * std::numbers::pi / p.period_s;
  const double f = 0.5 * (1.0 - std::cos(w * in.t));
  const double f_dot = 0.5 * w * std::sin(w * in.t);
  kinematics::ChainedInput u;
  u.u2 = -(p.lambda2 + p.lambda3 * f * f * f) * z[1];
  if (k_ != 0.0) {
    u.u1 = k_ * f;
    u.u2 -= p.lambda3 * (p.lambda2 * f * f + 2.0 * f * f_dot) * z[2] / k_;
  }
  LawOutput out;
  out.command = kinematics::to_unicycle_input(z, u);
  out.internals.error = z;
  out.internals.phase = static_cast<std::uint32_t>(std::min(h, 4294967295.0));
  return out;
}

}  // namespace wmr::control
