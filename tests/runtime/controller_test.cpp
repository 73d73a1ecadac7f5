#include "vantage/runtime/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>
#include <tuple>
#include <vector>

#include "vantage/geometry/units.hpp"
#include "vantage/runtime/crazyflie_model.hpp"
#include "vantage/runtime/goal.hpp"

namespace vantage::runtime {
namespace {

using geometry::kPi;
using geometry::WrapAngle;

constexpr double kControlHz = 30.0;  // the paper's Kinect rate

struct Trace {
  std::vector<double> t;
  std::vector<FlatPose> pose;
  std::vector<AttitudeCommand> cmd;
};

// Closed loop: controller at 30 Hz on the true pose (IMU yaw), model at 1 kHz.
Trace Fly(CrazyflieModel& model, Controller& controller, const FlatPose& goal,
          double seconds) {
  Trace tr;
  const double dt = 1.0 / kControlHz;
  const int steps = static_cast<int>(std::lround(seconds * kControlHz));
  for (int i = 0; i <= steps; ++i) {
    const double t = i * dt;
    FlatPose measured = model.TruePose();
    measured.yaw = model.ImuYaw();
    const AttitudeCommand cmd = controller.Update(goal, measured, t);
    model.SetCommand(cmd);
    tr.t.push_back(t);
    tr.pose.push_back(model.TruePose());
    tr.cmd.push_back(cmd);
    model.Advance(dt);
  }
  return tr;
}

struct StepMetrics {
  double overshoot = 0.0;   // beyond the target, in units of the signal
  double settling_s = 0.0;  // last time outside the band
};

StepMetrics Measure(const Trace& tr, double start, double target, double band,
                    double (*signal)(const FlatPose&)) {
  StepMetrics m;
  const double dir = target > start ? 1.0 : -1.0;
  for (size_t i = 0; i < tr.t.size(); ++i) {
    const double s = signal(tr.pose[i]);
    m.overshoot = std::max(m.overshoot, dir * (s - target));
    if (std::abs(s - target) > band) m.settling_s = tr.t[i];
  }
  return m;
}

double X(const FlatPose& p) { return p.position_world.x(); }
double Y(const FlatPose& p) { return p.position_world.y(); }
double Z(const FlatPose& p) { return p.position_world.z(); }

CrazyflieOptions QuietModel() {
  CrazyflieOptions o;  // no drift, no sag
  return o;
}

// Stated design targets: a 1 m step in x or y settles to within 5 cm in 4 s
// with < 10 % overshoot; z (0.5 m) within 2.5 cm in 4 s with < 15 %; yaw (90
// deg) within 4.5 deg in 2.5 s with < 10 %. Other axes stay within 5 cm.
TEST(Controller, StepInXSettles) {
  CrazyflieModel model(QuietModel(),
                       CrazyflieModel::Hovering(QuietModel(), {0, 0, 1}, 0.0));
  Controller c;
  const Trace tr = Fly(model, c, FlatPose{{1.0, 0.0, 1.0}, 0.0}, 8.0);
  const StepMetrics m = Measure(tr, 0.0, 1.0, 0.05, X);
  EXPECT_LT(m.overshoot, 0.10);
  EXPECT_LT(m.settling_s, 4.0);
  for (const FlatPose& p : tr.pose) {
    EXPECT_LT(std::abs(p.position_world.y()), 0.05);
    EXPECT_LT(std::abs(p.position_world.z() - 1.0), 0.05);
  }
  EXPECT_LT(std::abs(tr.pose.back().position_world.x() - 1.0), 0.01);
}

TEST(Controller, StepInYSettles) {
  CrazyflieModel model(QuietModel(),
                       CrazyflieModel::Hovering(QuietModel(), {0, 0, 1}, 0.0));
  Controller c;
  const Trace tr = Fly(model, c, FlatPose{{0.0, -1.0, 1.0}, 0.0}, 8.0);
  const StepMetrics m = Measure(tr, 0.0, -1.0, 0.05, Y);
  EXPECT_LT(m.overshoot, 0.10);
  EXPECT_LT(m.settling_s, 4.0);
  for (const FlatPose& p : tr.pose) EXPECT_LT(std::abs(p.position_world.x()), 0.05);
}

// The error is rotated into the quadrotor's heading: flying "world +x" with the
// nose pointing along +y needs roll, not pitch. A sign error would diverge.
TEST(Controller, StepInXWhileYawedNinetyDegrees) {
  CrazyflieModel model(QuietModel(),
                       CrazyflieModel::Hovering(QuietModel(), {0, 0, 1}, 0.5 * kPi));
  Controller c;
  const Trace tr = Fly(model, c, FlatPose{{1.0, 0.0, 1.0}, 0.5 * kPi}, 8.0);
  const StepMetrics m = Measure(tr, 0.0, 1.0, 0.05, X);
  EXPECT_LT(m.overshoot, 0.10);
  EXPECT_LT(m.settling_s, 4.0);
  EXPECT_GT(std::abs(tr.cmd[1].roll), 0.1);  // commanded through roll
  EXPECT_LT(std::abs(tr.cmd[1].pitch), 0.02);
}

TEST(Controller, StepInZSettles) {
  CrazyflieModel model(QuietModel(),
                       CrazyflieModel::Hovering(QuietModel(), {0, 0, 1}, 0.0));
  Controller c;
  const Trace tr = Fly(model, c, FlatPose{{0.0, 0.0, 1.5}, 0.0}, 8.0);
  const StepMetrics m = Measure(tr, 1.0, 1.5, 0.025, Z);
  EXPECT_LT(m.overshoot, 0.075);
  EXPECT_LT(m.settling_s, 4.0);
}

TEST(Controller, StepInYawSettles) {
  CrazyflieModel model(QuietModel(),
                       CrazyflieModel::Hovering(QuietModel(), {0, 0, 1}, 0.0));
  Controller c;
  const double target = 0.5 * kPi;
  const Trace tr = Fly(model, c, FlatPose{{0.0, 0.0, 1.0}, target}, 6.0);
  const StepMetrics m = Measure(tr, 0.0, target, geometry::DegToRad(4.5),
                                [](const FlatPose& p) { return p.yaw; });
  EXPECT_LT(m.overshoot, 0.1 * target);
  EXPECT_LT(m.settling_s, 2.5);
  for (const FlatPose& p : tr.pose)
    EXPECT_LT((p.position_world - Eigen::Vector3d(0, 0, 1)).norm(), 0.05);
}

TEST(Controller, YawTakesTheShortWayAcrossPi) {
  CrazyflieModel model(QuietModel(),
                       CrazyflieModel::Hovering(QuietModel(), {0, 0, 1}, kPi - 0.2));
  Controller c;
  const Trace tr = Fly(model, c, FlatPose{{0.0, 0.0, 1.0}, -kPi + 0.2}, 3.0);
  EXPECT_GT(tr.cmd[0].yaw_rate, 0.0);  // +0.4 rad through pi, not -5.9 rad
  EXPECT_LT(std::abs(WrapAngle(tr.pose.back().yaw - (-kPi + 0.2))), 0.02);
}

// Even with a wrong feed-forward (10 % low), the steady hover command is the
// craft's weight m g: the z integral supplies the difference.
TEST(Controller, HoverThrustConvergesToWeight) {
  const CrazyflieOptions o = QuietModel();
  CrazyflieModel model(o, CrazyflieModel::Hovering(o, {0.2, 0.3, 1.0}, 0.3));
  ControllerOptions co;
  co.base_thrust_n = 0.9 * o.mass_kg * o.gravity_mps2;
  Controller c(co);
  const Trace tr = Fly(model, c, FlatPose{{0.2, 0.3, 1.0}, 0.3}, 25.0);
  EXPECT_NEAR(tr.cmd.back().thrust_n, o.mass_kg * o.gravity_mps2, 2e-4);
  EXPECT_LT((tr.pose.back().position_world - Eigen::Vector3d(0.2, 0.3, 1.0)).norm(),
            5e-3);
}

// Paper: "The integral part is included for z to compensate the power drop
// during the flight." With a sagging battery the PID holds height; PD alone
// sags by about deficit / kp.
TEST(Controller, ZIntegralCompensatesBatterySag) {
  CrazyflieOptions o = QuietModel();
  o.battery_sag_per_s = 0.005;  // 10 % thrust loss after 20 s
  auto final_error = [&](double ki) {
    CrazyflieModel model(o, CrazyflieModel::Hovering(o, {0, 0, 1}, 0.0));
    ControllerOptions co;
    co.z_ki = ki;
    Controller c(co);
    const Trace tr = Fly(model, c, FlatPose{{0.0, 0.0, 1.0}, 0.0}, 20.0);
    return std::abs(tr.pose.back().position_world.z() - 1.0);
  };
  EXPECT_LT(final_error(ControllerOptions{}.z_ki), 0.03);
  EXPECT_GT(final_error(0.0), 0.08);
}

// A 3 m diagonal jump (the paper path's re-goals are ~2 m; with a fast eq. 9
// filter the goal arrives almost as a step): flown at the closing-speed cap,
// straight, and braked without overshoot. Without the cap the PD builds up
// more than 2 m/s (toward (kp / kd) e = 3.4 m/s) on saturated tilt.
TEST(Controller, LargeJumpIsFlownAtTheSpeedLimitWithoutOvershoot) {
  auto fly = [](double max_speed) {
    CrazyflieModel model(QuietModel(),
                         CrazyflieModel::Hovering(QuietModel(), {0, 0, 1}, 0.0));
    ControllerOptions o;
    o.max_speed_mps = max_speed;
    Controller c(o);
    const Eigen::Vector3d goal(2.1213, 2.1213, 1.0);
    const double dt = 1.0 / kControlHz;
    double top_speed = 0.0, overshoot = 0.0, off_line = 0.0;
    for (int i = 0; i <= 10 * 30; ++i) {
      FlatPose m = model.TruePose();
      model.SetCommand(c.Update(FlatPose{goal, 0.0}, m, i * dt));
      model.Advance(dt);
      const Eigen::Vector3d p = model.state().position_world;
      top_speed = std::max(top_speed, model.state().velocity_world.head<2>().norm());
      const Eigen::Vector2d dir = goal.head<2>().normalized();
      overshoot = std::max(overshoot, p.head<2>().dot(dir) - 3.0);
      off_line = std::max(off_line, std::abs(p.x() - p.y()) / std::sqrt(2.0));
    }
    return std::tuple{top_speed, overshoot, off_line};
  };
  const auto [speed, overshoot, off_line] = fly(ControllerOptions{}.max_speed_mps);
  EXPECT_LT(speed, 1.1 * ControllerOptions{}.max_speed_mps);
  EXPECT_GT(speed, 0.9 * ControllerOptions{}.max_speed_mps);
  EXPECT_LT(overshoot, 0.05);
  EXPECT_LT(off_line, 0.02);  // straight: the tilt keeps the error's direction
  const auto [free_speed, free_overshoot, free_off_line] = fly(0.0);
  EXPECT_GT(free_speed, 2.0);
  EXPECT_LT(free_off_line, 0.02);
}

TEST(Controller, CommandsAreClamped) {
  Controller c;
  const FlatPose here{{0, 0, 1}, 0};
  const AttitudeCommand cmd = c.Update(FlatPose{{100, -100, 50}, 3.0}, here, 0.0);
  const ControllerOptions& o = c.options();
  // The tilt is clamped as a vector, keeping the error's direction: equal +x
  // and -y errors give equal pitch and (positive) roll.
  EXPECT_NEAR(std::hypot(cmd.pitch, cmd.roll), o.max_tilt_rad, 1e-12);
  EXPECT_NEAR(cmd.pitch, o.max_tilt_rad / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(cmd.roll, o.max_tilt_rad / std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(cmd.yaw_rate, o.max_yaw_rate);
  EXPECT_DOUBLE_EQ(cmd.thrust_n, o.max_thrust_n);
}

TEST(Controller, DerivativeOnMeasurementAvoidsTheGoalKick) {
  const FlatPose here{{0, 0, 1}, 0};
  ControllerOptions o;
  o.derivative_time_constant_s = 0.0;
  Controller on_error(o);
  o.derivative_on_measurement = true;
  Controller on_measurement(o);
  on_error.Update(here, here, 0.0);
  on_measurement.Update(here, here, 0.0);
  const FlatPose goal{{0.1, 0, 1}, 0};
  const double dt = 1.0 / 30.0;
  // Error derivative: 0.1 m / dt kicks pitch to kp e + kd e' = 0.04 + 0.35 * 3.
  EXPECT_NEAR(on_error.Update(goal, here, dt).pitch, std::min(0.35, 0.04 + 0.35 * 3.0),
              1e-12);
  EXPECT_NEAR(on_measurement.Update(goal, here, dt).pitch, 0.04, 1e-12);
}

// The closed loop of the simulator measures the quadrotor through the fused
// track: a few ticks old and noisy. A 1 m step still settles without ringing
// with two ticks (67 ms) of delay and 1 cm of white noise per axis.
TEST(Controller, StepSettlesWithMeasurementDelayAndNoise) {
  CrazyflieModel model(QuietModel(),
                       CrazyflieModel::Hovering(QuietModel(), {0, 0, 1}, 0.0));
  Controller c;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::deque<FlatPose> history;
  Trace tr;
  const double dt = 1.0 / kControlHz;
  const FlatPose goal{{1.0, 0.0, 1.0}, 0.0};
  for (int i = 0; i <= 8 * 30; ++i) {
    history.push_back(model.TruePose());
    if (history.size() > 3) history.pop_front();  // measurement 2 ticks old
    FlatPose measured = history.front();
    measured.position_world += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const AttitudeCommand cmd = c.Update(goal, measured, i * dt);
    model.SetCommand(cmd);
    tr.t.push_back(i * dt);
    tr.pose.push_back(model.TruePose());
    tr.cmd.push_back(cmd);
    model.Advance(dt);
  }
  const StepMetrics m = Measure(tr, 0.0, 1.0, 0.05, X);
  EXPECT_LT(m.overshoot, 0.10);
  EXPECT_LT(m.settling_s, 4.0);
  EXPECT_LT(std::abs(tr.pose.back().position_world.x() - 1.0), 0.03);
}

// Eq. 9 turns a goal step into an exponential approach; PD on the error (the
// paper's controller) tracks that moving goal with almost no lag of its own, so
// the quadrotor's error integral is within 10 % of the filter's own at w per
// 30 Hz step (with the simulator's default 100 Hz filter the goal outruns the
// speed cap and the controller's lag matters; docs/runtime.md).
// The derivative of the measurement instead lags by about kd / kp x speed.
TEST(Controller, FilteredGoalStepAddsLittleLagToEquationNine) {
  auto integrals = [](bool derivative_on_measurement) {
    CrazyflieModel model(QuietModel(),
                         CrazyflieModel::Hovering(QuietModel(), {0, 0, 1}, 0.0));
    ControllerOptions o;
    o.derivative_on_measurement = derivative_on_measurement;
    Controller c(o);
    GoalLowPass low_pass;  // w = 0.98 per 30 Hz tick: time constant 1.65 s
    low_pass.Update(FlatPose{{0.0, 0.0, 1.0}, 0.0});
    const FlatPose held{{2.0, 0.0, 1.0}, 0.0};
    const double dt = 1.0 / kControlHz;
    double filter_iae = 0.0, quad_iae = 0.0;
    for (int i = 0; i <= 15 * 30; ++i) {
      const FlatPose filtered = low_pass.Update(held);
      FlatPose measured = model.TruePose();
      measured.yaw = model.ImuYaw();
      model.SetCommand(c.Update(filtered, measured, i * dt));
      filter_iae += (held.position_world - filtered.position_world).norm() * dt;
      quad_iae += (held.position_world - model.TruePose().position_world).norm() * dt;
      model.Advance(dt);
    }
    return std::pair{filter_iae, quad_iae};
  };
  const auto [filter_iae, quad_iae] = integrals(false);
  // The filter alone: 2 m x 1.65 s (discrete: -dt / ln 0.98).
  EXPECT_NEAR(filter_iae, 2.0 * (-1.0 / 30.0 / std::log(0.98)), 0.05);
  EXPECT_LT(quad_iae, 1.10 * filter_iae);  // measured: +6 %
  const auto [unused, lagging_iae] = integrals(true);
  EXPECT_GT(lagging_iae, 1.3 * filter_iae);
}

TEST(Controller, OptionsValidate) {
  EXPECT_EQ(ControllerOptions{}.validate(), "");
  ControllerOptions o;
  o.max_tilt_rad = 2.0;
  o.xy_kp = -1.0;
  const std::string e = o.validate();
  EXPECT_NE(e.find("max_tilt_rad"), std::string::npos);
  EXPECT_NE(e.find("xy_kp"), std::string::npos);
}

TEST(Controller, OptionsValidateExcludesTheOpenEnds) {
  ControllerOptions o;
  o.max_tilt_rad = 0.0;
  EXPECT_EQ(o.validate(), "max_tilt_rad must be in (0, pi/2) (got 0)");
  o.max_tilt_rad = 0.5 * kPi;
  EXPECT_EQ(o.validate(), "max_tilt_rad must be in (0, pi/2) (got 1.5708)");
  o.max_tilt_rad = 0.4 * kPi;
  EXPECT_EQ(o.validate(), "");
}

}  // namespace
}  // namespace vantage::runtime
