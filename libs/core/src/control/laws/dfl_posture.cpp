#include "wmr/control/laws/dfl_posture.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace wmr::control {

namespace {

constexpr std::string_view kLaw = DflPosture::kName;

constexpr auto& num = format_number;

std::string describe_start(const Pose2& e) {
  return "start (x, y, theta) = (" + num(e.x) + ", " + num(e.y) + ", " + num(e.theta) +
         ") in the goal frame";
}

[[noreturn]] void refuse(const std::string& why) {
  throw std::invalid_argument("law '" + std::string(kLaw) + "': " + why);
}

}  // namespace

void DflPostureParams::validate() const {
  check_fields(kLaw, *this);
  const double d1 = kd1 * kd1 - 4.0 * kp1;
  const double d2 = kd2 * kd2 - 4.0 * kp2;
  if (!(d1 > 0.0)) {
    throw_bad_param(kLaw, "kd1", kd1,
                    "kd1^2 - 4 kp1 = " + num(d1) + " > 0 (6.13: real distinct roots)");
  }
  if (!(d2 > 0.0)) {
    throw_bad_param(kLaw, "kd2", kd2,
                    "kd2^2 - 4 kp2 = " + num(d2) + " > 0 (6.13: real distinct roots)");
  }
  if (!(std::abs(d1 - d2) <= 1e-6 * std::max({1.0, d1, d2}))) {
    throw_bad_param(kLaw, "kp2", kp2,
                    "kd2^2 - 4 kp2 = " + num(d2) + " equal to kd1^2 - 4 kp1 = " + num(d1) +
                        " (6.13; the forbidden xi(0) (6.15) is known in closed form only then)");
  }
  const double bound = 2.0 * std::sqrt(d2);
  if (!(kd2 - kd1 > bound)) {
    throw_bad_param(kLaw, "kd2", kd2,
                    "kd2 - kd1 = " + num(kd2 - kd1) + " > 2 sqrt(kd2^2 - 4 kp2) = " + num(bound) +
                        " (6.14: the y roots faster than the x roots)");
  }
}

DflChainRoots dfl_chain_roots(double kp, double kd) {
  const double s = std::sqrt(kd * kd - 4.0 * kp);
  return {0.5 * (-kd - s), 0.5 * (-kd + s)};
}

std::optional<DflForbiddenXi0> dfl_forbidden_xi0(const DflPostureParams& p, const Pose2& e0) {
  const double s = std::sin(e0.theta);
  const double c = std::cos(e0.theta);
  if (std::abs(s * c) < 1e-12) return std::nullopt;  // ẋ or ẏ only vanishes at t = 0, or Q*
  const double xi0 = 2.0 * (p.kp1 * e0.x * s - p.kp2 * e0.y * c) / ((p.kd2 - p.kd1) * s * c);
  // ẋ(t) of ẍ + kd1 ẋ + kp1 x = 0 vanishes where e^((fast − slow) t) = E (and ẏ there too).
  const DflChainRoots r = dfl_chain_roots(p.kp1, p.kd1);
  const double w = xi0 * c;
  const double num_e = r.slow * (w - r.fast * e0.x);
  const double den_e = r.fast * (w - r.slow * e0.x);
  if (den_e == 0.0) return std::nullopt;
  const double e = num_e / den_e;
  if (!(e > 0.0 && e < 1.0)) return std::nullopt;  // the zero is at t <= 0, or nowhere
  return DflForbiddenXi0{xi0, std::log(e) / (r.fast - r.slow)};
}

void DflPosture::on_reset(const LawStart& start) {
  const auto& p = params();
  hold_ = false;
  if (!is_finite(start.pose) || !is_finite(start.reference.pose) ||
      (start.xi0 && !std::isfinite(*start.xi0))) {
    refuse("non-finite start posture, goal or xi0");
  }
  const Pose2 e = to_frame(start.reference.pose, start.pose);
  const double c = std::cos(e.theta);
  const bool x_zero = std::abs(e.x) <= p.qstar_tol_m;
  const bool y_zero = std::abs(e.y) <= p.qstar_tol_m;
  if (x_zero && y_zero && std::abs(e.theta) <= p.qstar_tol_rad) {  // already at the goal
    compensator_.reset(0.0);
    hold_ = true;
    return;
  }
  const bool reversed = std::abs(wrap_angle(e.theta - std::numbers::pi)) <= p.qstar_tol_rad;
  if ((x_zero && c >= -std::sin(p.qstar_tol_rad)) || (y_zero && reversed)) {
    refuse(describe_start(e) +
           " is in Q* (x = 0 with cos(theta) >= 0, or y = 0 with cos(theta) = -1): Theorem 6.4 "
           "does not apply and the PD (6.12) would reach the goal with the wrong orientation; "
           "go through a via point in Q/Q* first (Sec. 6.4)");
  }
  const bool right = e.x >= 0.0;  // Q^r: backward motion; Q^l: forward motion (A2)
  const double sign = right ? -1.0 : 1.0;
  const double xi0 = start.xi0 ? *start.xi0 : sign * p.xi0_mps;
  if (!(xi0 * sign > 0.0)) {
    refuse("xi0 = " + num(xi0) + " m/s has the wrong sign for the " + describe_start(e) +
           (right ? " in Q^r (x >= 0): A2 requires xi(0) < 0 (backward motion)"
                  : " in Q^l (x < 0): A2 requires xi(0) > 0 (forward motion)"));
  }
  if (const auto forbidden = dfl_forbidden_xi0(p, e);
      forbidden && std::abs(xi0 - forbidden->xi0_mps) <= p.xi0_tol_mps) {
    refuse("xi0 = " + num(xi0) +
           " m/s is the forbidden value of (6.15), corrected: " + "2 (kp1 x sin(theta) - " +
           "kp2 y cos(theta)) / ((kd2 - kd1) sin(theta) cos(theta)) = " + num(forbidden->xi0_mps) +
           " m/s for the " + describe_start(e) + ": xi would vanish at t = " + num(forbidden->t_s) +
           " s, where (5.15) is singular");
  }
  if (p.refuse_wrong_approach != 0.0) {
    const double fast = std::abs(dfl_chain_roots(p.kp1, p.kd1).fast);
    const double lhs = std::abs(xi0) * c;
    const double rhs = fast * std::abs(e.x);
    if (!(lhs < rhs)) {
      refuse("|xi0| cos(theta(0)) = " + num(lhs) +
             " m/s is not below |lambda| |x(0)| = " + num(rhs) + " m/s (lambda = " + num(-fast) +
             " 1/s, the fast root of s^2 + kd1 s + kp1) for the " + describe_start(e) +
             ": x would change sign and the goal be reached with theta = pi; use a smaller "
             "|xi0| or a via point (Sec. 6.4)");
    }
  }
  compensator_.reset(xi0);
}

LawOutput DflPosture::on_step(const LawInput& in) noexcept {
  const auto& p = params();
  const Pose2 e = to_frame(in.reference.pose, in.pose);
  LawOutput out;
  out.internals.error = {e.x, e.y, e.theta};
  if (hold_) return out;
  const double xi = compensator_.begin(in.elapsed_s);
  const double x_dot = xi * std::cos(e.theta);  // (5.16)
  const double y_dot = xi * std::sin(e.theta);
  const double u1 = -p.kp1 * e.x - p.kd1 * x_dot;  // (6.12)
  const double u2 = -p.kp2 * e.y - p.kd2 * y_dot;
  out.command = compensator_.command(u1, u2, e.theta, in.dt).value_or(Twist2{});
  out.internals.xi = xi;
  return out;
}

}  // namespace wmr::control
