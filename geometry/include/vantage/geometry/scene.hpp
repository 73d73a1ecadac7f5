#pragma once
// The in-memory scene: everything one planning problem needs. Loaded and
// validated by scene_io.hpp; plain data, const => thread-safe.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "vantage/geometry/camera_model.hpp"
#include "vantage/geometry/rail.hpp"
#include "vantage/geometry/room.hpp"
#include "vantage/geometry/surface.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::geometry {

// Bounds of each camera's state (radians) and the paper's readjust box.
struct StateBounds {
  double pitch_min = DegToRad(10.0);
  double pitch_max = DegToRad(30.0);
  double yaw_offset_min = DegToRad(-70.0);
  double yaw_offset_max = DegToRad(70.0);
  double readjust_s_m = 0.5;               // paper x_b
  double readjust_pitch = DegToRad(15.0);  // paper theta_b
  double readjust_yaw = DegToRad(15.0);    // paper psi_b
};

struct RoiBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

struct RoiPolygon {  // floor polygon with a z range
  std::vector<Eigen::Vector2d> xy;
  double z_min = 0.0;
  double z_max = 0.0;
};

enum class OctomapCells { kFree, kOccupied };

// `roi.from_room`: the room shell's floor (room.shell) eroded in xy by
// `clearance_m` from every wall and by `obstacle_clearance_m` from every
// obstacle's footprint (room boxes, prisms and mesh triangles that reach into
// [z_min, z_max]), extruded over [z_min, z_max]. Euclidean distances, so convex
// corners of an obstacle and reflex corners of the floor erode to arcs. A point
// is in it when its xy lies on the floor (ContainsXy), its distance to every
// wall is >= clearance_m and to every footprint >= obstacle_clearance_m (both
// up to the ROI's kShapeTolerance * step, i.e. boundaries included).
struct RoiFromRoom {
  double clearance_m = 0.3;
  double obstacle_clearance_m = 0.2;
  double z_min = 0.0;
  double z_max = 0.0;
};

// Where the grid lattice lies. kMinCorner: lattice origin = the minimum corner
// of the union of the shapes' bounding boxes. kCellCentred: that corner + step/2
// on every axis. kExplicit: `origin`, anywhere (the lattice is every
// origin + (i, j, k) * step, i, j, k any integers).
enum class GridOrigin { kMinCorner, kCellCentred, kExplicit };

// Region of interest: grid points (x0 + i*step, y0 + j*step, z0 + k*step) inside
// any box/polygon/from_room region, minus exclusions and room solids. Points on
// a shape's boundary are included. Or, with points_file, the file's points
// (not a grid) minus exclusions and room solids.
struct RoiSpec {
  double step_m = 0.1;
  std::vector<RoiBox> boxes;
  std::vector<RoiPolygon> polygons;
  std::optional<RoiFromRoom> from_room;  // needs room.shell
  std::vector<Box> exclusions;
  std::optional<std::string> octomap_file;  // absolute path after loading
  OctomapCells octomap_cells = OctomapCells::kFree;
  GridOrigin origin_mode = GridOrigin::kMinCorner;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // kExplicit only, world, m
  // `roi.points_file` (CSV or PLY), read at load time: world points, m, and
  // their weights (the CSV `weights` column, else empty; kept for later use).
  std::optional<std::string> points_file;  // absolute path
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
};

// The bounding box of the ROI's grid shapes (boxes, polygons, from_room: the
// shell's floor bounds over [z_min, z_max]); false when there are none.
bool RoiShapeBounds(const RoiSpec& roi, const Room& room, Eigen::Vector3d* lo,
                    Eigen::Vector3d* hi);

struct FaceRequirement {
  bool enabled = false;
  double max_angle_rad = 0.5235987755982988;        // 30 deg (paper eq. 8)
  double direction_step_rad = 0.17453292519943295;  // 10 deg
  double height_m = 1.6;  // face height for the 3-D visibility test, m
};

struct Requirements {
  int k = 1;              // every point seen by >= k cameras
  bool occlusion = true;  // cast rays against the room
  FaceRequirement face;
};

struct Scene {
  std::string name;
  std::string source_path;  // the scene file, for messages and relative paths
  Room room;
  std::vector<Rail> rails;
  CameraModel camera;
  StateBounds bounds;  // the global bounds: the default of every rail and surface
  // Per rail / per surface bounds, parallel to `rails` / `surfaces` (the loader
  // fills them, missing keys taken from `bounds`); a scene built in code may leave
  // them empty, and then `bounds` applies. Use RailBounds / SurfaceBounds.
  std::vector<StateBounds> rail_bounds;
  std::vector<Surface> surfaces;  // mounting surfaces (ceilings, wall patches)
  std::vector<StateBounds> surface_bounds;
  RoiSpec roi;
  Requirements requirements;

  const Rail* FindRail(const std::string& id) const;
  const Surface* FindSurface(const std::string& id) const;
  // Index into rails / surfaces, -1 when no such id.
  int RailIndex(const std::string& id) const;
  int SurfaceIndex(const std::string& id) const;
  const StateBounds& RailBounds(size_t rail) const;
  const StateBounds& SurfaceBounds(size_t surface) const;
};

}  // namespace vantage::geometry
