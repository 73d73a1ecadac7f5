#pragma once
// Plain value types shared by the runtime: detections, tracks, flat (x, y, z,
// yaw) poses and the Crazyflie-style attitude command. World frame z up, metres,
// radians, seconds (see geometry/pose.hpp).

#include <Eigen/Core>
#include <optional>
#include <string_view>

namespace vantage::runtime {

enum class ObjectKind { kPerson, kQuadrotor };

std::string_view ToString(ObjectKind kind);

// One object seen by one camera in one frame.
struct Detection {
  int camera_id = 0;
  double timestamp_s = 0.0;  // capture time of the frame
  ObjectKind kind = ObjectKind::kPerson;
  // Person: the head centre; quadrotor: the blob centre. World frame, m.
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  // Person only: the direction the face looks (rad from world x, CCW). The paper's
  // head frame x axis points *into* the face, i.e. psi_head = yaw + pi.
  std::optional<double> yaw;
  // Range of the object from the detecting camera (m); sets the measurement noise.
  double depth_m = 0.0;
};

enum class TrackState {
  kTentative,  // not yet trusted (paper: quadrotor flag `tracking` = false)
  kConfirmed,  // trusted: use it for control
  kDeleted,    // reported once, in the update that removed it
};

std::string_view ToString(TrackState state);

struct Track {
  int id = 0;  // unique within one fuser, never reused
  ObjectKind kind = ObjectKind::kPerson;
  TrackState state = TrackState::kTentative;
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();  // m, at `time_s`
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();  // m/s (zero: paper fuser)
  std::optional<double> yaw;    // person facing direction, rad in (-pi, pi]
  double time_s = 0.0;          // time the state refers to
  double last_update_s = 0.0;   // time of the last detection used
  int cameras_last_update = 0;  // distinct cameras in the last update (paper fuser)
                                // or within the confirmation window (Kalman fuser)
};

// Position and heading: what the goal planner, the controller and the safety
// filter exchange. Roll and pitch are left to the attitude controller.
struct FlatPose {
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();  // m
  double yaw = 0.0;                                          // rad
};

// The command set the Crazyflie accepts (paper 001: u_phi, u_theta, u_psi, u_T).
// Angles in the convention of geometry/pose.hpp: positive pitch tilts the nose
// down (accelerates along +x body), positive roll accelerates along -y body.
struct AttitudeCommand {
  double roll = 0.0;      // rad
  double pitch = 0.0;     // rad
  double yaw_rate = 0.0;  // rad/s about body z
  double thrust_n = 0.0;  // N, collective
};

}  // namespace vantage::runtime
