#pragma once
/// @file The shape every law of `wmr/control/laws/` shares, written once: the registry name and
/// kind, the Params validated by the constructor, the ready flag set by reset(), and the checks of
/// step() (not reset → kNotReset, bad input → kInvalidInput, both with a zero command) before the
/// law's own computation. A law derives from LawBase<Law, LawParams>, declares
/// `static constexpr std::string_view kName` and `static constexpr LawKind kKind`, and overrides
/// on_step() (and on_reset() if it keeps a state). Its Params declares fields() with each field's
/// Rule (wmr/control/params.hpp, included here), and validate() only for conditions beyond those
/// rules. What each law computes stays in its own file.

#include <string_view>

#include "wmr/control/control_law.hpp"
#include "wmr/control/params.hpp"

namespace wmr::control {

template <class Law, class LawParams>
class LawBase : public ControlLaw {
 public:
  using Params = LawParams;

  /// @throws std::invalid_argument if `params` is invalid (validate_params(), naming the value
  ///         and the rule it breaks).
  explicit LawBase(const Params& params = {})
      : params_((validate_params(Law::kName, params), params)) {}

  [[nodiscard]] std::string_view name() const final { return Law::kName; }
  [[nodiscard]] LawKind kind() const final { return Law::kKind; }

  /// Not ready until on_reset() returns: a refused start leaves the law refusing to step.
  void reset(const LawStart& start) final {
    ready_ = false;
    on_reset(start);
    ready_ = true;
  }

  [[nodiscard]] LawOutput step(const LawInput& in) noexcept final {
    if (!ready_) return refused(LawStatus::kNotReset);
    if (!valid_input(in)) return refused(LawStatus::kInvalidInput);
    return on_step(in);
  }

  [[nodiscard]] const Params& params() const { return params_; }

 protected:
  /// Clears and initialises the law's state from `start`; nothing by default.
  /// @throws std::invalid_argument when the start is infeasible for the law.
  virtual void on_reset(const LawStart& /*start*/) {}
  /// One step on input already checked by step(). Never throws, never allocates.
  virtual LawOutput on_step(const LawInput& in) noexcept = 0;

 private:
  Params params_;
  bool ready_ = false;
};

}  // namespace wmr::control
