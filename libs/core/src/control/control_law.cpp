#include "wmr/control/control_law.hpp"

#include <cmath>

namespace wmr::control {

std::string_view to_string(LawStatus s) {
  switch (s) {
    case LawStatus::kOk:
      return "ok";
    case LawStatus::kInvalidInput:
      return "invalid_input";
    case LawStatus::kNotReset:
      return "not_reset";
    case LawStatus::kSingular:
      return "singular";
  }
  return "unknown";
}

std::string_view to_string(LawKind k) {
  return k == LawKind::kTracking ? "tracking" : "posture";
}

bool valid_input(const LawInput& in) noexcept {
  const auto& r = in.reference;
  return std::isfinite(in.t) && std::isfinite(in.dt) && in.dt > 0.0 &&
         (!in.elapsed_s || (std::isfinite(*in.elapsed_s) && *in.elapsed_s > 0.0)) &&
         is_finite(in.pose) && is_finite(in.velocity) && is_finite(r.pose) &&
         is_finite(r.feedforward) && std::isfinite(r.x_dot) && std::isfinite(r.y_dot) &&
         std::isfinite(r.x_ddot) && std::isfinite(r.y_ddot);
}

}  // namespace wmr::control
