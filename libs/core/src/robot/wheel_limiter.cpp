#include "wmr/robot/wheel_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wmr/util/format.hpp"

namespace wmr::robot {

namespace {
void require_limit(double v, const char* name, const char* unit) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    throw std::invalid_argument(std::string("robot: wheel limiter: ") + name + " = " +
                                format_number(v) + ": expected a finite " + unit +
                                " >= 0 (0: no limit)");
  }
}

/// The largest acceleration a ≥ 0 (rad/s²) from which a wheel can still come to rest within a
/// speed change of `e` ≥ 0 (rad/s) with jerk steps of h = J·dt a period: this period a, then
/// a − h, a − 2h, … while positive, i.e. dt·Σ max(a − i·h, 0) ≤ e (exact in discrete time).
double stopping_accel(double e, double h, double dt) {
  // a = m·h + r, 0 ≤ r < h: the sum is dt·((m + 1)·r + h·m·(m + 1)/2).
  const double budget = e / dt;  // Σ (a − i·h) allowed
  double m = std::floor((std::sqrt(1.0 + 8.0 * budget / h) - 1.0) / 2.0);
  while (m > 0.0 && h * m * (m + 1.0) / 2.0 > budget) m -= 1.0;  // guard the rounding
  const double r = std::clamp((budget - h * m * (m + 1.0) / 2.0) / (m + 1.0), 0.0, h);
  return m * h + r;
}
}  // namespace

void WheelLimiterConfig::validate() const {
  require_limit(max_accel_radps2, "max_accel_radps2", "acceleration in rad/s^2");
  require_limit(max_jerk_radps3, "max_jerk_radps3", "jerk in rad/s^3");
}

WheelLimiter::WheelLimiter(const WheelLimiterConfig& config, double period_s)
    : config_((config.validate(), config)), dt_(period_s) {
  if (!(std::isfinite(period_s) && period_s > 0.0)) {
    throw std::invalid_argument("robot: wheel limiter: period_s = " + format_number(period_s) +
                                ": expected a period > 0 s");
  }
}

void WheelLimiter::measure(Wheel& w, double target) {
  const double rate = (target - w.target) / dt_;
  peaks_.accel_radps2 = std::max(peaks_.accel_radps2, std::abs(rate));
  peaks_.jerk_radps3 = std::max(peaks_.jerk_radps3, std::abs(rate - w.target_rate) / dt_);
  w.target = target;
  w.target_rate = rate;
}

double WheelLimiter::step(Wheel& w, double target) {
  const double a_max = config_.max_accel_radps2;
  const double j_max = config_.max_jerk_radps3;
  const double wanted = (target - w.out) / dt_;
  const bool accel_ok = a_max == 0.0 || std::abs(wanted) <= a_max;
  const bool jerk_ok = j_max == 0.0 || std::abs(wanted - w.rate) <= j_max * dt_;
  if (accel_ok && jerk_ok) {  // within the limits: the command as it came, bit for bit
    w.rate = wanted;
    w.out = target;
    return target;
  }
  acted_ = true;
  double a = wanted;
  if (j_max > 0.0) {
    const double h = j_max * dt_;
    const double cap = stopping_accel(std::abs(target - w.out), h, dt_);
    a = std::clamp(a, -cap, cap);
    a = std::clamp(a, w.rate - h, w.rate + h);
  }
  if (a_max > 0.0) a = std::clamp(a, -a_max, a_max);
  w.rate = a;
  w.out += a * dt_;
  return w.out;
}

WheelSpeeds WheelLimiter::apply(const WheelSpeeds& target) {
  measure(right_, target.right);
  measure(left_, target.left);
  acted_ = false;
  WheelSpeeds out;
  out.right = step(right_, target.right);
  out.left = step(left_, target.left);
  if (acted_) ++count_;
  return out;
}

void WheelLimiter::reset(const WheelSpeeds& now) {
  for (auto [w, v] : {std::pair{&right_, now.right}, std::pair{&left_, now.left}}) {
    w->out = v;
    w->rate = 0.0;
    w->target = v;
    w->target_rate = 0.0;
  }
  acted_ = false;
}

}  // namespace wmr::robot
