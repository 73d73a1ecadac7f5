#include "vantage/geometry/pose.hpp"

#include <algorithm>
#include <cmath>

namespace vantage::geometry {

Eigen::Matrix3d RotationFromYpr(const YawPitchRoll& ypr) {
  return (Eigen::AngleAxisd(ypr.yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ypr.pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ypr.roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

YawPitchRoll YprFromRotation(const Eigen::Matrix3d& r) {
  // R = Rz(y) Ry(p) Rx(r): r20 = -sin(p), r10/r00 = tan(y), r21/r22 = tan(r).
  YawPitchRoll out;
  out.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  if (std::abs(r(2, 0)) < 1.0 - 1e-12) {
    out.yaw = std::atan2(r(1, 0), r(0, 0));
    out.roll = std::atan2(r(2, 1), r(2, 2));
  } else {  // gimbal lock: put everything into yaw
    out.yaw = std::atan2(-r(0, 1), r(1, 1));
    out.roll = 0.0;
  }
  return out;
}

Pose MakeWorldTCamera(const Eigen::Vector3d& position_world, const YawPitchRoll& ypr) {
  Pose world_T_camera = Pose::Identity();
  world_T_camera.linear() = RotationFromYpr(ypr);
  world_T_camera.translation() = position_world;
  return world_T_camera;
}

}  // namespace vantage::geometry
