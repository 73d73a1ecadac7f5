#pragma once
// The room shell (scene key `room.shell`): floor polygons in world xy (m) with
// optional holes, the floor at z = 0 and a flat ceiling. Every polygon edge is
// a wall from the floor to the ceiling. Walls, floor and ceiling occlude: they
// are part of Room::Triangulate(), which every ray caster and the depth
// simulation use. A wall has no thickness; a camera mounted on a wall is not
// occluded by it because the ray caster shortens every segment at its origin
// (coverage::kSegmentEpsilon).

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace vantage::geometry {

struct TriangleMesh;

struct RoomShell {
  // Simple polygons, pairwise disjoint; holes lie inside a floor polygon and are
  // pairwise disjoint. Orientation as given (CW or CCW).
  std::vector<std::vector<Eigen::Vector2d>> floors;
  std::vector<std::vector<Eigen::Vector2d>> holes;
  double ceiling_m = 2.5;  // ceiling height above the floor (z = 0), > 0

  // Every wall as a segment in xy: the edges of every floor polygon and hole.
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> Walls() const;
  // Euclidean xy distance from p to the nearest wall segment.
  double DistanceToWalls(const Eigen::Vector2d& p_world) const;
  // p inside a floor polygon and not inside a hole; points within `tol` of a
  // wall count as inside.
  bool ContainsXy(const Eigen::Vector2d& p_world, double tol) const;
  // Minimum and maximum corner of the floor polygons (xy).
  std::pair<Eigen::Vector2d, Eigen::Vector2d> Bounds() const;
};

// Floor and ceiling (ear-clipped floor polygons; a hole is capped too, which
// no ray from inside the room can reach past the hole's walls) and the walls,
// two triangles each.
TriangleMesh Triangulate(const RoomShell& shell);

// Distance from p to the segment [a, b] (a == b: to the point).
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b);

// Even-odd point-in-polygon; points within `tol` of an edge count as inside.
bool InPolygonXy(const std::vector<Eigen::Vector2d>& xy, const Eigen::Vector2d& p,
                 double tol);

}  // namespace vantage::geometry
