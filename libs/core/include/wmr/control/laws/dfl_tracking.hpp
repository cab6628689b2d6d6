#pragma once
/// @file Trajectory tracking by dynamic feedback linearisation, (5.15) with (5.18), after [11],
/// [12].
///
///   compensator (5.15):  v = ξ,   ω = (u2 cos θ − u1 sin θ) / ξ,   ξ̇ = u1 cos θ + u2 sin θ
///   PD + feedforward (5.18):
///     u1 = ẍ_d + kp1 (x_d − x) + kd1 (ẋ_d − ẋ)
///     u2 = ÿ_d + kp2 (y_d − y) + kd2 (ẏ_d − ẏ),
///
/// with ẋ = ξ cos θ, ẏ = ξ sin θ from (5.16), or (use_odometry_velocity = 1) ẋ = v̂ cos θ,
/// ẏ = v̂ sin θ from the odometric estimate v̂ of LawInput::velocity, the paper's alternative.
/// Claim of Sec. 5.4: for ξ ≠ 0 the extended system is the two double integrators (5.14)/(5.17),
/// so each Cartesian error e = x_d − x obeys ë + kd ė + kp e = 0: globally exponential tracking of
/// (x_d, y_d) with linear transients, for kp, kd > 0 and a persistent trajectory (v_d never 0).
/// ξ(0) = v_d(0) gives pure feedforward from a matched start (first remark of Sec. 5.4).
///
/// Discrete time: DflCompensator (wmr/control/dfl_compensator.hpp), kEuler and kReset.
/// Singularity ξ = 0: the ξ reset of Sec. 5.4. Before ξ_k is used, if |ξ_k| < xi_min or ξ changed
/// sign since the previous step (it crossed 0 inside the period), ξ_k is set to ±xi_min, with the
/// sign of v_d; if v_d = 0, the sign of the previous ξ; at the very first step with ξ = 0 and
/// v_d = 0 (a smooth start), the sign of the commanded acceleration ξ̇, else +. The paper gives
/// no threshold nor direction; these choices are ours. Resets make isolated jumps in v, as the
/// paper says. A reference reversing at a cusp is followed through such a reset.
/// Internals: error = (x_d − x, y_d − y, ‖(ẋ_d − ẋ, ẏ_d − ẏ)‖) in m, m, m/s; xi = ξ_k (m/s);
/// phase = number of ξ resets since reset().

#include <array>
#include <string_view>

#include "wmr/control/dfl_compensator.hpp"
#include "wmr/control/law_base.hpp"

namespace wmr::control {

struct DflTrackingParams {
  double kp1 = 1.0;                    ///< 1/s², proportional gain on x (5.18)
  double kp2 = 1.0;                    ///< 1/s², proportional gain on y (5.18)
  double kd1 = 0.7;                    ///< 1/s, derivative gain on x (5.18)
  double kd2 = 0.7;                    ///< 1/s, derivative gain on y (5.18)
  double xi_min_mps = 0.02;            ///< m/s, threshold of the ξ reset (Sec. 5.4), > 0
  double use_odometry_velocity = 0.0;  ///< 0: ẋ, ẏ from ξ (5.16); 1: from the odometric v̂

  static constexpr std::array<Field<DflTrackingParams>, 6> fields() {
    return {{{"kp1", &DflTrackingParams::kp1, "1/s^2", "proportional gain on x, > 0 (5.18)"},
             {"kp2", &DflTrackingParams::kp2, "1/s^2", "proportional gain on y, > 0 (5.18)"},
             {"kd1", &DflTrackingParams::kd1, "1/s", "derivative gain on x, > 0 (5.18)"},
             {"kd2", &DflTrackingParams::kd2, "1/s", "derivative gain on y, > 0 (5.18)"},
             {"xi_min_mps", &DflTrackingParams::xi_min_mps, "m/s",
              "|xi| below this is reset to +-xi_min (Sec. 5.4), > 0"},
             {"use_odometry_velocity", &DflTrackingParams::use_odometry_velocity, "-",
              "1: xdot, ydot from the odometric v instead of xi (5.16); 0 or 1", Rule::kFlag}}};
  }
};

class DflTracking final : public LawBase<DflTracking, DflTrackingParams> {
 public:
  static constexpr std::string_view kName = "dfl";
  static constexpr LawKind kKind = LawKind::kTracking;
  using LawBase::LawBase;

 private:
  /// ξ(0) = start.xi0 if given, else v_d(0) (Sec. 5.4). A |ξ(0)| below xi_min is reset at the
  /// first step.
  /// @throws std::invalid_argument if ξ(0) is not finite.
  void on_reset(const LawStart& start) override;
  LawOutput on_step(const LawInput& in) noexcept override;

  DflCompensator compensator_{{DflStep::kEuler, DflThreshold::kReset, params().xi_min_mps}};
};

}  // namespace wmr::control
