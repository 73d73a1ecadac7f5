#pragma once
// Position controller of paper 001 ("Control system"): the error from the
// quadrotor's frame to the goal frame gives e_x, e_y, e_z, e_psi; PD on x and y
// (same gains) -> pitch and roll, PID on z -> thrust (the integral compensates
// the battery's power drop), PD on yaw -> yaw rate.
//
// The paper's Table 3 gains are not in the available text; the defaults here
// are tuned for CrazyflieModel in SI units (thrust in N). With small angles the
// x loop is x'' = g (kp e + kd e'), so kp = 0.4 rad/m, kd = 0.35 rad s/m give
// wn = 2.0 rad/s, zeta = 0.87; z uses wn = 3 rad/s, zeta = 0.9 on the 30 g
// craft with conditional integration; yaw is first order through the onboard
// rate loop, time constant 1 / yaw_kp = 0.4 s. Measured closed-loop steps at a
// 30 Hz control rate (controller_test.cpp states the limits): 1 m in x or y,
// no overshoot, inside 5 cm after 2.3 s; 0.5 m in z, 3.4 % overshoot, inside
// 2.5 cm after 1.4 s; 90 deg in yaw, no overshoot, inside 4.5 deg after 1.3 s.
// With two ticks of measurement delay and 1 cm noise the 1 m step still settles
// in 2.2 s without overshoot. Faster xy gains (wn 3 rad/s) ring with that
// delay. PD on the error tracks eq. 9's exponentially moving goal with ~6 %
// more error integral than the filter's own when w applies per 30 Hz step
// (controller_test FilteredGoalStepAddsLittleLagToEquationNine); at the
// simulator's default 100 Hz (0.5 s time constant) the goal moves faster than
// the speed cap below, and the controller's lag is about half of each
// re-goal's error (docs/runtime.md, "Where the quadrotor-vs-goal error comes
// from").
// Beyond the paper: the horizontal reference speed is capped (max_speed_mps)
// and the tilt is clamped as a vector (direction kept).

#include <optional>
#include <string>

#include "vantage/runtime/types.hpp"

namespace vantage::runtime {

struct ControllerOptions {
  double xy_kp = 0.40;                  // rad per m of error
  double xy_kd = 0.35;                  // rad per m/s
  double z_kp = 0.27;                   // N per m
  double z_ki = 0.10;                   // N per (m s)
  double z_kd = 0.16;                   // N per m/s
  double yaw_kp = 2.5;                  // (rad/s) per rad
  double yaw_kd = 0.05;                 // (rad/s) per rad/s
  double base_thrust_n = 0.030 * 9.81;  // feed-forward: m g of the default model
  double z_integral_limit_n = 0.08;     // |z_ki * integral| <= this (anti-windup)
  // The integral only accumulates while |e_z| is below this (conditional
  // integration): it exists for slow thrust loss, not to wind up during climbs.
  double z_integral_band_m = 0.15;
  // Horizontal speed limit (m/s; 0 disables). PD on x, y reads
  // kd (v_ref - v) with the reference velocity v_ref = g' + (kp / kd) e (the
  // goal's rate plus a closing speed) and v the measured velocity; v_ref is
  // capped at this (as a 2-D vector). Unsaturated it is exactly kp e + kd e';
  // a large or fast goal jump (a fast eq. 9 filter, the safety filter moving
  // the goal) is flown at a bounded speed instead of (kp / kd) e = 2.3 m/s for
  // 2 m, which carried the craft past the area's edge out of the cameras'
  // view. 1.5 m/s is above the scripted person's walking speed (1 m/s).
  double max_speed_mps = 1.5;
  double max_tilt_rad = 0.35;  // |(roll, pitch)| clamped to this (20 deg)
  double max_yaw_rate = 2.0;   // rad/s
  double min_thrust_n = 0.0;
  double max_thrust_n = 0.6;
  // First-order filter on the differentiated error (fused positions arrive at
  // ~30 Hz with noise); 0 disables.
  double derivative_time_constant_s = 0.05;
  // Paper: derivative of the error (a goal step kicks it; the eq. 9 low-pass
  // exists for that). true: derivative of the measurement only.
  bool derivative_on_measurement = false;
  std::string validate() const;
};

class Controller {
 public:
  // Precondition: options.validate() is empty.
  explicit Controller(const ControllerOptions& options = {});

  // goal and measured in the world frame; measured.yaw is the quadrotor's own
  // (IMU) yaw. t in seconds, non-decreasing; the first call has no derivative
  // or integral action. Not thread-safe.
  AttitudeCommand Update(const FlatPose& goal, const FlatPose& measured, double t);
  void Reset();
  const ControllerOptions& options() const { return options_; }
  double z_integral() const { return z_integral_; }

 private:
  ControllerOptions options_;
  std::optional<double> last_t_;
  Eigen::Vector4d last_signal_ = Eigen::Vector4d::Zero();  // e (or -measurement), yaw
  Eigen::Vector4d derivative_ = Eigen::Vector4d::Zero();   // filtered, world frame
  Eigen::Vector2d last_xy_ = Eigen::Vector2d::Zero();      // measured position
  Eigen::Vector2d velocity_xy_ = Eigen::Vector2d::Zero();  // filtered, world frame
  double z_integral_ = 0.0;                                // m s
};

}  // namespace vantage::runtime
