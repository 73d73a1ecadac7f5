#include "vantage/layout/layout.hpp"

#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "vantage/geometry/units.hpp"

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

PlacedCamera MakeSurfaceCamera(std::string id, const geometry::Surface& surface,
                               const geometry::SurfaceState& state) {
  PlacedCamera camera;
  camera.id = std::move(id);
  camera.position = surface.PositionAt(state.u, state.v);
  camera.orientation = surface.Orientation(state);
  camera.surface = SurfacePlacement{surface.id(), state};
  return camera;
}

namespace {

constexpr double kBoundSlack_rad = 1e-6;  // files round angles to 1e-9 deg

std::string Deg(double rad) {
  std::ostringstream out;
  out << std::setprecision(6) << geometry::RadToDeg(rad);
  return out.str();
}

// Appends a message per angle of (pitch, yaw_offset) outside `b`.
void CheckAngles(const std::string& camera, const std::string& mount, double pitch,
                 double yaw_offset, const geometry::StateBounds& b,
                 std::vector<std::string>* out) {
  auto check = [&](const char* what, double v, double lo, double hi) {
    if (v >= lo - kBoundSlack_rad && v <= hi + kBoundSlack_rad) return;
    out->push_back(camera + ": " + what + " " + Deg(v) + " deg outside " + mount +
                   "'s [" + Deg(lo) + ", " + Deg(hi) + "] deg");
  };
  check("pitch", pitch, b.pitch_min, b.pitch_max);
  check("yaw offset", yaw_offset, b.yaw_offset_min, b.yaw_offset_max);
}

}  // namespace

std::vector<std::string> OutOfBounds(const Layout& layout, const geometry::Scene& scene) {
  std::vector<std::string> out;
  for (const PlacedCamera& c : layout.cameras) {
    if (c.rail) {
      const int r = scene.RailIndex(c.rail->rail_id);
      if (r >= 0)
        CheckAngles(c.id, "rail \"" + c.rail->rail_id + "\"", c.rail->state.pitch,
                    c.rail->state.yaw_offset, scene.RailBounds(r), &out);
    } else if (c.surface) {
      const int f = scene.SurfaceIndex(c.surface->surface_id);
      if (f >= 0)
        CheckAngles(c.id, "surface \"" + c.surface->surface_id + "\"",
                    c.surface->state.pitch, c.surface->state.yaw_offset,
                    scene.SurfaceBounds(f), &out);
    }
  }
  return out;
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
