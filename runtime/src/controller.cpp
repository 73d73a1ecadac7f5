#include "vantage/runtime/controller.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "option_errors.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::runtime {

using geometry::WrapAngle;

std::string ControllerOptions::validate() const {
  detail::OptionErrors errors;
  errors.NonNegative("xy_kp", xy_kp);
  errors.NonNegative("xy_kd", xy_kd);
  errors.NonNegative("z_kp", z_kp);
  errors.NonNegative("z_ki", z_ki);
  errors.NonNegative("z_kd", z_kd);
  errors.NonNegative("yaw_kp", yaw_kp);
  errors.NonNegative("yaw_kd", yaw_kd);
  errors.NonNegative("base_thrust_n", base_thrust_n);
  errors.NonNegative("z_integral_limit_n", z_integral_limit_n);
  errors.NonNegative("z_integral_band_m", z_integral_band_m);
  errors.NonNegative("max_speed_mps", max_speed_mps);
  errors.InRange("max_tilt_rad", max_tilt_rad, 0.0, 0.5 * geometry::kPi, "(0, pi/2)");
  errors.Above("max_yaw_rate", max_yaw_rate, 0.0);
  errors.NonNegative("min_thrust_n", min_thrust_n);
  if (!(max_thrust_n > min_thrust_n))
    errors.stream() << "max_thrust_n must be > min_thrust_n (got " << max_thrust_n
                    << "); ";
  errors.NonNegative("derivative_time_constant_s", derivative_time_constant_s);
  return errors.str();
}

Controller::Controller(const ControllerOptions& options) : options_(options) {
  assert(options_.validate().empty());
}

void Controller::Reset() {
  last_t_.reset();
  derivative_.setZero();
  velocity_xy_.setZero();
  z_integral_ = 0.0;
}

AttitudeCommand Controller::Update(const FlatPose& goal, const FlatPose& measured,
                                   double t) {
  const Eigen::Vector3d e_world = goal.position_world - measured.position_world;
  const double e_yaw = WrapAngle(goal.yaw - measured.yaw);
  // The differentiated signal: the error, or minus the measurement.
  Eigen::Vector4d signal;
  if (options_.derivative_on_measurement)
    signal << -measured.position_world, -measured.yaw;
  else
    signal << e_world, e_yaw;

  const double dt = last_t_ ? t - *last_t_ : 0.0;
  if (last_t_ && dt > 0.0) {
    Eigen::Vector4d diff = signal - last_signal_;
    diff(3) = WrapAngle(diff(3));
    const Eigen::Vector4d raw = diff / dt;
    const double tau = options_.derivative_time_constant_s;
    const double a = tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0;
    derivative_ += a * (raw - derivative_);
    velocity_xy_ +=
        a * ((measured.position_world.head<2>() - last_xy_) / dt - velocity_xy_);
    // Integral with clamping anti-windup.
    if (options_.z_ki > 0.0 && std::abs(e_world.z()) < options_.z_integral_band_m) {
      const double limit = options_.z_integral_limit_n / options_.z_ki;
      z_integral_ = std::clamp(z_integral_ + e_world.z() * dt, -limit, limit);
    }
  }
  if (!last_t_ || dt > 0.0) {
    last_t_ = t;
    last_signal_ = signal;
    last_xy_ = measured.position_world.head<2>();
  }

  // Horizontal PD in the world frame: kp e + kd e' = kd (v_ref - v) with
  // v_ref = (e' + v) + (kp / kd) e, capped at max_speed_mps. (With the
  // derivative on the measurement e' = -v and v_ref is the closing speed.)
  const Eigen::Vector2d e_xy = e_world.head<2>();
  const Eigen::Vector2d de_xy = derivative_.head<2>();
  Eigen::Vector2d u_world = options_.xy_kp * e_xy + options_.xy_kd * de_xy;
  if (options_.max_speed_mps > 0.0 && options_.xy_kd > 0.0) {
    Eigen::Vector2d v_ref =
        de_xy + velocity_xy_ + (options_.xy_kp / options_.xy_kd) * e_xy;
    const double speed = v_ref.norm();
    if (speed > options_.max_speed_mps) v_ref *= options_.max_speed_mps / speed;
    u_world = options_.xy_kd * (v_ref - velocity_xy_);
  }
  // Rotate into the quadrotor's heading frame.
  const double c = std::cos(measured.yaw), s = std::sin(measured.yaw);
  const double ux = c * u_world.x() + s * u_world.y();
  const double uy = -s * u_world.x() + c * u_world.y();

  AttitudeCommand cmd;
  // The tilt is clamped as a vector: clamping pitch and roll one by one would
  // turn the thrust away from the error when both saturate.
  const double tilt = options_.max_tilt_rad;
  const double norm = std::hypot(ux, uy);
  const double scale = norm > tilt ? tilt / norm : 1.0;
  // Positive pitch (nose down) accelerates along +x; positive roll along -y.
  cmd.pitch = scale * ux;
  cmd.roll = -scale * uy;
  cmd.yaw_rate = std::clamp(options_.yaw_kp * e_yaw + options_.yaw_kd * derivative_(3),
                            -options_.max_yaw_rate, options_.max_yaw_rate);
  cmd.thrust_n =
      std::clamp(options_.base_thrust_n + options_.z_kp * e_world.z() +
                     options_.z_ki * z_integral_ + options_.z_kd * derivative_.z(),
                 options_.min_thrust_n, options_.max_thrust_n);
  return cmd;
}

}  // namespace vantage::runtime
