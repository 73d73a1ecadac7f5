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
  const int i = RailIndex(id);
  return i < 0 ? nullptr : &rails[i];
}

const Surface* Scene::FindSurface(const std::string& id) const {
  const int i = SurfaceIndex(id);
  return i < 0 ? nullptr : &surfaces[i];
}

int Scene::RailIndex(const std::string& id) const {
  for (size_t i = 0; i < rails.size(); ++i)
    if (rails[i].id() == id) return static_cast<int>(i);
  return -1;
}

int Scene::SurfaceIndex(const std::string& id) const {
  for (size_t i = 0; i < surfaces.size(); ++i)
    if (surfaces[i].id() == id) return static_cast<int>(i);
  return -1;
}

const StateBounds& Scene::RailBounds(size_t rail) const {
  return rail < rail_bounds.size() ? rail_bounds[rail] : bounds;
}

const StateBounds& Scene::SurfaceBounds(size_t surface) const {
  return surface < surface_bounds.size() ? surface_bounds[surface] : bounds;
}

}  // namespace vantage::geometry
