#pragma once
// World frame: z up. Camera (body) frame: x forward (depth), y left, z up.
// Orientation R = Rz(yaw) * Ry(pitch) * Rx(roll); positive pitch looks down.
// A world point maps as p_camera = R^T (p_world - O), i.e. world_T_camera = [R | O].

#include <Eigen/Geometry>

namespace vantage::geometry {

using Pose = Eigen::Isometry3d;  // named by frames at use sites: world_T_camera

struct YawPitchRoll {
  double yaw = 0.0;    // rad, about world z
  double pitch = 0.0;  // rad, about the intermediate y; positive looks down
  double roll = 0.0;   // rad, about the camera x (optical axis)
};

Eigen::Matrix3d RotationFromYpr(const YawPitchRoll& ypr);

// Inverse of RotationFromYpr; pitch in [-pi/2, pi/2]. Preconditions: R orthonormal.
YawPitchRoll YprFromRotation(const Eigen::Matrix3d& world_R_camera);

// world_T_camera for a camera at `position_world` with orientation `ypr`.
Pose MakeWorldTCamera(const Eigen::Vector3d& position_world, const YawPitchRoll& ypr);

}  // namespace vantage::geometry
