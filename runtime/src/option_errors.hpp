#pragma once
// Collects the problems of an options struct for its validate(): every problem
// as "<what> (got <value>)", joined by "; ". Not thread-safe (one per call).

#include <cmath>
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
