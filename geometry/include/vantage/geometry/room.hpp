#pragma once
// Room geometry in the world frame (m): the solids that block the view. Every
// primitive can be turned into triangles for ray casting.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "vantage/geometry/shell.hpp"

namespace vantage::geometry {

// A box rotated by `yaw` (rad) about the world z axis through its centre.
struct Box {
  std::string name;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Constant(0.5);
  double yaw = 0.0;
  bool Contains(const Eigen::Vector3d& p_world) const;
  // The footprint's four corners in world xy, in the box frame's order
  // (-x,-y), (+x,-y), (+x,+y), (-x,+y): counter-clockwise.
  std::vector<Eigen::Vector2d> FloorCorners() const;
};

// A simple floor-plan polygon (xy, CCW or CW) extruded from z_min to z_max.
struct ExtrudedPolygon {
  std::string name;
  std::vector<Eigen::Vector2d> xy;
  double z_min = 0.0;
  double z_max = 1.0;
  bool Contains(const Eigen::Vector3d& p_world) const;
};

struct TriangleMesh {
  std::string name;  // the file it came from, or the primitive's name
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices

  void Append(const TriangleMesh& other);
  size_t num_triangles() const { return triangles.size(); }
};

TriangleMesh Triangulate(const Box& box);
// Ear-clipped caps plus side quads; precondition: simple polygon, >= 3 vertices.
TriangleMesh Triangulate(const ExtrudedPolygon& prism);

// How a mesh file became its Room::meshes entry (for reports).
struct MeshFileInfo {
  size_t file_triangles = 0;  // triangles read (faces split into triangles)
  double deviation_m = 0.0;   // decimation's deviation (DecimateMesh); 0: not decimated
};

struct Room {
  std::vector<Box> boxes;
  std::vector<ExtrudedPolygon> prisms;
  std::vector<TriangleMesh> meshes;      // loaded from files (OBJ/PLY/OFF/STL)
  std::vector<MeshFileInfo> mesh_files;  // one per mesh, same order
  std::optional<RoomShell> shell;        // walls, floor and ceiling (shell.hpp)

  bool empty() const {
    return boxes.empty() && prisms.empty() && meshes.empty() && !shell;
  }
  // Everything as one triangle soup (for Embree and the naive reference), the
  // shell included.
  TriangleMesh Triangulate() const;
  // True when p is inside a box or prism (meshes are surfaces: not tested).
  bool InsideSolid(const Eigen::Vector3d& p_world) const;
};

}  // namespace vantage::geometry
