#pragma once
/// @file The state tracking error e of (5.5), and the small functions the laws share.

#include <array>

#include "wmr/kinematics/types.hpp"

namespace wmr::control {

/// e = R(θ) (q_d − q) of (5.5): e1 along the robot's axis, e2 across it, e3 = θ_d − θ wrapped
/// to (−π, π]. Positions in m, e3 in rad.
inline std::array<double, 3> tracking_error(const Pose2& pose, const Pose2& desired) {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const double dx = desired.x - pose.x;
  const double dy = desired.y - pose.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(desired.theta - pose.theta)};
}

/// sin(x)/x, continuous at 0.
inline double sinc(double x) {
  return std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x;
}

/// sign(x): −1, 0 or +1 (0 for 0 and NaN).
inline double sign_of(double x) {
  return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
}

}  // namespace wmr::control
