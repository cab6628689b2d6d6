#include "wmr/control/laws/smooth_time_varying.hpp"

#include <cmath>

#include "wmr/control/laws/nonlinear_tracking.hpp"
#include "wmr/control/tracking_error.hpp"

namespace wmr::control {

double heating_function(double e2, double t, double k5) {
  return std::tanh(0.5 * k5 * e2) * std::sin(t);
}

LawOutput SmoothTimeVarying::on_step(const LawInput& in) noexcept {
  x_d_ += in.elapsed_s.value_or(dt_) * v_d_;  // (6.2) over the time the last command was held
  const Pose2 q = to_frame(in.reference.pose, in.pose);
  LawOutput out;
  out.internals.error = tracking_error(q, {x_d_, 0.0, 0.0});
  const double v_d =
      -params().k4 * x_d_ + heating_function(out.internals.error[1], in.t, params().k5);
  out.command = nonlinear_tracking_command(out.internals.error, {v_d, 0.0}, params().k1,
                                           params().k2bar, params().k3);
  v_d_ = v_d;
  dt_ = in.dt;
  return out;
}

}  // namespace wmr::control
