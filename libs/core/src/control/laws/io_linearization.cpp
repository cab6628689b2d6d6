#include "wmr/control/laws/io_linearization.hpp"

#include <cmath>

namespace wmr::control {

LawOutput IoLinearization::on_step(const LawInput& in) noexcept {
  const double b = params().b_m;
  const Pose2& qd = in.reference.pose;
  const Twist2& ff = in.reference.feedforward;
  const double cd = std::cos(qd.theta);
  const double sd = std::sin(qd.theta);
  const double c = std::cos(in.pose.theta);
  const double s = std::sin(in.pose.theta);
  // Point B of the robot and of the reference, and the reference's point-B velocity.
  const double e1 = (qd.x + b * cd) - (in.pose.x + b * c);
  const double e2 = (qd.y + b * sd) - (in.pose.y + b * s);
  const double u1 = ff.v * cd - b * ff.omega * sd + params().k1 * e1;
  const double u2 = ff.v * sd + b * ff.omega * cd + params().k2 * e2;
  return {.command = {c * u1 + s * u2, (c * u2 - s * u1) / b},
          .internals = {.error = {e1, e2, wrap_angle(qd.theta - in.pose.theta)}}};
}

}  // namespace wmr::control
