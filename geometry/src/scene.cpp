#include "vantage/geometry/scene.hpp"

namespace vantage::geometry {

const Rail* Scene::FindRail(const std::string& id) const {
  for (const auto& r : rails)
    if (r.id() == id) return &r;
  return nullptr;
}

}  // namespace vantage::geometry
