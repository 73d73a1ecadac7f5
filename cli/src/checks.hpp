#pragma once
// Range checks of numeric options with messages a user can act on:
// "--k: must be >= 1 (got 0)" (CLI11's own print the type's whole range).

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace vantage::cli {
namespace detail {

inline std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A validator accepting numbers x with lo <op> x (and x <= hi when hi is given).
inline CLI::Validator RangeCheck(double lo, bool lo_strict, double hi) {
  std::string desc = (lo_strict ? "> " : ">= ") + Num(lo);
  if (std::isfinite(hi)) desc += " and <= " + Num(hi);
  return CLI::Validator(
      [lo, lo_strict, hi](std::string& text) -> std::string {
        double v = 0.0;
        size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return "must be a number (got " + text + ")";
        }
        if (used != text.size()) return "must be a number (got " + text + ")";
        const bool low_ok = lo_strict ? v > lo : v >= lo;
        if (!low_ok || !std::isfinite(v))
          return std::string("must be ") + (lo_strict ? "> " : ">= ") + Num(lo) +
                 " (got " + text + ")";
        if (v > hi) return "must be <= " + Num(hi) + " (got " + text + ")";
        return {};
      },
      desc, "RANGE");
}

}  // namespace detail

// x > 0 (finite).
inline CLI::Validator Positive() { return detail::RangeCheck(0.0, true, INFINITY); }
// x >= 0 (finite).
inline CLI::Validator NonNegative() { return detail::RangeCheck(0.0, false, INFINITY); }
// x >= lo (finite).
inline CLI::Validator AtLeast(double lo) {
  return detail::RangeCheck(lo, false, INFINITY);
}
// lo <= x <= hi.
inline CLI::Validator Between(double lo, double hi) {
  return detail::RangeCheck(lo, false, hi);
}

}  // namespace vantage::cli
