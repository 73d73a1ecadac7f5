#include "vantage/runtime/kalman_filter.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>

#include "vantage/geometry/units.hpp"

namespace vantage::runtime {

template <int N>
ConstantVelocityKalman<N>::ConstantVelocityKalman(const Vec& position,
                                                  const MeasCov& position_cov,
                                                  double velocity_var, bool wrap_angles)
    : wrap_(wrap_angles) {
  x_.setZero();
  x_.template head<N>() = position;
  if (wrap_)
    for (int i = 0; i < N; ++i) x_(i) = geometry::WrapAngle(x_(i));
  p_.setZero();
  p_.template topLeftCorner<N, N>() = position_cov;
  p_.template bottomRightCorner<N, N>() = MeasCov::Identity() * velocity_var;
}

template <int N>
typename ConstantVelocityKalman<N>::Cov ConstantVelocityKalman<N>::TransitionMatrix(
    double dt) {
  Cov f = Cov::Identity();
  f.template topRightCorner<N, N>() = MeasCov::Identity() * dt;
  return f;
}

template <int N>
typename ConstantVelocityKalman<N>::Cov ConstantVelocityKalman<N>::ProcessNoise(
    double dt, double q) {
  Cov m;
  const MeasCov i = MeasCov::Identity();
  m.template topLeftCorner<N, N>() = i * (q * dt * dt * dt / 3.0);
  m.template topRightCorner<N, N>() = i * (q * dt * dt / 2.0);
  m.template bottomLeftCorner<N, N>() = i * (q * dt * dt / 2.0);
  m.template bottomRightCorner<N, N>() = i * (q * dt);
  return m;
}

template <int N>
void ConstantVelocityKalman<N>::Predict(double dt, double accel_psd) {
  if (!(dt > 0.0)) return;
  const Cov f = TransitionMatrix(dt);
  x_ = f * x_;
  if (wrap_)
    for (int i = 0; i < N; ++i) x_(i) = geometry::WrapAngle(x_(i));
  p_ = f * p_ * f.transpose() + ProcessNoise(dt, accel_psd);
}

template <int N>
typename ConstantVelocityKalman<N>::Vec ConstantVelocityKalman<N>::Innovation(
    const Vec& z) const {
  Vec y = z - x_.template head<N>();
  if (wrap_)
    for (int i = 0; i < N; ++i) y(i) = geometry::WrapAngle(y(i));
  return y;
}

template <int N>
typename ConstantVelocityKalman<N>::MeasCov
ConstantVelocityKalman<N>::InnovationCovariance(const MeasCov& r) const {
  return p_.template topLeftCorner<N, N>() + r;
}

template <int N>
double ConstantVelocityKalman<N>::MahalanobisSquared(const Vec& z,
                                                     const MeasCov& r) const {
  const Vec y = Innovation(z);
  return y.dot(InnovationCovariance(r).ldlt().solve(y));
}

template <int N>
void ConstantVelocityKalman<N>::Update(const Vec& z, const MeasCov& r) {
  const Vec y = Innovation(z);
  const MeasCov s = InnovationCovariance(r);
  // K = P H^T S^-1, with H = [I 0] so P H^T is the left block column of P.
  const Eigen::Matrix<double, 2 * N, N> pht = p_.template leftCols<N>();
  const Eigen::Matrix<double, 2 * N, N> k = s.ldlt().solve(pht.transpose()).transpose();
  x_ += k * y;
  if (wrap_)
    for (int i = 0; i < N; ++i) x_(i) = geometry::WrapAngle(x_(i));
  Cov i_kh = Cov::Identity();
  i_kh.template leftCols<N>() -= k;
  p_ = i_kh * p_ * i_kh.transpose() + k * r * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
}

template <int N>
typename ConstantVelocityKalman<N>::Vec ConstantVelocityKalman<N>::PredictedPosition(
    double dt) const {
  Vec p = x_.template head<N>() + x_.template tail<N>() * std::max(0.0, dt);
  if (wrap_)
    for (int i = 0; i < N; ++i) p(i) = geometry::WrapAngle(p(i));
  return p;
}

template class ConstantVelocityKalman<1>;
template class ConstantVelocityKalman<3>;

}  // namespace vantage::runtime
