#include "vantage/runtime/follow_me.hpp"

#include <cassert>
#include <cmath>

#include "option_errors.hpp"

namespace vantage::runtime {

std::string_view ToString(Gesture gesture) {
  switch (gesture) {
    case Gesture::kNone:
      return "none";
    case Gesture::kTakePicture:
      return "take-picture";
    case Gesture::kLand:
      return "land";
  }
  return "unknown";
}

std::string GestureOptions::validate() const {
  detail::OptionErrors errors;
  errors.Finite("hand_above_hip_m", hand_above_hip_m);
  errors.AtLeast("hold_frames", hold_frames, 1);
  return errors.str();
}

GestureRecogniser::GestureRecogniser(const GestureOptions& options) : options_(options) {
  assert(options_.validate().empty());
}

Gesture GestureRecogniser::Classify(const Skeleton& s) const {
  const double th = options_.hand_above_hip_m;
  const bool left = s[Joint::kLeftHand].z() - s[Joint::kLeftHip].z() >= th;
  const bool right = s[Joint::kRightHand].z() - s[Joint::kRightHip].z() >= th;
  if (left) return Gesture::kLand;  // safety first when both are up
  if (right) return Gesture::kTakePicture;
  return Gesture::kNone;
}

std::optional<Gesture> GestureRecogniser::Update(const Skeleton& skeleton) {
  const Gesture g = Classify(skeleton);
  if (g != current_) {
    current_ = g;
    count_ = 0;
    fired_ = false;
  }
  if (g == Gesture::kNone) return std::nullopt;
  ++count_;
  if (!fired_ && count_ >= options_.hold_frames) {
    fired_ = true;
    return g;
  }
  return std::nullopt;
}

void GestureRecogniser::Reset() {
  current_ = Gesture::kNone;
  count_ = 0;
  fired_ = false;
}

void OffsetFollower::Start(const Eigen::Vector3d& torso_world,
                           const Eigen::Vector3d& quadrotor_world) {
  offset_ = torso_world - quadrotor_world;
}

Eigen::Vector3d OffsetFollower::Waypoint(const Eigen::Vector3d& torso_world) const {
  assert(offset_);
  return torso_world - *offset_;
}

}  // namespace vantage::runtime
