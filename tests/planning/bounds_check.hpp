#pragma once
// The per-mount bounds checks the planner tests share: a state's pitch and yaw
// offset inside a mount's bounds (rad, with `slack` for optimiser rounding).

#include <gtest/gtest.h>

#include <string>

#include "vantage/geometry/scene.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::planning::testing {

// `base` with pitch [pitch_lo, pitch_hi] and yaw offset [yaw_lo, yaw_hi] (deg).
inline geometry::StateBounds WithAngles(geometry::StateBounds base, double pitch_lo,
                                        double pitch_hi, double yaw_lo, double yaw_hi) {
  base.pitch_min = geometry::DegToRad(pitch_lo);
  base.pitch_max = geometry::DegToRad(pitch_hi);
  base.yaw_offset_min = geometry::DegToRad(yaw_lo);
  base.yaw_offset_max = geometry::DegToRad(yaw_hi);
  return base;
}

inline void ExpectWithinBounds(double pitch, double yaw_offset,
                               const geometry::StateBounds& b, const std::string& what,
                               double slack = 1e-9) {
  EXPECT_GE(pitch, b.pitch_min - slack) << what;
  EXPECT_LE(pitch, b.pitch_max + slack) << what;
  EXPECT_GE(yaw_offset, b.yaw_offset_min - slack) << what;
  EXPECT_LE(yaw_offset, b.yaw_offset_max + slack) << what;
}

}  // namespace vantage::planning::testing
