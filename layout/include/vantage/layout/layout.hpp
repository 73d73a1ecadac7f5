#pragma once
// A camera layout: the cameras to install, each with its world pose and, when it
// sits on a rail, its rail state. Plain data, const => thread-safe. File format:
// docs/layout-format.md (layout_io.hpp); units here are metres and radians.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vantage/geometry/pose.hpp"
#include "vantage/geometry/rail.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/geometry/surface.hpp"

namespace vantage::layout {

// Where on which rail a camera is mounted.
struct RailPlacement {
  std::string rail_id;        // a Rail::id() of the scene
  geometry::RailState state;  // s (m), pitch and yaw_offset (rad)
};

// Where on which mounting surface a camera is mounted (geometry/surface.hpp).
struct SurfacePlacement {
  std::string surface_id;        // a Surface::id() of the scene
  geometry::SurfaceState state;  // u, v (m), pitch and yaw_offset (rad)
};

struct PlacedCamera {
  std::string id;                                      // unique within the layout
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world frame, m
  geometry::YawPitchRoll orientation;                  // rad, see pose.hpp
  std::optional<RailPlacement> rail;                   // absent: free-standing
  std::optional<SurfacePlacement> surface;             // on a surface (never with `rail`)

  geometry::Pose world_T_camera() const {
    return geometry::MakeWorldTCamera(position, orientation);
  }
};

// Who made the layout and how; all optional, carried through files unchanged.
struct LayoutMetadata {
  std::string method;                   // e.g. "pso", "ilp", "hand"; empty = unknown
  std::optional<uint64_t> seed;         // the seed of a stochastic method
  std::optional<int> lower_bound;       // proven minimum number of cameras, if any
  std::string created_by;               // program and version, e.g. "vantage 0.1.0"
  std::string created_at;               // ISO 8601 time stamp, free text
  std::string notes;                    // free text
  std::map<std::string, double> stats;  // numbers the producer measured (runtime_s...)
};

struct Layout {
  static constexpr int kCurrentVersion = 1;  // the newest file version written

  int version = kCurrentVersion;
  std::string scene;  // the scene it was planned for: a path (relative to the
                      // layout file) or a name; informative, not resolved here
  std::vector<PlacedCamera> cameras;
  LayoutMetadata metadata;

  // world_T_camera of every camera, in order.
  std::vector<geometry::Pose> Poses() const;
  // nullptr when no camera has this id.
  const PlacedCamera* Find(const std::string& id) const;
};

// A camera on `rail` in `state`: position and orientation from Rail::WorldTCamera.
PlacedCamera MakeRailCamera(std::string id, const geometry::Rail& rail,
                            const geometry::RailState& state);

// A camera on `surface` in `state`: position and orientation from
// Surface::WorldTCamera.
PlacedCamera MakeSurfaceCamera(std::string id, const geometry::Surface& surface,
                               const geometry::SurfaceState& state);

// Cameras whose mount state lies outside its rail's or surface's bounds
// (Scene::RailBounds / SurfaceBounds; slack 1e-6 rad for rounded files), one
// message each, in camera order, e.g. `cam2: pitch 35 deg outside rail "wall"'s
// [10, 20] deg`. Mounts unknown to the scene and free-standing cameras are skipped
// (ValidateAgainstScene reports unknown ids).
std::vector<std::string> OutOfBounds(const Layout& layout, const geometry::Scene& scene);

// A rail camera's state as the optimisers produce it: the same two fields as
// PlacedCamera::rail, so one type.
using RailCameraState = RailPlacement;

// A layout of rail cameras for `scene`; ids are "cam1", "cam2", ... in order and
// `scene` is scene.source_path (or scene.name when that is empty). Throws
// std::invalid_argument when a rail id is not in the scene (a programming error:
// optimisers only produce states of existing rails).
Layout LayoutFromRailStates(const geometry::Scene& scene,
                            const std::vector<RailCameraState>& states);

}  // namespace vantage::layout
