#include "vantage/runtime/goal.hpp"

#include <cassert>
#include <cmath>

#include "option_errors.hpp"

namespace vantage::runtime {

using geometry::kPi;
using geometry::WrapAngle;

namespace {
// Times are sums of frame periods; absorb rounding when comparing durations.
constexpr double kTimeEps = 1e-9;
}  // namespace

std::string GoalPlannerOptions::validate() const {
  detail::OptionErrors errors;
  errors.NonNegative("distance_m", distance_m);
  errors.Finite("height_m", height_m);
  return errors.str();
}

FlatPose GoalPlanner::Goal(const Eigen::Vector3d& head_world, double facing_yaw) const {
  FlatPose goal;
  goal.position_world =
      head_world + Eigen::Vector3d(options_.distance_m * std::cos(facing_yaw),
                                   options_.distance_m * std::sin(facing_yaw),
                                   options_.height_m);
  goal.yaw = WrapAngle(facing_yaw + kPi);
  return goal;
}

std::string GoalThresholdOptions::validate() const {
  detail::OptionErrors errors;
  errors.Above("averaging_s", averaging_s, 0.0);
  errors.AtLeast("position_threshold_m", position_threshold_m, 0.0);
  errors.InRange("yaw_threshold_rad", yaw_threshold_rad, 0.0, kPi, "[0, pi]");
  errors.AtLeast("break_duration_s", break_duration_s, 0.0);
  return errors.str();
}

GoalThreshold::GoalThreshold(const GoalThresholdOptions& options) : options_(options) {
  assert(options_.validate().empty());
}

void GoalThreshold::Reset() {
  phase_ = Phase::kAveraging;
  fixed_.reset();
  count_ = 0;
  break_start_s_.reset();
}

void GoalThreshold::StartAveraging(const FlatPose& first, double t) {
  phase_ = Phase::kAveraging;
  count_ = 0;
  sum_.setZero();
  sin_sum_ = cos_sum_ = 0.0;
  start_s_ = t;
  break_start_s_.reset();
  AddSample(first);
}

void GoalThreshold::AddSample(const FlatPose& s) {
  ++count_;
  sum_ += s.position_world;
  sin_sum_ += std::sin(s.yaw);
  cos_sum_ += std::cos(s.yaw);
}

std::optional<FlatPose> GoalThreshold::Update(const FlatPose& raw, double t) {
  if (phase_ == Phase::kAveraging) {
    if (count_ == 0)
      StartAveraging(raw, t);
    else
      AddSample(raw);
    if (t - start_s_ >= options_.averaging_s - kTimeEps) {
      fixed_ = FlatPose{sum_ / count_, std::atan2(sin_sum_, cos_sum_)};
      phase_ = Phase::kHolding;
      count_ = 0;
      break_start_s_.reset();
    }
    return fixed_;
  }
  const bool breaks =
      (raw.position_world - fixed_->position_world).norm() >
          options_.position_threshold_m ||
      std::abs(WrapAngle(raw.yaw - fixed_->yaw)) > options_.yaw_threshold_rad;
  if (!breaks) {
    break_start_s_.reset();
    return fixed_;
  }
  if (!break_start_s_) break_start_s_ = t;
  if (t - *break_start_s_ >= options_.break_duration_s - kTimeEps) {
    StartAveraging(raw,
                   t);  // the person is moving: re-average, keep the old goal meanwhile
  }
  return fixed_;
}

std::string GoalLowPassOptions::validate() const {
  detail::OptionErrors errors;
  errors.InRange("weight", weight, 0.0, 1.0, "[0, 1]");
  return errors.str();
}

FlatPose GoalLowPass::Update(const FlatPose& f) {
  if (!value_) {
    value_ = f;
    return *value_;
  }
  const double w = options_.weight;
  value_->position_world = w * value_->position_world + (1.0 - w) * f.position_world;
  value_->yaw = WrapAngle(value_->yaw + (1.0 - w) * WrapAngle(f.yaw - value_->yaw));
  return *value_;
}

double GoalLowPass::WeightForRate(double w, double from_hz, double to_hz) {
  return std::pow(w, from_hz / to_hz);
}

}  // namespace vantage::runtime
