#pragma once
// Files use metres and degrees; code uses metres and radians. Convert once, at I/O.

#include <numbers>

namespace vantage::geometry {

constexpr double kPi = std::numbers::pi;
constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle to (-pi, pi].
double WrapAngle(double rad);

}  // namespace vantage::geometry
