#include "vantage/geometry/shell.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/geometry/room.hpp"

namespace vantage::geometry {

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool InPolygonXy(const std::vector<Eigen::Vector2d>& xy, const Eigen::Vector2d& p,
                 double tol) {
  const size_t n = xy.size();
  if (n < 3) return false;
  for (size_t i = 0, j = n - 1; i < n; j = i++)
    if (SegmentDistance(p, xy[j], xy[i]) <= tol) return true;
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    if ((xy[i].y() > p.y()) != (xy[j].y() > p.y()) &&
        p.x() < (xy[j].x() - xy[i].x()) * (p.y() - xy[i].y()) / (xy[j].y() - xy[i].y()) +
                    xy[i].x())
      inside = !inside;
  }
  return inside;
}

std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> RoomShell::Walls() const {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> out;
  for (const auto* rings : {&floors, &holes})
    for (const auto& ring : *rings)
      for (size_t i = 0, n = ring.size(); i < n; ++i)
        out.emplace_back(ring[i], ring[(i + 1) % n]);
  return out;
}

double RoomShell::DistanceToWalls(const Eigen::Vector2d& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : Walls()) d = std::min(d, SegmentDistance(p, a, b));
  return d;
}

bool RoomShell::ContainsXy(const Eigen::Vector2d& p, double tol) const {
  const bool in_floor = std::any_of(floors.begin(), floors.end(), [&](const auto& f) {
    return InPolygonXy(f, p, tol);
  });
  if (!in_floor) return false;
  // A hole's boundary is a wall: within tol of it counts as inside the room.
  return std::none_of(holes.begin(), holes.end(), [&](const auto& h) {
    if (!InPolygonXy(h, p, 0.0)) return false;
    for (size_t i = 0, n = h.size(); i < n; ++i)
      if (SegmentDistance(p, h[i], h[(i + 1) % n]) <= tol) return false;
    return true;
  });
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> RoomShell::Bounds() const {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& f : floors)
    for (const auto& v : f) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  return {lo, hi};
}

TriangleMesh Triangulate(const RoomShell& shell) {
  // A floor polygon extruded from the floor to the ceiling is exactly its floor,
  // ceiling and walls; a hole extruded the same way adds its walls.
  TriangleMesh all;
  all.name = "room.shell";
  for (const auto* rings : {&shell.floors, &shell.holes})
    for (const auto& ring : *rings) {
      ExtrudedPolygon prism;
      prism.xy = ring;
      prism.z_min = 0.0;
      prism.z_max = shell.ceiling_m;
      all.Append(Triangulate(prism));
    }
  return all;
}

}  // namespace vantage::geometry
