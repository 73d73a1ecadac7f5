#include "vantage/geometry/scene.hpp"

#include <algorithm>
#include <cmath>

namespace vantage::geometry {

bool RoiShapeBounds(const RoiSpec& roi, const Room& room, Eigen::Vector3d* lo_out,
                    Eigen::Vector3d* hi_out) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  const auto add_xy = [&](const Eigen::Vector2d& xy) {
    lo.head<2>() = lo.head<2>().cwiseMin(xy);
    hi.head<2>() = hi.head<2>().cwiseMax(xy);
  };
  for (const RoiBox& b : roi.boxes) {
    lo = lo.cwiseMin(b.min);
    hi = hi.cwiseMax(b.max);
  }
  for (const RoiPolygon& poly : roi.polygons) {
    for (const Eigen::Vector2d& xy : poly.xy) add_xy(xy);
    lo.z() = std::min(lo.z(), poly.z_min);
    hi.z() = std::max(hi.z(), poly.z_max);
  }
  if (roi.from_room && room.shell) {
    const auto [floor_lo, floor_hi] = room.shell->Bounds();
    add_xy(floor_lo);
    add_xy(floor_hi);
    lo.z() = std::min(lo.z(), roi.from_room->z_min);
    hi.z() = std::max(hi.z(), roi.from_room->z_max);
  }
  if (roi.boxes.empty() && roi.polygons.empty() && !(roi.from_room && room.shell))
    return false;
  *lo_out = lo;
  *hi_out = hi;
  return true;
}

const Rail* Scene::FindRail(const std::string& id) const {
  for (const auto& r : rails)
    if (r.id() == id) return &r;
  return nullptr;
}

}  // namespace vantage::geometry
