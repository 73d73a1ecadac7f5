#include "vantage/geometry/scene.hpp"

namespace vantage::geometry {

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
