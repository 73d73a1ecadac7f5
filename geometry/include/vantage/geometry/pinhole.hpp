#pragma once
// Pinhole model (paper 000 eqs. 3-4). These functions work in the image-style
// optical frame (z forward, x right, y down); CameraFromOptical converts to the
// body frame of pose.hpp (x forward, y left, z up).

#include <Eigen/Core>

namespace vantage::geometry {

struct PinholeIntrinsics {
  double fx = 525.0;  // px
  double fy = 525.0;  // px
  double cx = 319.5;  // px
  double cy = 239.5;  // px
  int width = 640;    // px
  int height = 480;   // px

  // Intrinsics of a centred camera with the given full FOV angles (rad).
  static PinholeIntrinsics FromFov(double hfov_rad, double vfov_rad, int width,
                                   int height);
};

// pi: optical-frame point (z > 0) -> pixel (u, v).
Eigen::Vector2d Project(const PinholeIntrinsics& k, const Eigen::Vector3d& p_optical);

// rho: pixel (u, v) and depth z (m, along the optical axis) -> optical-frame point.
Eigen::Vector3d BackProject(const PinholeIntrinsics& k, const Eigen::Vector2d& uv,
                            double depth);

// Rotation taking optical-frame coordinates to body-frame coordinates.
const Eigen::Matrix3d& CameraRotationFromOptical();

}  // namespace vantage::geometry
