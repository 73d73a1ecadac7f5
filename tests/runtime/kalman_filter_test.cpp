#include "vantage/runtime/kalman_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "vantage/geometry/units.hpp"

namespace vantage::runtime {
namespace {

using Kf3 = ConstantVelocityKalman<3>;
using Kf1 = ConstantVelocityKalman<1>;

TEST(KalmanFilter, ProcessNoiseAndTransitionMatchTheContinuousModel) {
  const double dt = 0.1, q = 2.0;
  const Kf1::Cov f = Kf1::TransitionMatrix(dt);
  EXPECT_DOUBLE_EQ(f(0, 1), dt);
  EXPECT_DOUBLE_EQ(f(1, 0), 0.0);
  const Kf1::Cov qm = Kf1::ProcessNoise(dt, q);
  // Integral over [0, dt] of [s; 1][s 1] q ds.
  EXPECT_NEAR(qm(0, 0), q * dt * dt * dt / 3.0, 1e-15);
  EXPECT_NEAR(qm(0, 1), q * dt * dt / 2.0, 1e-15);
  EXPECT_NEAR(qm(1, 1), q * dt, 1e-15);
}

TEST(KalmanFilter, PredictPropagatesMeanAndCovariance) {
  Kf1 kf(Eigen::Matrix<double, 1, 1>(1.0), Eigen::Matrix<double, 1, 1>(0.04), 0.25);
  kf.Predict(0.1, 1.0);
  kf.Update(Eigen::Matrix<double, 1, 1>(1.2), Eigen::Matrix<double, 1, 1>(0.01));
  ASSERT_GT(std::abs(kf.velocity()(0)), 0.1);  // correlated, moving state
  const Kf1::Cov p0 = kf.covariance();
  const Kf1::State x0 = kf.state();
  kf.Predict(0.5, 3.0);
  const Kf1::Cov f = Kf1::TransitionMatrix(0.5);
  EXPECT_TRUE(kf.state().isApprox(f * x0));
  EXPECT_TRUE(
      kf.covariance().isApprox(f * p0 * f.transpose() + Kf1::ProcessNoise(0.5, 3.0)));
}

// With no process noise and a diffuse prior, the filter's estimate after n
// measurements is the least-squares line p0 + v t through them (weighted by the
// measurement variances), a closed-form answer.
TEST(KalmanFilter, ZeroProcessNoiseEqualsLeastSquaresLineFit) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::Vector3d p0(1.0, -2.0, 0.5), v(0.8, 0.3, -0.1);
  const double dt = 1.0 / 30.0, sigma = 0.05;
  const int n = 40;
  std::vector<double> ts;
  std::vector<Eigen::Vector3d> zs;
  for (int i = 0; i < n; ++i) {
    ts.push_back(i * dt);
    zs.push_back(p0 + v * ts.back() +
                 Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  Kf3 kf(zs[0], Eigen::Matrix3d::Identity() * 1e8, 1e8);
  kf.Update(zs[0], Eigen::Matrix3d::Identity() * sigma * sigma);
  for (int i = 1; i < n; ++i) {
    kf.Predict(dt, 0.0);
    kf.Update(zs[i], Eigen::Matrix3d::Identity() * sigma * sigma);
  }
  // Least squares per axis for p(t_end) = a + b t_end.
  Eigen::MatrixXd a(n, 2);
  for (int i = 0; i < n; ++i) a.row(i) << 1.0, ts[i];
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) y(i) = zs[i](axis);
    const Eigen::Vector2d ab = (a.transpose() * a).ldlt().solve(a.transpose() * y);
    EXPECT_NEAR(kf.position()(axis), ab(0) + ab(1) * ts.back(), 1e-6) << axis;
    EXPECT_NEAR(kf.velocity()(axis), ab(1), 1e-5) << axis;
  }
}

TEST(KalmanFilter, TracksExactConstantVelocityWithProcessNoise) {
  const Eigen::Vector3d p0(0.0, 0.0, 1.0), v(1.0, -0.5, 0.0);
  Kf3 kf(p0, Eigen::Matrix3d::Identity() * 0.01, 1.0);
  const double dt = 0.02;
  for (int i = 1; i <= 300; ++i) {
    kf.Predict(dt, 1.0);
    kf.Update(p0 + v * (i * dt), Eigen::Matrix3d::Identity() * 1e-4);
  }
  EXPECT_LT((kf.position() - (p0 + v * 6.0)).norm(), 1e-6);
  EXPECT_LT((kf.velocity() - v).norm(), 1e-4);
  // Extrapolation without changing the filter.
  EXPECT_LT((kf.PredictedPosition(0.5) - (p0 + v * 6.5)).norm(), 1e-4);
  EXPECT_LT((kf.position() - (p0 + v * 6.0)).norm(), 1e-6);
}

TEST(KalmanFilter, StaticFusionIsInverseVarianceWeighting) {
  // Two measurements of a static quantity at the same time: the posterior mean
  // is the inverse-variance weighted average.
  const double r1 = 0.01, r2 = 0.04;
  Kf1 kf(Eigen::Matrix<double, 1, 1>(2.0), Eigen::Matrix<double, 1, 1>(r1), 1.0);
  kf.Update(Eigen::Matrix<double, 1, 1>(3.0), Eigen::Matrix<double, 1, 1>(r2));
  const double expected = (2.0 / r1 + 3.0 / r2) / (1.0 / r1 + 1.0 / r2);
  EXPECT_NEAR(kf.position()(0), expected, 1e-12);
  EXPECT_NEAR(kf.covariance()(0, 0), 1.0 / (1.0 / r1 + 1.0 / r2), 1e-12);
}

TEST(KalmanFilter, MahalanobisDistance) {
  Kf3 kf(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 0.03, 1.0);
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 0.01;
  // S = 0.04 I: d^2 = |y|^2 / 0.04.
  EXPECT_NEAR(kf.MahalanobisSquared(Eigen::Vector3d(0.2, 0.0, 0.0), r), 1.0, 1e-12);
  EXPECT_NEAR(kf.MahalanobisSquared(Eigen::Vector3d(0.2, 0.2, 0.2), r), 3.0, 1e-12);
}

TEST(KalmanFilter, AngleFilterWrapsAcrossPi) {
  const double a = geometry::kPi - 0.05;
  Kf1 kf(Eigen::Matrix<double, 1, 1>(a), Eigen::Matrix<double, 1, 1>(0.01), 0.01, true);
  // A measurement just across the cut is a small innovation, not ~2 pi.
  const Eigen::Matrix<double, 1, 1> z(-geometry::kPi + 0.05);
  EXPECT_NEAR(kf.Innovation(z)(0), 0.1, 1e-12);
  kf.Update(z, Eigen::Matrix<double, 1, 1>(0.01));
  // Equal variances: halfway, i.e. exactly at pi.
  EXPECT_NEAR(std::abs(kf.position()(0)), geometry::kPi, 1e-9);
}

}  // namespace
}  // namespace vantage::runtime
