#pragma once
// A mounting rail: a polyline of vertices (world frame, m) where cameras can be
// mounted. A camera state on a rail is (s, pitch, yaw_offset): s = arc length from
// the first vertex; yaw is measured from the rail's inward normal on an edge, or
// from the bisector of the two normals within `corner_zone_m` of an interior vertex
// (paper 001, Fig. 6). Immutable after construction: const => thread-safe.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vantage/geometry/pose.hpp"

namespace vantage::geometry {

enum class InwardSide { kLeft, kRight };  // relative to the direction of travel

struct RailState {
  double s = 0.0;           // m along the rail
  double pitch = 0.0;       // rad, positive looks down
  double yaw_offset = 0.0;  // rad from the inward normal / bisector, CCW positive
};

class Rail {
 public:
  // Preconditions (checked by the scene validator): >= 2 vertices, positive length.
  Rail(std::string id, std::vector<Eigen::Vector3d> vertices, bool closed,
       InwardSide inward, double corner_zone_m = 0.05);

  const std::string& id() const { return id_; }
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  bool closed() const { return closed_; }
  InwardSide inward() const { return inward_; }
  double corner_zone_m() const { return corner_zone_m_; }
  double length() const { return cumulative_.back(); }
  int num_edges() const { return static_cast<int>(cumulative_.size()) - 1; }
  // Arc length at the start of each edge, plus the total length at the end.
  const std::vector<double>& cumulative_lengths() const { return cumulative_; }

  // s is clamped to [0, length] (wrapped for closed rails).
  Eigen::Vector3d PositionAt(double s) const;
  // World yaw (rad) of the reference direction at s: inward normal or bisector.
  double BaseYawAt(double s) const;
  // Edge index containing s and the distance along that edge.
  int EdgeAt(double s, double* along_edge = nullptr) const;
  // World yaw of the inward normal of edge i.
  double EdgeNormalYaw(int edge) const;

  Pose WorldTCamera(const RailState& state) const;
  YawPitchRoll Orientation(const RailState& state) const;

  // Closest point on the rail to `p_world` (xy distance); returns its s.
  double Project(const Eigen::Vector3d& p_world, double* distance_m = nullptr) const;

 private:
  double Normalise(double s) const;

  std::string id_;
  std::vector<Eigen::Vector3d> vertices_;  // for closed rails the first is repeated last
  bool closed_;
  InwardSide inward_;
  double corner_zone_m_;
  std::vector<double> cumulative_;
};

}  // namespace vantage::geometry
