#include "vantage/coverage/face.hpp"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "vantage/coverage/fov.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/format.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/limits.hpp"

namespace vantage::coverage {

namespace {

// psi - to_camera wrapped to (-pi, pi]; psi in [0, 2 pi), to_camera in
// (-pi, pi], so at most two corrections (exact to ~1e-15 rad, far below
// kFaceAngleTolerance).
double WrapDifference(double psi, double to_camera) {
  double d = psi - to_camera;
  while (d > geometry::kPi) d -= 2.0 * geometry::kPi;
  while (d <= -geometry::kPi) d += 2.0 * geometry::kPi;
  return d;
}

double DirectionToCamera(const Eigen::Vector2d& face_xy,
                         const Eigen::Vector2d& camera_xy) {
  return std::atan2(camera_xy.y() - face_xy.y(), camera_xy.x() - face_xy.x());
}

}  // namespace

double FaceAngle(const Eigen::Vector2d& face_xy, double psi_p,
                 const Eigen::Vector2d& camera_xy) {
  return WrapDifference(psi_p, DirectionToCamera(face_xy, camera_xy));
}

namespace {

using geometry::Num;

// round(2 pi / step) when the step divides 2 pi, else ceil (as a double: a tiny
// step's count does not fit size_t).
double DirectionCount(double step) {
  const double turns = 2.0 * geometry::kPi / step;
  const double rounded = std::round(turns);
  return std::abs(turns - rounded) <= 1e-9 * turns ? rounded : std::ceil(turns);
}

std::vector<Eigen::Vector2d> Columns(const RoiSamples& roi) {
  std::vector<Eigen::Vector2d> xy;
  if (roi.is_grid()) {
    std::map<std::pair<int, int>, bool> seen;
    for (size_t i = 0; i < roi.size(); ++i)
      if (seen.emplace(std::make_pair(roi.ijk[i].x(), roi.ijk[i].y()), true).second)
        xy.emplace_back(roi.x[i], roi.y[i]);
  } else {
    std::map<std::pair<float, float>, bool> seen;
    for (size_t i = 0; i < roi.size(); ++i)
      if (seen.emplace(std::make_pair(roi.x[i], roi.y[i]), true).second)
        xy.emplace_back(roi.x[i], roi.y[i]);
  }
  return xy;
}

}  // namespace

size_t CountFaceElements(const RoiSamples& roi, double step) {
  const double n = DirectionCount(step) * static_cast<double>(Columns(roi).size());
  return n >= 1.8e19 ? SIZE_MAX : static_cast<size_t>(n);
}

FaceElements MakeFaceElements(const RoiSamples& roi, double step, double height_m) {
  if (!(step > 0.0) || !std::isfinite(step))
    throw std::invalid_argument("MakeFaceElements: direction step must be > 0");
  FaceElements f;
  f.height_m = height_m;
  f.xy = Columns(roi);
  const double n = DirectionCount(step);
  const double elements = n * static_cast<double>(f.xy.size());
  if (const size_t limit = BudgetCount(kFaceElementBytes);
      elements > static_cast<double>(limit))
    throw InputError("", 0, "face direction step",
                     Num(geometry::RadToDeg(step)) + " deg gives " + Num(elements) +
                         " face elements (" + Num(n) + " directions x " +
                         std::to_string(f.xy.size()) + " columns), over the limit of " +
                         std::to_string(limit) + " for the memory budget " +
                         FormatBytes(static_cast<double>(MemoryBudgetBytes())) +
                         ": use a coarser step");
  for (size_t k = 0; k < static_cast<size_t>(n); ++k)
    f.psi.push_back(static_cast<double>(k) * step);
  return f;
}

Bitset TrackableFaceElements(const FaceElements& el, const RoiSamples& roi,
                             double goal_distance_m) {
  Bitset out(el.size());
  if (!(goal_distance_m > 0.0) || !roi.is_grid() || !(roi.step_m > 0.0)) {
    for (size_t e = 0; e < el.size(); ++e) out.Set(e);
    return out;
  }
  std::set<std::pair<int, int>> columns;
  for (const Eigen::Vector3i& ijk : roi.ijk) columns.emplace(ijk.x(), ijk.y());
  for (size_t c = 0; c < el.xy.size(); ++c) {
    for (size_t d = 0; d < el.psi.size(); ++d) {
      const double gx = el.xy[c].x() + goal_distance_m * std::cos(el.psi[d]);
      const double gy = el.xy[c].y() + goal_distance_m * std::sin(el.psi[d]);
      const int i = static_cast<int>(std::lround((gx - roi.origin.x()) / roi.step_m));
      const int j = static_cast<int>(std::lround((gy - roi.origin.y()) / roi.step_m));
      if (columns.count({i, j})) out.Set(c * el.psi.size() + d);
    }
  }
  return out;
}

Bitset FaceVisible(const FaceElements& el, const geometry::Pose& world_T_camera,
                   const geometry::FovLimits& fov, double max_angle_rad,
                   const RayCaster* occluder, FaceFovTest fov_test) {
  Bitset out(el.size());
  if (el.psi.empty()) return out;
  const Eigen::Vector3d o = world_T_camera.translation();
  const Eigen::Matrix3d rt = world_T_camera.linear().transpose();
  const Eigen::Vector3d forward = world_T_camera.linear().col(0);
  const double psi_c = std::atan2(forward.y(), forward.x());
  const double cos_c = std::cos(psi_c), sin_c = std::sin(psi_c);
  const double eps = kFovInwardTolerance;

  std::vector<size_t> in_fov;
  for (size_t c = 0; c < el.xy.size(); ++c) {
    const Eigen::Vector3d p(el.xy[c].x(), el.xy[c].y(), el.height_m);
    bool inside;
    if (fov_test == FaceFovTest::kFov3d) {
      inside = FovInsideExact(fov, rt * (p - o), eps);
    } else {
      const double dx = p.x() - o.x(), dy = p.y() - o.y();
      const double xh = cos_c * dx + sin_c * dy;
      const double yh = -sin_c * dx + cos_c * dy;
      inside = xh - fov.x_min >= eps && fov.x_max - xh >= eps &&
               (fov.tan_half_h * xh - fov.margin_y) - std::abs(yh) >= eps;
    }
    if (inside) in_fov.push_back(c);
  }
  if (occluder && !in_fov.empty()) {
    const size_t n = in_fov.size();
    std::vector<float> tx(n), ty(n), tz(n);
    for (size_t i = 0; i < n; ++i) {
      tx[i] = static_cast<float>(el.xy[in_fov[i]].x());
      ty[i] = static_cast<float>(el.xy[in_fov[i]].y());
      tz[i] = static_cast<float>(el.height_m);
    }
    std::vector<uint8_t> occ(n);
    occluder->Occluded(o.cast<float>(), tx.data(), ty.data(), tz.data(), n, occ.data());
    size_t kept = 0;
    for (size_t i = 0; i < n; ++i)
      if (!occ[i]) in_fov[kept++] = in_fov[i];
    in_fov.resize(kept);
  }
  const size_t nd = el.psi.size();
  const double limit = max_angle_rad + kFaceAngleTolerance;
  for (size_t c : in_fov) {
    const double to_camera = DirectionToCamera(el.xy[c], o.head<2>());
    for (size_t d = 0; d < nd; ++d)
      if (std::abs(WrapDifference(el.psi[d], to_camera)) <= limit) out.Set(c * nd + d);
  }
  return out;
}

}  // namespace vantage::coverage
