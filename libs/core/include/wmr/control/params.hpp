#pragma once
/// @file Law parameters: a name → value map from tasks and the command line, bound to each
/// law's typed Params struct by a table of fields, each with its rule, validated once at
/// configuration.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/util/format.hpp"

namespace wmr::control {

/// Parameter overrides by name, e.g. {"zeta", 0.7}. Booleans are 0 or 1.
using ParamMap = std::map<std::string, double, std::less<>>;

/// Description of one parameter, for help texts, the registry and error messages.
struct ParamSpec {
  std::string name;
  double default_value = 0.0;
  std::string unit;  ///< e.g. "m/s", "1/s", "-" for dimensionless
  std::string doc;   ///< meaning and the equation it comes from
};

/// The simple rule of a field (besides being finite), checked by check_fields(). A law's own
/// conditions, e.g. (6.13)–(6.14), are checked by its Params::validate().
enum class Rule : std::uint8_t {
  kPositive,  ///< name > 0
  kFraction,  ///< 0 < name < 1
  kFlag,      ///< 0 or 1
  kNonZero,   ///< name != 0
};

/// One field of a Params struct: its name, where it lives, its unit, meaning and rule.
template <class P>
struct Field {
  std::string_view name;
  double P::*member;
  std::string_view unit;
  std::string_view doc;
  Rule rule = Rule::kPositive;
};

using wmr::format_number;

/// Throws std::invalid_argument("law 'L': parameter 'name' = value: expected <rule>").
[[noreturn]] void throw_bad_param(std::string_view law, std::string_view name, double value,
                                  std::string_view rule);

/// Throws throw_bad_param unless `value` is finite and keeps `rule`; the expected rule is followed
/// by the field's `doc` in parentheses, e.g. "k1 > 0 (gain k1 > 0 on rho (6.11))".
void check_rule(std::string_view law, std::string_view name, double value, Rule rule,
                std::string_view doc);

/// Checks every field of `p` against its rule, in the order of P::fields().
template <class P>
void check_fields(std::string_view law, const P& p) {
  for (const auto& f : P::fields()) check_rule(law, f.name, p.*(f.member), f.rule, f.doc);
}

/// P::validate() where P has one (it checks the fields and the law's own conditions), else
/// check_fields().
/// @throws std::invalid_argument naming the value and the rule it breaks.
template <class P>
void validate_params(std::string_view law, const P& p) {
  if constexpr (requires { p.validate(); }) {
    p.validate();
  } else {
    check_fields(law, p);
  }
}

/// Throws for a key not in `known`, listing the accepted names.
[[noreturn]] void throw_unknown_param(std::string_view law, std::string_view key,
                                      const std::vector<std::string_view>& known);

/// Builds P from its defaults overridden by `overrides`.
/// @throws std::invalid_argument for an unknown name (the accepted ones are listed), or whatever
///         validate_params() rejects (it names the value and the rule).
template <class P>
P params_from_map(std::string_view law, const ParamMap& overrides) {
  P p{};
  const auto fields = P::fields();
  for (const auto& [key, value] : overrides) {
    bool found = false;
    for (const auto& f : fields) {
      if (f.name == key) {
        p.*(f.member) = value;
        found = true;
        break;
      }
    }
    if (!found) {
      std::vector<std::string_view> known;
      for (const auto& f : fields) known.push_back(f.name);
      throw_unknown_param(law, key, known);
    }
  }
  validate_params(law, p);
  return p;
}

/// The ParamSpec list of P (defaults taken from a default-constructed P).
template <class P>
std::vector<ParamSpec> param_specs() {
  const P p{};
  std::vector<ParamSpec> specs;
  for (const auto& f : P::fields()) {
    specs.push_back({std::string(f.name), p.*(f.member), std::string(f.unit), std::string(f.doc)});
  }
  return specs;
}

}  // namespace wmr::control
