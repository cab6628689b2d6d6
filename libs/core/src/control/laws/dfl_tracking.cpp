#include "wmr/control/laws/dfl_tracking.hpp"

#include <cmath>
#include <stdexcept>

#include "wmr/control/tracking_error.hpp"

namespace wmr::control {

void DflTracking::on_reset(const LawStart& start) {
  const double xi0 = start.xi0.value_or(start.reference.feedforward.v);
  if (!std::isfinite(xi0)) {
    throw std::invalid_argument("law 'dfl': xi(0) = " + format_number(xi0) +
                                ": expected a finite value (Sec. 5.4: xi(0) = v_d(0))");
  }
  compensator_.reset(xi0);
}

LawOutput DflTracking::on_step(const LawInput& in) noexcept {
  const Params& p = params();
  const ReferenceSample& r = in.reference;
  const double c = std::cos(in.pose.theta);
  const double s = std::sin(in.pose.theta);
  const bool odometry = p.use_odometry_velocity != 0.0;

  // u of (5.18) for a given ξ: PD on the Cartesian error plus the feedforward acceleration.
  const auto pd = [&](double xi, double& u1, double& u2, double& edx, double& edy) {
    const double speed = odometry ? in.velocity.v : xi;  // ẋ = speed cos θ, ẏ = speed sin θ (5.16)
    edx = r.x_dot - speed * c;
    edy = r.y_dot - speed * s;
    u1 = r.x_ddot + p.kp1 * (r.pose.x - in.pose.x) + p.kd1 * edx;
    u2 = r.y_ddot + p.kp2 * (r.pose.y - in.pose.y) + p.kd2 * edy;
  };

  double u1 = 0.0;
  double u2 = 0.0;
  double edx = 0.0;
  double edy = 0.0;
  const double xi_k = compensator_.begin(in.elapsed_s);
  if (compensator_.below_threshold()) {  // the ξ reset of Sec. 5.4
    double dir = sign_of(r.feedforward.v);
    if (dir == 0.0) dir = sign_of(compensator_.previous_xi());
    if (dir == 0.0) dir = sign_of(xi_k);
    if (dir == 0.0) {
      pd(xi_k, u1, u2, edx, edy);
      dir = sign_of(u1 * c + u2 * s);
    }
    compensator_.reset_to(dir == 0.0 ? 1.0 : dir);
  }
  const double xi = compensator_.xi();
  pd(xi, u1, u2, edx, edy);
  const auto command = compensator_.command(u1, u2, in.pose.theta, in.dt);  // (5.15)
  if (!command) return refused(LawStatus::kSingular);

  LawOutput out;
  out.command = *command;
  out.internals.error = {r.pose.x - in.pose.x, r.pose.y - in.pose.y, std::hypot(edx, edy)};
  out.internals.xi = xi;
  out.internals.phase = compensator_.resets();
  return out;
}

}  // namespace wmr::control
