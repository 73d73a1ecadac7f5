#pragma once
// `--fusion kalman` (default): one constant-velocity Kalman filter per track
// (position; plus facing yaw for persons), updated asynchronously camera frame
// by camera frame in timestamp order. Per frame and object kind, detections are
// associated to tracks by gated global nearest neighbour (Hungarian on the
// squared Mahalanobis distance), confirmed tracks first, then tentative ones.
// Measurement noise grows with the camera-to-object depth d:
//   sigma(d) = position_sigma_m + position_sigma_per_m2 * d^2   (isotropic).
// Track states: tentative -> confirmed (after `confirm_hits` updates and enough
// distinct cameras within `camera_window_s`; at most `num_quadrotors` confirmed
// quadrotors) -> deleted (no update for the state's timeout).

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "vantage/runtime/fuser.hpp"
#include "vantage/runtime/kalman_filter.hpp"

namespace vantage::runtime {

struct KalmanFuserOptions {
  double position_sigma_m = 0.03;        // m, noise floor of a detection
  double position_sigma_per_m2 = 0.005;  // m per m^2 of depth (Kinect: ~d^2)
  double yaw_sigma_rad = 0.2;            // person facing (paper: ~0.2 rad accuracy)
  double person_accel_psd = 2.0;         // m^2/s^3, white-noise acceleration
  double quadrotor_accel_psd = 4.0;      // m^2/s^3
  double yaw_accel_psd = 4.0;            // rad^2/s^3
  double initial_velocity_sigma_mps = 1.0;
  double initial_yaw_rate_sigma = 1.0;  // rad/s
  double gate_chi2 = 11.345;            // chi^2, 3 dof, 99 %
  double gate_min_m = 0.2;  // always associable within this (calibration offsets)
  double gate_max_m = 1.0;  // never associated beyond this
  int confirm_hits = 3;     // updates before a track can be confirmed
  int person_min_cameras = 1;
  int quadrotor_min_cameras = 2;  // paper: a quadrotor needs >= 2 cameras
  double camera_window_s = 0.5;   // distinct cameras are counted over this window
  int num_quadrotors = 1;         // cap on confirmed quadrotors; 0 = no cap
  double tentative_timeout_s = 0.3;
  double confirmed_timeout_s = 1.0;
  std::string validate() const;
};

class KalmanFuser final : public Fuser {
 public:
  // Precondition: options.validate() is empty.
  explicit KalmanFuser(const KalmanFuserOptions& options = {});
  std::vector<Track> Update(std::span<const Detection> detections, double now_s) override;
  void Reset() override;

  // Standard deviation of a detection at `depth_m` (m).
  double PositionSigma(double depth_m) const;

 private:
  struct Internal {
    Track track;
    ConstantVelocityKalman<3> position;
    std::optional<ConstantVelocityKalman<1>> yaw;
    double filter_time_s = 0.0;
    int hits = 0;
    std::vector<std::pair<int, double>> camera_last_seen;  // (camera, time)
  };

  void ProcessFrame(const std::vector<const Detection*>& frame, ObjectKind kind,
                    double t);
  void Associate(std::vector<Internal*>& tracks, std::vector<const Detection*>& dets);
  void Apply(Internal& track, const Detection& d, double t);
  void Spawn(const Detection& d, double t);
  int CamerasInWindow(const Internal& track, double now_s) const;

  KalmanFuserOptions options_;
  std::vector<Internal> tracks_;
  int next_id_ = 1;
};

}  // namespace vantage::runtime
