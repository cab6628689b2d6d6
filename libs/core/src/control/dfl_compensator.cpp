#include "wmr/control/dfl_compensator.hpp"

#include <cmath>

#include "wmr/control/tracking_error.hpp"

namespace wmr::control {

void DflCompensator::reset(double xi0_mps) {
  xi_ = xi0_mps;
  xi_prev_ = 0.0;
  resets_ = 0;
  advance_ = Advance::kNone;
}

double DflCompensator::advanced(double h) const noexcept {
  switch (advance_) {
    case Advance::kRate:
      return xi_ + h * rate_;
    case Advance::kChain:
      return sign_ * std::hypot(x_dot_ + u1_ * h, y_dot_ + u2_ * h);
    case Advance::kNone:
      break;
  }
  return xi_;
}

double DflCompensator::begin(std::optional<double> elapsed_s) noexcept {
  xi_ = advanced(elapsed_s.value_or(dt_));
  advance_ = Advance::kNone;
  return xi_;
}

bool DflCompensator::below_threshold() const noexcept {
  const bool crossed = xi_prev_ != 0.0 && sign_of(xi_) != sign_of(xi_prev_);
  return std::abs(xi_) < config_.xi_min_mps || crossed;
}

void DflCompensator::reset_to(double direction) noexcept {
  xi_ = direction * config_.xi_min_mps;
  ++resets_;
}

std::optional<Twist2> DflCompensator::command(double u1, double u2, double theta,
                                              double dt) noexcept {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double x_dot = xi_ * c;  // (5.16)
  const double y_dot = xi_ * s;
  const double tau = config_.creep_horizon_s;
  const bool creep = config_.threshold == DflThreshold::kCreep &&
                     !(std::hypot(x_dot + u1 * tau, y_dot + u2 * tau) >= config_.xi_min_mps);
  Twist2 cmd{xi_, 0.0};  // creeping: ω = 0, ξ follows ξ̇ and may pass through 0
  advance_ = Advance::kRate;
  sign_ = xi_ < 0.0 ? -1.0 : 1.0;
  if (!creep && config_.step == DflStep::kEuler) {
    cmd.omega = (u2 * c - u1 * s) / xi_;  // (5.15)
  } else if (!creep) {  // steer to the velocity of the chain after dt, keeping the direction
    const double heading = std::atan2(sign_ * (y_dot + u2 * dt), sign_ * (x_dot + u1 * dt));
    cmd.omega = wrap_angle(heading - theta) / dt;
    advance_ = Advance::kChain;
  }
  dt_ = dt;
  rate_ = u1 * c + u2 * s;  // ξ̇ of (5.15)
  x_dot_ = x_dot;
  y_dot_ = y_dot;
  u1_ = u1;
  u2_ = u2;
  if (!std::isfinite(cmd.omega) || !std::isfinite(next_xi())) {
    advance_ = Advance::kNone;  // ξ stays ξ_k
    return std::nullopt;
  }
  xi_prev_ = xi_;
  return cmd;
}

}  // namespace wmr::control
