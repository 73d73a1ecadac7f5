#pragma once
// FollowMe (paper 000) behaviour on a skeleton:
//  - GestureRecogniser, eq. 14: a hand >= 0.5 m above the hip on the same side
//    is raised; right -> take picture, left -> land (land wins if both).
//  - OffsetFollower, eqs. 12-13: keep the torso-to-quadrotor offset captured
//    when following starts.

#include <optional>
#include <string>
#include <string_view>

#include "vantage/runtime/skeleton.hpp"

namespace vantage::runtime {

enum class Gesture { kNone, kTakePicture, kLand };

std::string_view ToString(Gesture gesture);

struct GestureOptions {
  double hand_above_hip_m = 0.5;  // paper 000 eq. 14: z_hand - z_hip >= 50 cm
  int hold_frames = 1;            // frames a gesture must persist before it fires
  std::string validate() const;
};

class GestureRecogniser {
 public:
  // Precondition: options.validate() is empty.
  explicit GestureRecogniser(const GestureOptions& options = {});

  // Eq. 14 on one frame (world frame, z up). Const => thread-safe.
  Gesture Classify(const Skeleton& skeleton) const;
  // Fires a gesture once when it has been seen in `hold_frames` consecutive
  // frames; it fires again only after a frame without it. Not thread-safe.
  std::optional<Gesture> Update(const Skeleton& skeleton);
  void Reset();

 private:
  GestureOptions options_;
  Gesture current_ = Gesture::kNone;
  int count_ = 0;
  bool fired_ = false;
};

class OffsetFollower {
 public:
  // Eq. 12: Delta = p_torso - p_quadrotor, captured now.
  void Start(const Eigen::Vector3d& torso_world, const Eigen::Vector3d& quadrotor_world);
  void Stop() { offset_.reset(); }
  bool active() const { return offset_.has_value(); }
  // Eq. 13: waypoint = p_torso - Delta. Precondition: active().
  Eigen::Vector3d Waypoint(const Eigen::Vector3d& torso_world) const;
  const std::optional<Eigen::Vector3d>& offset() const { return offset_; }

 private:
  std::optional<Eigen::Vector3d> offset_;
};

}  // namespace vantage::runtime
