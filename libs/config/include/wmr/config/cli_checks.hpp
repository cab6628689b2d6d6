#pragma once
/// @file Checks for the numbers given on command lines and in the environment, so that every one
/// is refused with the option, the value and the range before it reaches a conversion (CLI11
/// reads integers with strtoll base 0, so `010` would be octal 8 and `-1` a huge unsigned; its
/// Range passes NaN; a double of 1e300 seconds overflows a chrono cast). Header-only: include it
/// where CLI11 is used.
///
///   app.add_option("--grace-s", o.grace_s, "...")->check(wmr::config::cli::seconds(0, 60));
///   app.add_option("--domain", o.domain, "...")->transform(wmr::config::cli::integer(0, 232));

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wmr/util/format.hpp"

namespace wmr::config {

/// `text` as an integer in [lo, hi], decimal digits only (no sign, space or prefix; leading zeros
/// are read as decimal: `010` is 10). @throws std::invalid_argument "WHAT = 'TEXT': expected an
/// integer LO..HI in decimal digits".
inline std::uint64_t parse_decimal(std::string_view text, std::string_view what, std::uint64_t lo,
                                   std::uint64_t hi) {
  const auto bad = [&] {
    return std::invalid_argument(std::string(what) + " = '" + std::string(text) +
                                 "': expected an integer " + std::to_string(lo) + ".." +
                                 std::to_string(hi) + " in decimal digits");
  };
  if (text.empty()) throw bad();
  std::uint64_t v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') throw bad();
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (v > (UINT64_MAX - digit) / 10) throw bad();  // before it can wrap
    v = v * 10 + digit;
  }
  if (v < lo || v > hi) throw bad();
  return v;
}

/// `text` as a finite number in [lo, hi] (the whole text). @throws std::invalid_argument
/// "WHAT = 'TEXT': expected a finite number in [LO, HI] UNIT".
inline double parse_number(std::string_view text, std::string_view what, double lo, double hi,
                           std::string_view unit = "") {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v) || v < lo ||
      v > hi) {
    throw std::invalid_argument(std::string(what) + " = '" + std::string(text) +
                                "': expected a finite number in [" + format_number(lo) + ", " +
                                format_number(hi) + "]" +
                                (unit.empty() ? "" : " " + std::string(unit)));
  }
  return v;
}

namespace cli {

/// For ->transform(): an integer in [lo, hi] in decimal digits, passed on without leading zeros
/// (so that CLI11 does not read `010` as octal). CLI11 prefixes the option's name.
inline CLI::Validator integer(std::uint64_t lo, std::uint64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) {
        try {
          s = std::to_string(parse_decimal(s, "", lo, hi));
        } catch (const std::invalid_argument& e) {
          return std::string(e.what()).substr(3);  // "'TEXT': expected ..."
        }
        return std::string();
      },
      "INT in " + std::to_string(lo) + ".." + std::to_string(hi));
}

/// For ->check(): a finite number in [lo, hi] (`unit` in the message, e.g. "s").
inline CLI::Validator number(double lo, double hi, std::string unit = "") {
  return CLI::Validator(
      [lo, hi, unit](std::string& s) {
        try {
          (void)parse_number(s, "", lo, hi, unit);
        } catch (const std::invalid_argument& e) {
          return std::string(e.what()).substr(3);  // "'TEXT': expected ..."
        }
        return std::string();
      },
      "NUMBER in [" + format_number(lo) + ", " + format_number(hi) + "]" +
          (unit.empty() ? "" : " " + unit));
}

/// The longest wait any option takes: one day, as a task step (task::kMaxStepDurationS).
inline constexpr double kMaxSeconds = 86400.0;

/// A duration in seconds in [lo, hi].
inline CLI::Validator seconds(double lo = 0.0, double hi = kMaxSeconds) {
  return number(lo, hi, "s");
}

}  // namespace cli
}  // namespace wmr::config
