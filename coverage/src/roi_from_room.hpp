#pragma once
// `roi.from_room` membership (RoiFromRoom in vantage/geometry/scene.hpp):
// private to coverage/, used by SampleRoi (roi.cpp) and its tests.

#include <Eigen/Core>
#include <vector>

#include "vantage/geometry/scene.hpp"

namespace vantage::coverage::detail {

// An obstacle's footprint in world xy (m): a polygon (a box's rotated
// rectangle, a prism's outline, or a mesh triangle clipped to the z range and
// projected, which may be degenerate: a vertical triangle gives a segment).
struct Footprint {
  std::vector<Eigen::Vector2d> xy;
  Eigen::Vector2d lo, hi;  // bounding box
};

// Footprints of the room's boxes, prisms and mesh triangles that reach into
// [z_min, z_max] (closed ranges; the shell is not an obstacle).
std::vector<Footprint> ObstacleFootprints(const geometry::Room& room, double z_min,
                                          double z_max);

// Distance from p to the footprint's region (0 inside it).
double FootprintDistance(const Footprint& f, const Eigen::Vector2d& p);

// The eroded floor of scene.roi.from_room; precondition: scene.roi.from_room and
// scene.room.shell. `tol` (m) is the boundary tolerance: distances >= clearance
// - tol count as far enough. The scene must outlive this object.
class RoomClearance {
 public:
  RoomClearance(const geometry::Scene& scene, double tol);
  // The xy test alone (the region is the same at every height in the range).
  bool ContainsXy(const Eigen::Vector2d& p_world) const;
  bool InZRange(double z) const {
    return z >= from_room_.z_min - tol_ && z <= from_room_.z_max + tol_;
  }

 private:
  const geometry::RoomShell& shell_;
  geometry::RoiFromRoom from_room_;
  double tol_;
  std::vector<Footprint> footprints_;
};

}  // namespace vantage::coverage::detail
