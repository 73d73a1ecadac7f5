#pragma once
// Private helpers implemented in mesh_io.cpp, which with mesh_decimate.cpp is
// the only file that includes CGAL (CGAL headers compile slowly; keeping them in
// two translation units keeps the rest of the module fast to build).

#include <Eigen/Core>
#include <vector>

namespace vantage::geometry::detail {

// True when `xy` (>= 3 vertices, implicitly closed) is a simple polygon: no two
// edges meet except consecutive ones at their shared vertex. Exact predicates, so
// touching or collinear-overlapping edges are detected reliably.
bool IsSimplePolygon(const std::vector<Eigen::Vector2d>& xy);

// True when an edge of polygon `a` and an edge of polygon `b` share a point
// (cross, touch or overlap), with exact predicates.
bool BoundariesMeet(const std::vector<Eigen::Vector2d>& a,
                    const std::vector<Eigen::Vector2d>& b);

}  // namespace vantage::geometry::detail
