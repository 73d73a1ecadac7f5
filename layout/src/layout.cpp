#include "vantage/layout/layout.hpp"

#include <stdexcept>
#include <utility>

namespace vantage::layout {

std::vector<geometry::Pose> Layout::Poses() const {
  std::vector<geometry::Pose> poses;
  poses.reserve(cameras.size());
  for (const auto& c : cameras) poses.push_back(c.world_T_camera());
  return poses;
}

const PlacedCamera* Layout::Find(const std::string& id) const {
  for (const auto& c : cameras)
    if (c.id == id) return &c;
  return nullptr;
}

PlacedCamera MakeRailCamera(std::string id, const geometry::Rail& rail,
                            const geometry::RailState& state) {
  PlacedCamera camera;
  camera.id = std::move(id);
  camera.position = rail.PositionAt(state.s);
  camera.orientation = rail.Orientation(state);
  camera.rail = RailPlacement{rail.id(), state};
  return camera;
}

Layout LayoutFromRailStates(const geometry::Scene& scene,
                            const std::vector<RailCameraState>& states) {
  Layout layout;
  layout.scene = scene.source_path.empty() ? scene.name : scene.source_path;
  layout.cameras.reserve(states.size());
  for (size_t i = 0; i < states.size(); ++i) {
    const geometry::Rail* rail = scene.FindRail(states[i].rail_id);
    if (rail == nullptr)
      throw std::invalid_argument("LayoutFromRailStates: no rail '" + states[i].rail_id +
                                  "' in the scene");
    layout.cameras.push_back(
        MakeRailCamera("cam" + std::to_string(i + 1), *rail, states[i].state));
  }
  return layout;
}

}  // namespace vantage::layout
