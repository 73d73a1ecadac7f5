#pragma once
// Goal planning (paper 001, "Goal position setup" and "Quadrotor control"):
//  - GoalPlanner: the goal d_goal in front of the face and h_goal above it, with
//    the quadrotor's x axis (its camera) facing the person.
//  - GoalThreshold: the threshold algorithm: average the goal for 1 s, hold it
//    while new goals stay within (0.15 m, 15 deg), re-average after 1 s of
//    consecutive breaks.
//  - GoalLowPass: eq. 9, q[i] = w q[i-1] + (1 - w) f[i], w = 0.98.
// Values types; not thread-safe for mutation.

#include <optional>
#include <string>

#include "vantage/geometry/units.hpp"
#include "vantage/runtime/types.hpp"

namespace vantage::runtime {

struct GoalPlannerOptions {
  double distance_m = 1.5;  // paper: d_goal, horizontal, in front of the face
  double height_m = 0.6;    // paper: h_goal, above the head
  std::string validate() const;
};

class GoalPlanner {
 public:
  explicit GoalPlanner(const GoalPlannerOptions& options = {}) : options_(options) {}
  // head_world: head centre; facing_yaw: where the face looks (rad). The result's
  // yaw is facing_yaw + pi (the paper's psi_head), so the quadrotor looks back at
  // the face. Const => thread-safe.
  FlatPose Goal(const Eigen::Vector3d& head_world, double facing_yaw) const;

 private:
  GoalPlannerOptions options_;
};

struct GoalThresholdOptions {
  double averaging_s = 1.0;                             // paper: average 1 s
  double position_threshold_m = 0.15;                   // paper: 0.15 m (3-D distance)
  double yaw_threshold_rad = geometry::DegToRad(15.0);  // paper: 15 deg
  double break_duration_s = 1.0;  // paper: 1 s of consecutive breaks
  std::string validate() const;
};

class GoalThreshold {
 public:
  enum class Phase {
    kAveraging,  // collecting the average (the held goal, if any, stays in force)
    kHolding,    // goal fixed; watching for consecutive breaks
  };

  // Precondition: options.validate() is empty.
  explicit GoalThreshold(const GoalThresholdOptions& options = {});

  // Feeds the raw goal computed at time t (s, non-decreasing). Returns the held
  // goal x_d,f, or nullopt until the first average is complete. An averaging
  // window spans samples with t - t_first < averaging_s plus the first sample at
  // or past it; the sample completing a 1 s break streak opens the new window.
  std::optional<FlatPose> Update(const FlatPose& raw_goal, double t);

  std::optional<FlatPose> goal() const { return fixed_; }
  Phase phase() const { return phase_; }
  void Reset();

 private:
  void StartAveraging(const FlatPose& first, double t);
  void AddSample(const FlatPose& sample);

  GoalThresholdOptions options_;
  Phase phase_ = Phase::kAveraging;
  std::optional<FlatPose> fixed_;
  // Averaging accumulators.
  int count_ = 0;
  double start_s_ = 0.0;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  double sin_sum_ = 0.0, cos_sum_ = 0.0;
  std::optional<double> break_start_s_;
};

struct GoalLowPassOptions {
  double weight = 0.98;  // paper: w in eq. 9, per filter step
  std::string validate() const;
};

class GoalLowPass {
 public:
  explicit GoalLowPass(const GoalLowPassOptions& options = {}) : options_(options) {}
  // One step of eq. 9 (yaw blended along the shorter arc). The first call
  // returns its input.
  FlatPose Update(const FlatPose& thresholded_goal);
  std::optional<FlatPose> value() const { return value_; }
  void Reset() { value_.reset(); }

  // The weight giving the same time constant at `to_hz` as `w` at `from_hz`:
  // w^(from_hz / to_hz). The paper does not give the rate its w = 0.98 applies
  // at (SimulationOptions::low_pass_reference_hz: 100 Hz by default).
  static double WeightForRate(double w, double from_hz, double to_hz);

 private:
  GoalLowPassOptions options_;
  std::optional<FlatPose> value_;
};

}  // namespace vantage::runtime
