#pragma once
// The 15 joints an OpenNI-style skeleton tracker reports (paper 000 uses them
// for following and gestures; paper 001 takes the head). World frame, m.

#include <Eigen/Core>
#include <array>
#include <string_view>

namespace vantage::runtime {

enum class Joint {
  kHead,
  kNeck,
  kTorso,
  kLeftShoulder,
  kLeftElbow,
  kLeftHand,
  kRightShoulder,
  kRightElbow,
  kRightHand,
  kLeftHip,
  kLeftKnee,
  kLeftFoot,
  kRightHip,
  kRightKnee,
  kRightFoot,
};
inline constexpr int kNumJoints = 15;

inline constexpr std::array<std::string_view, kNumJoints> kJointNames = {
    "head",      "neck",           "torso",       "left_shoulder", "left_elbow",
    "left_hand", "right_shoulder", "right_elbow", "right_hand",    "left_hip",
    "left_knee", "left_foot",      "right_hip",   "right_knee",    "right_foot"};

struct Skeleton {
  std::array<Eigen::Vector3d, kNumJoints> joints{};  // world frame, m

  Eigen::Vector3d& operator[](Joint j) { return joints[static_cast<int>(j)]; }
  const Eigen::Vector3d& operator[](Joint j) const { return joints[static_cast<int>(j)]; }
};

}  // namespace vantage::runtime
