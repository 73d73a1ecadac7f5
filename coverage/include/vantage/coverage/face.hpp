#pragma once
// Face-direction coverage (paper 001 eqs. 6-8) with environmental cameras.
//
// Elements are (xy column, face direction psi_p) pairs: element e is column
// e / psi.size() and direction e % psi.size(). The face point is
// (x, y, height_m) in the world; psi_p is measured from the world x axis.
//
// Eq. 6: theta_p = atan2(y_p - y_c, x_p - x_c) - psi_c (bearing of the person in
// the camera's horizontal frame, psi_c = the camera's yaw).
// Eq. 7: alpha = psi_p - psi_c - theta_p - 180 deg, wrapped to (-180, 180]: the
// camera's yaw cancels, alpha = psi_p - atan2(y_c - y_p, x_c - x_p), the angle
// between the face direction and the direction from the face to the camera.
// Eq. 8: seen when |alpha| <= max_angle (inclusive as in the paper; decided with
// an outward tolerance kFaceAngleTolerance so rounding cannot flip exact
// boundary pairs such as 30 deg on a 1 deg grid) and the position is in the FOV:
//
//  - FaceFovTest::kFov3d (default): (x, y, height_m) inside the camera's 3-D
//    reduced FOV (fov.hpp rule, in double). A pitched depth camera cannot see a
//    face above the top of its vertical FOV, so this is what an installation
//    needs; the face height is in the scene (requirements.face.height_m).
//  - FaceFovTest::kHorizontal: the paper's test: the horizontal FOV only,
//    |theta_p| <= alpha_h (as (tan_half_h * x_h - margin_y) - |y_h| >= eps) and
//    the depth range x_min + eps <= x_h <= x_max - eps, where (x_h, y_h) is the
//    point relative to the camera in its yaw frame. Use it to reproduce the
//    paper's 44 cameras.
//
// With an occluder, the segment camera -> (x, y, height_m) must also be free.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "vantage/coverage/bitset.hpp"
#include "vantage/coverage/ray_caster.hpp"
#include "vantage/coverage/roi.hpp"
#include "vantage/geometry/camera_model.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/limits.hpp"

namespace vantage::coverage {

inline constexpr double kFaceAngleTolerance = 1e-9;  // rad, outward on |alpha|

enum class FaceFovTest { kFov3d, kHorizontal };

struct FaceElements {
  std::vector<Eigen::Vector2d> xy;  // distinct columns, world, m
  std::vector<double> psi;          // face directions, rad, in [0, 2 pi)
  double height_m = 1.6;            // face height, world z
  size_t size() const { return xy.size() * psi.size(); }
  size_t column(size_t e) const { return e / psi.size(); }
  size_t direction(size_t e) const { return e % psi.size(); }
};

// Distinct xy columns of the ROI in first-appearance order (grid: by (i, j)
// index; otherwise by exact float coordinates), directions psi_k =
// k * direction_step_rad for k = 0 .. N-1, N = round(2 pi / step) when the step
// divides 2 pi (within 1e-9 relative), else ceil(2 pi / step).
// Precondition: direction_step_rad > 0 (throws std::invalid_argument).
// Throws vantage::InputError (field "face direction step") when the elements
// would not fit the memory budget (vantage/limits.hpp) at kFaceElementBytes each.
FaceElements MakeFaceElements(const RoiSamples& roi, double direction_step_rad,
                              double height_m);

// What MakeFaceElements would make, counted without allocating: distinct
// columns x directions. Precondition: direction_step_rad > 0.
size_t CountFaceElements(const RoiSamples& roi, double direction_step_rad);

// The elements a face-following quadrotor can serve without leaving the area
// (paper 001, "Optimization using only environmental cameras": the condition is
// checked for "psi_p that can be tracked by the quadrotor without getting out of
// area"): the goal xy + goal_distance_m * (cos psi, sin psi) rounds to a grid
// column of the ROI (it lies within half a step of one in x and y).
// goal_distance_m <= 0 or a non-grid ROI: every element. `elements` must come
// from MakeFaceElements(roi, ...).
Bitset TrackableFaceElements(const FaceElements& elements, const RoiSamples& roi,
                             double goal_distance_m);

// Elements seen by one camera (see above). const inputs => thread-safe.
Bitset FaceVisible(const FaceElements& elements, const geometry::Pose& world_T_camera,
                   const geometry::FovLimits& fov, double max_angle_rad,
                   const RayCaster* occluder = nullptr,
                   FaceFovTest fov_test = FaceFovTest::kFov3d);

// alpha of eq. 7 (rad, in (-pi, pi]) for a face at xy looking psi_p seen from a
// camera at camera_xy.
double FaceAngle(const Eigen::Vector2d& face_xy, double psi_p,
                 const Eigen::Vector2d& camera_xy);

}  // namespace vantage::coverage
