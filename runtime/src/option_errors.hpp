#pragma once
// Collects the problems of an options struct for its validate(), most as
// "<name> must be <what> (got <value>)", joined by "; ". Not thread-safe (one
// per call).
//
// Positive, NonNegative and Finite also reject infinity; Above, AtLeast and
// InRange only what their bounds exclude (+inf passes Above(name, v, 0.0)). All
// of them reject NaN.

#include <cassert>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

namespace vantage::runtime::detail {

class OptionErrors {
 public:
  void Positive(const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      err_ << name << " must be > 0 (got " << v << "); ";
  }
  void NonNegative(const char* name, double v) {
    if (!(v >= 0.0) || !std::isfinite(v))
      err_ << name << " must be >= 0 (got " << v << "); ";
  }
  void Finite(const char* name, double v) {
    if (!std::isfinite(v)) err_ << name << " must be finite (got " << v << "); ";
  }
  // v > lo.
  template <typename T>
  void Above(const char* name, T v, T lo) {
    if (!(v > lo)) err_ << name << " must be > " << lo << " (got " << v << "); ";
  }
  // v >= lo.
  template <typename T>
  void AtLeast(const char* name, T v, T lo) {
    if (!(v >= lo)) err_ << name << " must be >= " << lo << " (got " << v << "); ";
  }
  // v in the interval from lo to hi; `interval` is how the message writes it,
  // and its brackets say which ends are included: "[0, 1]", "(0, pi/2)".
  void InRange(const char* name, double v, double lo, double hi, const char* interval) {
    const size_t n = std::strlen(interval);
    assert(n >= 2 && (interval[0] == '[' || interval[0] == '(') &&
           (interval[n - 1] == ']' || interval[n - 1] == ')'));
    const bool lo_ok = interval[0] == '[' ? v >= lo : v > lo;
    const bool hi_ok = interval[n - 1] == ']' ? v <= hi : v < hi;
    if (!(lo_ok && hi_ok))
      err_ << name << " must be in " << interval << " (got " << v << "); ";
  }
  // The problems of a nested options struct, as "<name>: <problems>".
  void Nested(const char* name, const std::string& problems) {
    if (!problems.empty()) err_ << name << ": " << problems << "; ";
  }
  // For the checks that need their own wording; end each with "; ".
  std::ostringstream& stream() { return err_; }
  // Empty when everything is valid.
  std::string str() const {
    std::string s = err_.str();
    if (s.size() >= 2) s.resize(s.size() - 2);
    return s;
  }

 private:
  std::ostringstream err_;
};

}  // namespace vantage::runtime::detail
