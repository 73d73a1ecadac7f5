#pragma once
// A mounting surface: a planar polygon (world frame, m) on which cameras may be
// mounted anywhere, e.g. a ceiling or a wall patch. A camera state on it is
// (u, v, pitch, yaw_offset):
//   (u, v)     = 2-D surface coordinates, m: the point origin + u * u_axis + v * v_axis.
//                A ceiling uses world x and y (origin (0, 0, z)); a patch given by
//                corners uses its first corner as origin, u along the first edge
//                and v = normal x u (up the wall for a vertical patch whose corners
//                run counter-clockwise seen from the room).
//   pitch      = rad, positive looks down (as on rails);
//   yaw_offset = rad from the surface's reference yaw, CCW positive: the horizontal
//                part of the normal (a wall patch looks away from the wall), or
//                `yaw_ref` where the normal is vertical (a ceiling).
// Immutable after construction: const => thread-safe.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vantage/geometry/pose.hpp"

namespace vantage::geometry {

struct SurfaceState {
  double u = 0.0;           // m, surface coordinate
  double v = 0.0;           // m, surface coordinate
  double pitch = 0.0;       // rad, positive looks down
  double yaw_offset = 0.0;  // rad from the reference yaw, CCW positive
};

enum class SurfaceKind { kCeiling, kPatch };

class Surface {
 public:
  // A ceiling: polygon `xy` (world x, y; >= 3 vertices, simple, non-zero area) at
  // height z, looking down; yaw offsets from `yaw_ref` (rad, world yaw).
  static Surface Ceiling(std::string id, std::vector<Eigen::Vector2d> xy, double z,
                         double yaw_ref, double spacing_m);
  // A planar patch through `corners` (>= 3, planar, simple; checked by the scene
  // validator); its normal follows the right-hand rule of the corner order and
  // points where the cameras look.
  static Surface Patch(std::string id, std::vector<Eigen::Vector3d> corners,
                       double yaw_ref, double spacing_m);

  const std::string& id() const { return id_; }
  SurfaceKind kind() const { return kind_; }
  double spacing_m() const { return spacing_m_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  const Eigen::Vector3d& u_axis() const { return u_axis_; }
  const Eigen::Vector3d& v_axis() const { return v_axis_; }
  const Eigen::Vector3d& normal() const { return normal_; }  // unit, where cameras look
  double base_yaw() const { return base_yaw_; }              // world yaw of offset 0
  const std::vector<Eigen::Vector2d>& polygon_uv() const { return polygon_uv_; }
  // The polygon's corners in the world frame.
  std::vector<Eigen::Vector3d> CornersWorld() const;

  Eigen::Vector3d PositionAt(double u, double v) const;
  // Inside the polygon or on its boundary, within `tolerance_m`.
  bool Contains(double u, double v, double tolerance_m = 1e-9) const;
  Pose WorldTCamera(const SurfaceState& state) const;
  YawPitchRoll Orientation(const SurfaceState& state) const;

 private:
  Surface() = default;
  void Finish(double yaw_ref);

  std::string id_;
  SurfaceKind kind_ = SurfaceKind::kCeiling;
  double spacing_m_ = 0.5;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_axis_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v_axis_ = Eigen::Vector3d::UnitY();
  Eigen::Vector3d normal_ = -Eigen::Vector3d::UnitZ();
  double base_yaw_ = 0.0;
  std::vector<Eigen::Vector2d> polygon_uv_;
};

// The (u, v) grid of a surface: u = u0 + i step, v = v0 + j step from the minimum
// corner (u0, v0) of its polygon, the points inside the polygon or on its boundary.
// Ascending in u, then v. Precondition: step > 0.
std::vector<Eigen::Vector2d> SurfaceGrid(const Surface& surface, double step_m);

}  // namespace vantage::geometry
