#pragma once
// Tiny scenes for the set-cover planner tests (candidates, relaxed bound,
// planner, scale planner): a few dozen ROI points and ~30 grid candidates, so
// that exhaustive search over candidate subsets (Exhaustive) is a cheap reference.

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "bounds_check.hpp"
#include "vantage/coverage/bitset.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::planning::testing {

using geometry::DegToRad;

// A narrow depth camera (reduced FOV given explicitly): 40 x 30 deg, 0.3-3.5 m,
// 2 cm margins.
inline geometry::FovLimits NarrowFov() {
  geometry::FovLimits f;
  f.x_min = 0.3;
  f.x_max = 3.5;
  f.tan_half_h = std::tan(DegToRad(20.0));
  f.tan_half_v = std::tan(DegToRad(15.0));
  f.margin_y = 0.02;
  f.margin_z = 0.02;
  return f;
}

// An L-shaped rail (two walls, one corner with a bisector zone) at 2.2 m around
// a 1.6 x 1.2 x 0.6 m ROI on a 0.2-0.3 m grid; no occlusion.
inline geometry::Scene CornerScene() {
  geometry::Scene s;
  s.name = "corner";
  s.source_path = "corner.yaml";
  s.rails.emplace_back(
      "wall",
      std::vector<Eigen::Vector3d>{{2.0, -0.5, 2.2}, {-0.5, -0.5, 2.2}, {-0.5, 1.7, 2.2}},
      /*closed=*/false, geometry::InwardSide::kRight, 0.05);
  s.camera.explicit_reduced = NarrowFov();
  s.bounds.pitch_min = DegToRad(20.0);
  s.bounds.pitch_max = DegToRad(40.0);
  s.bounds.yaw_offset_min = DegToRad(-40.0);
  s.bounds.yaw_offset_max = DegToRad(40.0);
  s.roi.step_m = 0.3;
  geometry::RoiBox box;
  box.min = {0.0, 0.0, 0.6};
  box.max = {1.5, 1.2, 1.2};
  s.roi.boxes.push_back(box);
  s.requirements.occlusion = false;
  return s;
}

// A random tiny scene: a straight or L-shaped rail at a random height, a random
// small ROI in front of it, random pitch/yaw bounds. Deterministic in `seed`.
inline geometry::Scene RandomTinyScene(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  geometry::Scene s;
  s.name = "random-" + std::to_string(seed);
  const double h = 1.8 + 0.8 * u(rng);
  const bool corner = u(rng) < 0.5;
  std::vector<Eigen::Vector3d> v;
  if (corner)
    v = {{2.2, -0.4, h}, {-0.4, -0.4, h}, {-0.4, 1.8, h}};
  else
    v = {{-0.5, -0.6, h}, {2.3, -0.6, h}};
  // Inward = towards the ROI: right of the corner rail's travel, left of the
  // straight one's.
  s.rails.emplace_back(
      "r", v, false, corner ? geometry::InwardSide::kRight : geometry::InwardSide::kLeft,
      0.05);
  geometry::FovLimits f = NarrowFov();
  f.tan_half_h = std::tan(DegToRad(15.0 + 15.0 * u(rng)));
  f.tan_half_v = std::tan(DegToRad(12.0 + 10.0 * u(rng)));
  f.x_max = 2.5 + 1.5 * u(rng);
  s.camera.explicit_reduced = f;
  s.bounds.pitch_min = DegToRad(10.0 + 20.0 * u(rng));
  s.bounds.pitch_max = s.bounds.pitch_min + DegToRad(10.0 + 20.0 * u(rng));
  s.bounds.yaw_offset_min = DegToRad(-30.0 - 30.0 * u(rng));
  s.bounds.yaw_offset_max = DegToRad(30.0 + 30.0 * u(rng));
  s.roi.step_m = 0.3;
  geometry::RoiBox box;
  box.min = {0.1 + 0.3 * u(rng), 0.1 + 0.3 * u(rng), 0.6 + 0.3 * u(rng)};
  box.max = box.min +
            Eigen::Vector3d(0.9 + 0.6 * u(rng), 0.6 + 0.6 * u(rng), 0.3 + 0.3 * u(rng));
  s.roi.boxes.push_back(box);
  s.requirements.occlusion = false;
  return s;
}

// `scene` with a ceiling surface at 2.6 m over its ROI's xy extent (0.75 m
// spacing: 6 positions) looking straight down, turned 0-90 deg from +x, and the
// rail restricted to its own tighter bounds (pitch 25-35, yaw -20-20 deg).
inline geometry::Scene WithCeilingAndRailBounds(geometry::Scene s) {
  const geometry::RoiBox& roi = s.roi.boxes.front();
  s.surfaces.push_back(geometry::Surface::Ceiling("ceiling",
                                                  {{roi.min.x(), roi.min.y()},
                                                   {roi.max.x(), roi.min.y()},
                                                   {roi.max.x(), roi.max.y()},
                                                   {roi.min.x(), roi.max.y()}},
                                                  2.6, 0.0, 0.75));
  s.surface_bounds = {WithAngles(s.bounds, 90.0, 90.0, 0.0, 90.0)};
  const geometry::StateBounds rail = WithAngles(s.bounds, 25.0, 35.0, -20.0, 20.0);
  s.rail_bounds.assign(s.rails.size(), rail);
  return s;
}

// CornerScene plus a second, straight rail (2, 2) -> (0, 2) at 2 m with its own
// bounds: pitch [pitch_lo, pitch_hi], yaw offset [yaw_lo, yaw_hi] (deg); the
// first rail keeps the global bounds.
inline geometry::Scene TwoRailsWithOwnBounds(double pitch_lo, double pitch_hi,
                                             double yaw_lo, double yaw_hi) {
  geometry::Scene scene = CornerScene();
  scene.rails.emplace_back("second",
                           std::vector<Eigen::Vector3d>{{2.0, 2.0, 2.0}, {0.0, 2.0, 2.0}},
                           false, geometry::InwardSide::kLeft, 0.05);
  scene.rail_bounds = {scene.bounds,
                       WithAngles(scene.bounds, pitch_lo, pitch_hi, yaw_lo, yaw_hi)};
  return scene;
}

// Exhaustive minimum number of the sets whose union meets `need` k times;
// 99 when more than max_size are needed.
inline int Exhaustive(const std::vector<coverage::Bitset>& sets,
                      const std::vector<int>& need, int max_size) {
  const int n = static_cast<int>(sets.size());
  std::vector<int> count(need.size(), 0);
  for (int size = 0; size <= max_size; ++size) {
    bool found = false;
    std::function<void(int, int)> rec = [&](int from, int left) {
      if (found) return;
      if (left == 0) {
        bool ok = true;
        for (size_t e = 0; e < need.size() && ok; ++e) ok = count[e] >= need[e];
        found = ok;
        return;
      }
      for (int j = from; j < n && !found; ++j) {
        for (size_t e : sets[j].Indices()) ++count[e];
        rec(j + 1, left - 1);
        for (size_t e : sets[j].Indices()) --count[e];
      }
    };
    rec(0, size);
    if (found) return size;
  }
  return 99;
}

}  // namespace vantage::planning::testing
