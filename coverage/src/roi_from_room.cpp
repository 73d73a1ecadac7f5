#include "roi_from_room.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vantage::coverage::detail {
namespace {

Footprint MakeFootprint(std::vector<Eigen::Vector2d> xy) {
  Footprint f;
  f.lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  f.hi = -f.lo;
  for (const auto& v : xy) {
    f.lo = f.lo.cwiseMin(v);
    f.hi = f.hi.cwiseMax(v);
  }
  f.xy = std::move(xy);
  return f;
}

// The part of a triangle with z in [z_min, z_max] (Sutherland-Hodgman against
// the two planes), projected to xy; empty when none.
std::vector<Eigen::Vector2d> ClipToSlab(std::vector<Eigen::Vector3d> poly, double z_min,
                                        double z_max) {
  for (const double sign : {1.0, -1.0}) {
    const double level = sign > 0 ? z_min : z_max;  // keep sign * (z - level) >= 0
    std::vector<Eigen::Vector3d> out;
    for (size_t i = 0, n = poly.size(); i < n; ++i) {
      const Eigen::Vector3d& a = poly[i];
      const Eigen::Vector3d& b = poly[(i + 1) % n];
      const double da = sign * (a.z() - level), db = sign * (b.z() - level);
      if (da >= 0) out.push_back(a);
      if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    poly = std::move(out);
    if (poly.empty()) return {};
  }
  std::vector<Eigen::Vector2d> xy;
  for (const auto& p : poly) xy.push_back(p.head<2>());
  return xy;
}

}  // namespace

std::vector<Footprint> ObstacleFootprints(const geometry::Room& room, double z_min,
                                          double z_max) {
  std::vector<Footprint> out;
  for (const auto& b : room.boxes) {
    // The z extent of a box rotated about z is its centre +- half height.
    if (b.center.z() - b.half_extents.z() <= z_max &&
        b.center.z() + b.half_extents.z() >= z_min)
      out.push_back(MakeFootprint(b.FloorCorners()));
  }
  for (const auto& p : room.prisms)
    if (p.z_min <= z_max && p.z_max >= z_min) out.push_back(MakeFootprint(p.xy));
  for (const auto& m : room.meshes)
    for (const auto& t : m.triangles) {
      std::vector<Eigen::Vector2d> xy =
          ClipToSlab({m.vertices[t[0]].cast<double>(), m.vertices[t[1]].cast<double>(),
                      m.vertices[t[2]].cast<double>()},
                     z_min, z_max);
      if (!xy.empty()) out.push_back(MakeFootprint(std::move(xy)));
    }
  return out;
}

double FootprintDistance(const Footprint& f, const Eigen::Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  const size_t n = f.xy.size();
  for (size_t i = 0; i < n; ++i)
    d = std::min(d, geometry::SegmentDistance(p, f.xy[i], f.xy[(i + 1) % n]));
  if (n >= 3 && geometry::InPolygonXy(f.xy, p, 0.0)) return 0.0;
  return d;
}

RoomClearance::RoomClearance(const geometry::Scene& scene, double tol)
    : shell_(*scene.room.shell), from_room_(*scene.roi.from_room), tol_(tol) {
  footprints_ = ObstacleFootprints(scene.room, from_room_.z_min, from_room_.z_max);
}

bool RoomClearance::ContainsXy(const Eigen::Vector2d& p) const {
  if (!shell_.ContainsXy(p, tol_)) return false;
  if (shell_.DistanceToWalls(p) < from_room_.clearance_m - tol_) return false;
  // Removed when closer than the clearance: with a zero clearance nothing is
  // (room boxes and prisms still remove their own points, as for any ROI).
  const double reach = from_room_.obstacle_clearance_m - tol_;
  if (reach <= 0.0) return true;
  for (const Footprint& f : footprints_) {
    // At least `reach` from the bounding box: at least that from the footprint.
    const Eigen::Vector2d gap =
        (f.lo - p).cwiseMax(p - f.hi).cwiseMax(Eigen::Vector2d::Zero());
    if (gap.norm() >= reach) continue;
    if (FootprintDistance(f, p) < reach) return false;
  }
  return true;
}

}  // namespace vantage::coverage::detail
