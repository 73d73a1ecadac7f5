#include "vantage/geometry/rail.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include "vantage/geometry/units.hpp"

namespace vantage::geometry {

Rail::Rail(std::string id, std::vector<Eigen::Vector3d> vertices, bool closed,
           InwardSide inward, double corner_zone_m)
    : id_(std::move(id)),
      vertices_(std::move(vertices)),
      closed_(closed),
      inward_(inward),
      corner_zone_m_(corner_zone_m) {
  assert(vertices_.size() >= 2);
  if (closed_ && (vertices_.front() - vertices_.back()).norm() > 0.0)
    vertices_.push_back(vertices_.front());
  cumulative_.assign(1, 0.0);
  for (size_t i = 1; i < vertices_.size(); ++i)
    cumulative_.push_back(cumulative_.back() +
                          (vertices_[i] - vertices_[i - 1]).head<2>().norm());
}

double Rail::Normalise(double s) const {
  const double total = length();
  if (closed_) {
    double wrapped = std::fmod(s, total);
    return wrapped < 0.0 ? wrapped + total : wrapped;
  }
  return std::clamp(s, 0.0, total);
}

int Rail::EdgeAt(double s, double* along_edge) const {
  s = Normalise(s);
  // First edge whose end lies beyond s; the last edge owns s == length.
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  int edge = static_cast<int>(it - cumulative_.begin()) - 1;
  edge = std::clamp(edge, 0, num_edges() - 1);
  if (along_edge) *along_edge = s - cumulative_[edge];
  return edge;
}

Eigen::Vector3d Rail::PositionAt(double s) const {
  double along = 0.0;
  const int e = EdgeAt(s, &along);
  const double len = cumulative_[e + 1] - cumulative_[e];
  const double t = len > 0.0 ? along / len : 0.0;
  return vertices_[e] + t * (vertices_[e + 1] - vertices_[e]);
}

double Rail::EdgeNormalYaw(int edge) const {
  const Eigen::Vector2d d = (vertices_[edge + 1] - vertices_[edge]).head<2>();
  // The left normal of direction d is (-dy, dx); the right one (dy, -dx).
  return inward_ == InwardSide::kLeft ? std::atan2(d.x(), -d.y())
                                      : std::atan2(-d.x(), d.y());
}

double Rail::BaseYawAt(double s) const {
  double along = 0.0;
  const int e = EdgeAt(s, &along);
  const double len = cumulative_[e + 1] - cumulative_[e];
  // Which interior vertex (if any) is within the corner zone: the start of edge e
  // (shared with e-1) or its end (shared with e+1).
  int other = -1;
  if (along <= corner_zone_m_ && (e > 0 || closed_))
    other = e > 0 ? e - 1 : num_edges() - 1;
  else if (len - along <= corner_zone_m_ && (e + 1 < num_edges() || closed_))
    other = e + 1 < num_edges() ? e + 1 : 0;
  const double yaw = EdgeNormalYaw(e);
  if (other < 0 || other == e) return yaw;
  const double other_yaw = EdgeNormalYaw(other);
  const Eigen::Vector2d bisector(std::cos(yaw) + std::cos(other_yaw),
                                 std::sin(yaw) + std::sin(other_yaw));
  if (bisector.norm() < 1e-9) return yaw;  // a U-turn: no meaningful bisector
  return std::atan2(bisector.y(), bisector.x());
}

YawPitchRoll Rail::Orientation(const RailState& state) const {
  return {WrapAngle(BaseYawAt(state.s) + state.yaw_offset), state.pitch, 0.0};
}

Pose Rail::WorldTCamera(const RailState& state) const {
  return MakeWorldTCamera(PositionAt(state.s), Orientation(state));
}

double Rail::Project(const Eigen::Vector3d& p_world, double* distance_m) const {
  double best_s = 0.0;
  double best_d = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d p = p_world.head<2>();
  for (int e = 0; e < num_edges(); ++e) {
    const Eigen::Vector2d a = vertices_[e].head<2>();
    const Eigen::Vector2d ab = vertices_[e + 1].head<2>() - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * ab - p).norm();
    if (d < best_d) {
      best_d = d;
      best_s = cumulative_[e] + t * std::sqrt(len2);
    }
  }
  if (distance_m) *distance_m = best_d;
  return best_s;
}

}  // namespace vantage::geometry
