#include "wmr/control/registry.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "wmr/control/laws/dfl_posture.hpp"
#include "wmr/control/laws/dfl_tracking.hpp"
#include "wmr/control/laws/io_linearization.hpp"
#include "wmr/control/laws/linear_tracking.hpp"
#include "wmr/control/laws/nonlinear_tracking.hpp"
#include "wmr/control/laws/nonsmooth_time_varying.hpp"
#include "wmr/control/laws/polar_coordinates.hpp"
#include "wmr/control/laws/smooth_time_varying.hpp"

namespace wmr::control {

namespace {

template <class Law>
LawDescriptor describe(std::string_view title) {
  return {
      Law::kName, Law::kKind, title, &param_specs<typename Law::Params>,
      [](const ParamMap& overrides) -> std::unique_ptr<ControlLaw> {
        return std::make_unique<Law>(params_from_map<typename Law::Params>(Law::kName, overrides));
      }};
}

const std::vector<LawDescriptor>& table() {
  static const std::vector<LawDescriptor> laws = {
      // Trajectory tracking (Sec. 5, and point B of Sec. 3.3)
      describe<LinearTracking>("linear tracking (5.10) with gains (5.9)"),
      describe<NonlinearTracking>("nonlinear tracking (5.11)-(5.12), Samson"),
      describe<DflTracking>("dynamic feedback linearisation (5.15) with PD (5.18)"),
      describe<IoLinearization>("point-B input-output linearisation (Sec. 3.3)"),
      // Posture stabilisation (Sec. 6)
      describe<SmoothTimeVarying>("smooth time-varying (6.1)-(6.3), Samson"),
      describe<NonsmoothTimeVarying>("nonsmooth time-varying on the chained form (6.4)-(6.9)"),
      describe<PolarCoordinates>("polar coordinates (6.10)-(6.11), Aicardi"),
      describe<DflPosture>("dynamic feedback linearisation (5.15), (6.12)-(6.15), Theorem 6.4"),
  };
  return laws;
}

}  // namespace

std::span<const LawDescriptor> registered_laws() {
  return table();
}

const LawDescriptor& find_law(std::string_view name) {
  for (const auto& d : table()) {
    if (d.name == name) return d;
  }
  std::string list;
  for (const auto& d : table()) {
    if (!list.empty()) list += ", ";
    list += d.name;
  }
  throw std::invalid_argument("unknown control law '" + std::string(name) +
                              "'; expected one of: " + list);
}

std::unique_ptr<ControlLaw> make_law(std::string_view name, const ParamMap& overrides) {
  return find_law(name).make(overrides);
}

}  // namespace wmr::control
