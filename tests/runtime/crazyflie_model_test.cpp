#include "vantage/runtime/crazyflie_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vantage/geometry/units.hpp"

namespace vantage::runtime {
namespace {

CrazyflieOptions NoDrag() {
  CrazyflieOptions o;
  o.linear_drag_n_per_mps = 0.0;
  return o;
}

TEST(CrazyflieModel, DefaultsDescribeACrazyflie) {
  const CrazyflieOptions o;
  EXPECT_EQ(o.validate(), "");
  EXPECT_NEAR(o.mass_kg, 0.03, 0.005);
  EXPECT_DOUBLE_EQ(o.arm_m, 0.046);
  EXPECT_GE(o.physics_rate_hz, 500.0);
  CrazyflieOptions bad;
  bad.physics_rate_hz = 200.0;
  bad.max_motor_thrust_n = 0.05;  // cannot lift 30 g
  const std::string e = bad.validate();
  EXPECT_NE(e.find("physics_rate_hz"), std::string::npos);
  EXPECT_NE(e.find("hover"), std::string::npos);
}

TEST(CrazyflieModel, HoverThrustEqualsWeightAndHolds) {
  const CrazyflieOptions o;
  CrazyflieModel m(o, CrazyflieModel::Hovering(o, {1.0, 2.0, 1.5}, 0.7));
  m.SetCommand({0.0, 0.0, 0.0, o.mass_kg * o.gravity_mps2});
  m.Advance(5.0);
  EXPECT_LT((m.state().position_world - Eigen::Vector3d(1.0, 2.0, 1.5)).norm(), 1e-9);
  EXPECT_NEAR(m.state().motor_thrust_n.sum(), o.mass_kg * o.gravity_mps2, 1e-12);
  EXPECT_NEAR(m.Attitude().yaw, 0.7, 1e-9);
  // 1 % less thrust: it sinks with a = 0.01 g (no drag).
  CrazyflieModel low(NoDrag(), CrazyflieModel::Hovering(NoDrag(), {0, 0, 2.0}, 0.0));
  low.SetCommand({0.0, 0.0, 0.0, 0.99 * o.mass_kg * o.gravity_mps2});
  low.Advance(1.0);
  // Motor lag 20 ms: the deficit builds up as 1 - exp(-t / tau); z drop is
  // 0.5 a t^2 minus a small lag correction a tau t (to first order).
  const double a = 0.01 * o.gravity_mps2, tau = o.motor_time_constant_s;
  EXPECT_NEAR(low.state().position_world.z(), 2.0 - (0.5 * a - a * tau), 2e-4);
}

TEST(CrazyflieModel, FreeFallWithoutThrust) {
  CrazyflieState s;
  s.position_world = {0.0, 0.0, 10.0};
  CrazyflieModel m(NoDrag(), s);
  m.SetCommand({0.0, 0.0, 0.0, 0.0});
  m.Advance(1.0);
  EXPECT_NEAR(m.state().position_world.z(), 10.0 - 0.5 * 9.81, 1e-9);
  EXPECT_NEAR(m.state().velocity_world.z(), -9.81, 1e-9);
  EXPECT_TRUE(m.state().motor_thrust_n.isZero());
}

TEST(CrazyflieModel, FreeFallWithLinearDragMatchesTheAnalyticSolution) {
  const CrazyflieOptions o;  // drag c = 0.01 N s/m
  CrazyflieState s;
  s.position_world = {0.0, 0.0, 10.0};
  CrazyflieModel m(o, s);
  m.Advance(1.0);
  const double k = o.linear_drag_n_per_mps / o.mass_kg, g = o.gravity_mps2, t = 1.0;
  // v' = -g - k v: v = -(g/k)(1 - e^{-kt}), z = z0 - (g/k) t + (g/k^2)(1 - e^{-kt}).
  EXPECT_NEAR(m.state().velocity_world.z(), -(g / k) * (1 - std::exp(-k * t)), 1e-9);
  EXPECT_NEAR(m.state().position_world.z(),
              10.0 - (g / k) * t + (g / (k * k)) * (1 - std::exp(-k * t)), 1e-9);
}

TEST(CrazyflieModel, RestsOnTheFloorUntilThrustExceedsWeight) {
  const CrazyflieOptions o;
  CrazyflieModel m(o);
  m.SetCommand({0.0, 0.0, 0.0, 0.5 * o.HoverThrust()});
  m.Advance(1.0);
  EXPECT_TRUE(m.on_ground());
  EXPECT_DOUBLE_EQ(m.state().position_world.z(), 0.0);
  m.SetCommand({0.0, 0.0, 0.0, 1.3 * o.HoverThrust()});
  m.Advance(0.5);
  EXPECT_FALSE(m.on_ground());
  EXPECT_GT(m.state().position_world.z(), 0.1);
}

TEST(CrazyflieModel, MotorsFollowAFirstOrderLag) {
  const CrazyflieOptions o;
  CrazyflieState s;
  s.position_world = {0, 0, 5};
  CrazyflieModel m(o, s);
  const double thrust = 0.4;
  m.SetCommand({0.0, 0.0, 0.0, thrust});
  m.Advance(o.motor_time_constant_s);
  // Level craft, zero rates: every motor moves toward thrust / 4 exactly as
  // 1 - exp(-t / tau) (the model holds the target over each step).
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(m.state().motor_thrust_n(i), thrust / 4 * (1 - std::exp(-1.0)), 1e-9);
}

TEST(CrazyflieModel, ThrustIsLimitedPerMotor) {
  const CrazyflieOptions o = NoDrag();
  CrazyflieModel m(o, CrazyflieModel::Hovering(o, {0, 0, 1}, 0));
  m.SetCommand({0.0, 0.0, 0.0, 10.0});
  m.Advance(0.3);  // motors saturate after ~5 tau
  const double v0 = m.state().velocity_world.z();
  m.Advance(0.1);
  const double accel = (m.state().velocity_world.z() - v0) / 0.1;
  EXPECT_NEAR(accel, 4 * o.max_motor_thrust_n / o.mass_kg - o.gravity_mps2, 1e-3);
  EXPECT_LE(m.state().motor_thrust_n.maxCoeff(), o.max_motor_thrust_n + 1e-12);
}

TEST(CrazyflieModel, MixerRoundTripAndTorqueSigns) {
  CrazyflieModel m;
  const Eigen::Vector4d f(0.05, 0.07, 0.06, 0.08);
  EXPECT_TRUE(m.WrenchToMix(m.MixToWrench(f)).isApprox(f, 1e-12));
  const Eigen::Vector4d w = m.MixToWrench(Eigen::Vector4d(1, 1, 0, 0));  // motors at +y
  EXPECT_NEAR(w(0), 2.0, 1e-12);
  EXPECT_GT(w(1), 0.0);           // left side up: positive roll torque about +x
  EXPECT_NEAR(w(3), 0.0, 1e-12);  // opposite spins cancel
  const Eigen::Vector4d front =
      m.MixToWrench(Eigen::Vector4d(1, 0, 0, 1));  // motors at +x
  EXPECT_LT(front(2), 0.0);  // nose up is negative pitch (positive pitch looks down)
}

// The firmware stand-in tracks angle commands; positive pitch (nose down)
// accelerates along +x body, positive roll along -y body.
TEST(CrazyflieModel, AttitudeCommandsTiltAndAccelerateAsDocumented) {
  const CrazyflieOptions o = NoDrag();
  CrazyflieModel m(o, CrazyflieModel::Hovering(o, {0, 0, 1}, 0.5 * geometry::kPi));
  m.SetCommand({0.0, 0.2, 0.0, o.HoverThrust() / std::cos(0.2)});
  m.Advance(0.5);
  EXPECT_NEAR(m.Attitude().pitch, 0.2, 0.005);
  // Heading +y: body +x is world +y.
  EXPECT_GT(m.state().velocity_world.y(), 0.5);
  EXPECT_LT(std::abs(m.state().velocity_world.x()), 0.05);
  EXPECT_LT(std::abs(m.state().velocity_world.z()), 0.05);

  CrazyflieModel r(o, CrazyflieModel::Hovering(o, {0, 0, 1}, 0.0));
  r.SetCommand({0.2, 0.0, 0.0, o.HoverThrust() / std::cos(0.2)});
  r.Advance(0.5);
  EXPECT_NEAR(r.Attitude().roll, 0.2, 0.005);
  EXPECT_LT(r.state().velocity_world.y(), -0.5);
}

TEST(CrazyflieModel, YawRateCommand) {
  const CrazyflieOptions o;
  CrazyflieModel m(o, CrazyflieModel::Hovering(o, {0, 0, 1}, 0.0));
  m.SetCommand({0.0, 0.0, 1.0, o.HoverThrust()});
  m.Advance(1.0);
  EXPECT_NEAR(m.state().omega_body.z(), 1.0, 0.01);
  // Rate loop k = 25/s behind the motor lag: closed loop k / (tau s^2 + s + k),
  // whose step response lags a pure rate by 1/k = 0.04 s, so yaw = 1 - 0.04.
  EXPECT_NEAR(m.Attitude().yaw, 0.96, 0.002);
  // Commands beyond the firmware's limit are clamped.
  m.SetCommand({0.0, 0.0, 100.0, o.HoverThrust()});
  m.Advance(1.0);
  EXPECT_NEAR(m.state().omega_body.z(), o.max_yaw_rate, 0.05);
}

// Torque-free tumbling of the asymmetric body (Euler's equations, no thrust):
// rotational energy and world-frame angular momentum are conserved; RK4 at
// 1 kHz keeps them to 1e-9 and agrees with 8 kHz, semi-implicit Euler drifts.
TEST(CrazyflieModel, IntegratorConservesTorqueFreeRotation) {
  auto run = [](double rate, Integrator integrator) {
    CrazyflieOptions o;
    o.physics_rate_hz = rate;
    o.integrator = integrator;
    CrazyflieState s;
    s.position_world = {0, 0, 100};
    s.omega_body = {3.0, 0.5, 2.0};
    CrazyflieModel m(o, s);
    m.Advance(2.0);
    return m;
  };
  const CrazyflieOptions o;
  const Eigen::Vector3d inertia = o.inertia_kgm2;
  const Eigen::Vector3d w0(3.0, 0.5, 2.0);
  const double e0 = 0.5 * w0.dot(inertia.cwiseProduct(w0));
  const Eigen::Vector3d l0 = inertia.cwiseProduct(w0);  // initial attitude: identity
  auto energy = [&](const CrazyflieModel& m) {
    const Eigen::Vector3d& w = m.state().omega_body;
    return 0.5 * w.dot(inertia.cwiseProduct(w));
  };
  auto momentum = [&](const CrazyflieModel& m) -> Eigen::Vector3d {
    return m.state().world_q_body * inertia.cwiseProduct(m.state().omega_body);
  };
  const CrazyflieModel rk4 = run(1000.0, Integrator::kRk4);
  EXPECT_NEAR(energy(rk4) / e0, 1.0, 1e-9);
  EXPECT_LT((momentum(rk4) - l0).norm() / l0.norm(), 1e-9);
  const CrazyflieModel fine = run(8000.0, Integrator::kRk4);
  EXPECT_LT(rk4.state().world_q_body.angularDistance(fine.state().world_q_body), 1e-9);
  const CrazyflieModel euler = run(1000.0, Integrator::kSemiImplicitEuler);
  EXPECT_GT(std::abs(energy(euler) / e0 - 1.0), 1e-6);
  EXPECT_LT(std::abs(energy(euler) / e0 - 1.0), 1e-1);
  // Translation is unaffected by the tumbling without thrust (falls with drag).
  const double k = o.linear_drag_n_per_mps / o.mass_kg, g = o.gravity_mps2;
  EXPECT_NEAR(rk4.state().position_world.z(),
              100.0 - (g / k) * 2.0 + (g / (k * k)) * (1 - std::exp(-k * 2.0)), 1e-9);
}

TEST(CrazyflieModel, ImuYawDriftsDeterministicallyAndBySeed) {
  CrazyflieOptions o;
  o.imu_yaw_drift_rate = 0.002;
  CrazyflieModel m(o, CrazyflieModel::Hovering(o, {0, 0, 1}, 0.0));
  m.SetCommand({0, 0, 0, o.HoverThrust()});
  m.Advance(10.0);
  EXPECT_NEAR(m.imu_yaw_bias(), 0.02, 1e-9);
  EXPECT_NEAR(m.ImuYaw() - m.Attitude().yaw, 0.02, 1e-9);

  o.imu_yaw_drift_rate = 0.0;
  o.imu_yaw_random_walk = 0.01;  // rad / sqrt(s)
  auto bias = [&](std::uint64_t seed) {
    CrazyflieOptions so = o;
    so.seed = seed;
    CrazyflieModel sm(so, CrazyflieModel::Hovering(so, {0, 0, 1}, 0.0));
    sm.SetCommand({0, 0, 0, so.HoverThrust()});
    sm.Advance(2.0);
    return sm.imu_yaw_bias();
  };
  EXPECT_DOUBLE_EQ(bias(42), bias(42));
  EXPECT_NE(bias(42), bias(43));
  // Random walk: Var = sigma^2 t = 2e-4 rad^2 after 2 s.
  double sum2 = 0.0;
  const int n = 100;
  for (int s = 0; s < n; ++s) sum2 += bias(1000 + s) * bias(1000 + s);
  EXPECT_NEAR(sum2 / n, 2e-4, 0.8e-4);
}

}  // namespace
}  // namespace vantage::runtime
