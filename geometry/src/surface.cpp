#include "vantage/geometry/surface.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

#include "vantage/geometry/shell.hpp"

namespace vantage::geometry {
namespace {

// Below this horizontal length the normal counts as vertical and the yaw
// reference is the surface's yaw_ref (a ceiling or a floor-parallel patch).
constexpr double kVerticalNormal = 1e-9;

}  // namespace

Surface Surface::Ceiling(std::string id, std::vector<Eigen::Vector2d> xy, double z,
                         double yaw_ref, double spacing_m) {
  Surface s;
  s.id_ = std::move(id);
  s.kind_ = SurfaceKind::kCeiling;
  s.spacing_m_ = spacing_m;
  s.origin_ = Eigen::Vector3d(0.0, 0.0, z);
  s.u_axis_ = Eigen::Vector3d::UnitX();
  s.v_axis_ = Eigen::Vector3d::UnitY();
  s.normal_ = -Eigen::Vector3d::UnitZ();
  s.polygon_uv_ = std::move(xy);
  s.Finish(yaw_ref);
  return s;
}

Surface Surface::Patch(std::string id, std::vector<Eigen::Vector3d> corners,
                       double yaw_ref, double spacing_m) {
  Surface s;
  s.id_ = std::move(id);
  s.kind_ = SurfaceKind::kPatch;
  s.spacing_m_ = spacing_m;
  // Newell's normal: the area-weighted normal of the corner loop, robust to
  // collinear consecutive corners.
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (size_t i = 0, m = corners.size(); i < m; ++i)
    n += corners[i].cross(corners[(i + 1) % m]);
  s.normal_ = n.normalized();
  s.origin_ = corners.front();
  Eigen::Vector3d u = corners[1] - corners[0];
  u -= u.dot(s.normal_) * s.normal_;
  s.u_axis_ = u.normalized();
  s.v_axis_ = s.normal_.cross(s.u_axis_);
  for (const Eigen::Vector3d& c : corners) {
    const Eigen::Vector3d d = c - s.origin_;
    s.polygon_uv_.emplace_back(d.dot(s.u_axis_), d.dot(s.v_axis_));
  }
  s.Finish(yaw_ref);
  return s;
}

void Surface::Finish(double yaw_ref) {
  const Eigen::Vector2d h = normal_.head<2>();
  base_yaw_ = h.norm() > kVerticalNormal ? std::atan2(h.y(), h.x()) : yaw_ref;
}

std::vector<Eigen::Vector3d> Surface::CornersWorld() const {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector2d& p : polygon_uv_) out.push_back(PositionAt(p.x(), p.y()));
  return out;
}

Eigen::Vector3d Surface::PositionAt(double u, double v) const {
  return origin_ + u * u_axis_ + v * v_axis_;
}

bool Surface::Contains(double u, double v, double tolerance_m) const {
  return InPolygonXy(polygon_uv_, Eigen::Vector2d(u, v), tolerance_m);
}

YawPitchRoll Surface::Orientation(const SurfaceState& state) const {
  return YawPitchRoll{base_yaw_ + state.yaw_offset, state.pitch, 0.0};
}

Pose Surface::WorldTCamera(const SurfaceState& state) const {
  return MakeWorldTCamera(PositionAt(state.u, state.v), Orientation(state));
}

std::vector<Eigen::Vector2d> SurfaceGrid(const Surface& surface, double step_m) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector2d& p : surface.polygon_uv()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // The tolerance keeps grid points that land on the boundary up to rounding.
  const double tol = 1e-9 * std::max(1.0, (hi - lo).norm());
  const int nu = static_cast<int>(std::floor((hi.x() - lo.x()) / step_m + 1e-9));
  const int nv = static_cast<int>(std::floor((hi.y() - lo.y()) / step_m + 1e-9));
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j) {
      const double u = lo.x() + i * step_m, v = lo.y() + j * step_m;
      if (surface.Contains(u, v, tol)) out.emplace_back(u, v);
    }
  return out;
}

}  // namespace vantage::geometry
