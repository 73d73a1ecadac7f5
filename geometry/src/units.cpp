#include "vantage/geometry/units.hpp"

#include <cmath>

namespace vantage::geometry {

double WrapAngle(double rad) {
  double wrapped = std::remainder(rad, 2.0 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

}  // namespace vantage::geometry
