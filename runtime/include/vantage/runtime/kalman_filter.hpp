#pragma once
// Constant-velocity Kalman filter in N dimensions (state [p, v]), position
// measurements, continuous white-noise-acceleration process model:
//   F = [I dt*I; 0 I],  Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I]
// (q = acceleration power spectral density, m^2/s^3). With `wrap_angles` the
// position is an angle: innovations and the stored angle wrap to (-pi, pi].
// Instantiated for N = 1 (yaw) and N = 3 (position). Value type, not
// thread-safe for mutation.

#include <Eigen/Core>

namespace vantage::runtime {

template <int N>
class ConstantVelocityKalman {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using MeasCov = Eigen::Matrix<double, N, N>;
  using State = Eigen::Matrix<double, 2 * N, 1>;
  using Cov = Eigen::Matrix<double, 2 * N, 2 * N>;

  ConstantVelocityKalman() = default;
  // Starts at `position` with covariance `position_cov`, zero velocity with
  // variance `velocity_var` per axis.
  ConstantVelocityKalman(const Vec& position, const MeasCov& position_cov,
                         double velocity_var, bool wrap_angles = false);

  // Advances by dt >= 0 seconds (dt <= 0 leaves the filter unchanged).
  void Predict(double dt, double accel_psd);
  // z - H x (wrapped for angles).
  Vec Innovation(const Vec& z) const;
  MeasCov InnovationCovariance(const MeasCov& measurement_cov) const;
  // y^T S^-1 y: the squared Mahalanobis distance used for gating.
  double MahalanobisSquared(const Vec& z, const MeasCov& measurement_cov) const;
  // Joseph-form update (keeps P symmetric positive definite).
  void Update(const Vec& z, const MeasCov& measurement_cov);

  Vec position() const { return x_.template head<N>(); }
  Vec velocity() const { return x_.template tail<N>(); }
  // Position extrapolated by dt without changing the filter.
  Vec PredictedPosition(double dt) const;
  const State& state() const { return x_; }
  const Cov& covariance() const { return p_; }

  static Cov TransitionMatrix(double dt);
  static Cov ProcessNoise(double dt, double accel_psd);

 private:
  State x_ = State::Zero();
  Cov p_ = Cov::Identity();
  bool wrap_ = false;
};

extern template class ConstantVelocityKalman<1>;
extern template class ConstantVelocityKalman<3>;

}  // namespace vantage::runtime
