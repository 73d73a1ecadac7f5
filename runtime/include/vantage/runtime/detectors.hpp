#pragma once
// Per-camera detectors on depth frames (paper 001, "Software implementation"):
// background = per-pixel minimum depth over a warm-up period; foreground =
// pixels nearer than the background; blobs of (10 +- 3) cm are quadrotors; the
// person's head and facing direction come from the largest person-sized blob.
// The warm-up must see the room without the person (as in the paper); a
// quadrotor resting in the background is fine (its spot reads farther later).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "vantage/geometry/pinhole.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/runtime/sensor.hpp"

namespace vantage::runtime {

// Per-pixel minimum of the valid depths seen so far; +inf where a pixel never
// had a measurement (anything measured there later is foreground).
class MinDepthBackground {
 public:
  // Resets to the image size on the first frame or when the size changes.
  void Add(const DepthImage& image);
  void Reset() {
    frames_ = 0;
    depth_.clear();
  }
  int frames() const { return frames_; }
  int width() const { return width_; }
  int height() const { return height_; }
  float at(size_t i) const { return depth_[i]; }
  const std::vector<float>& depth() const { return depth_; }

 private:
  int width_ = 0, height_ = 0, frames_ = 0;
  std::vector<float> depth_;
};

struct ForegroundOptions {
  // A pixel is foreground when it is nearer than the background by more than
  // threshold_m + threshold_per_m2 * z^2 (the noise grows with z^2; the minimum
  // over the warm-up already sits ~2 sigma below the mean).
  double threshold_m = 0.05;
  double threshold_per_m2 = 0.01;
  // 8-connected neighbours join one blob when their depths differ by less than
  // max_step_m + max_step_relative * z (a quadrotor in front of the person stays
  // a separate blob).
  double max_step_m = 0.10;
  double max_step_relative = 0.03;
  bool eight_connected = true;
  // Pixels up to gap_px apart still join (bridges single missing pixels at
  // rims; with gap_px > 0 the neighbourhood is the full (3 + 2 gap)^2 square).
  int gap_px = 1;
  std::string validate() const;
};

// A connected foreground region of one image.
struct Blob {
  std::vector<int> pixels;  // indices v * width + u
  int u_min = 0, u_max = 0, v_min = 0, v_max = 0;
  Eigen::Vector2d centroid_uv = Eigen::Vector2d::Zero();  // mean pixel, px
  double median_depth_m = 0.0;
  double width_m = 0.0;   // (u_max - u_min + 1) * median depth / fx
  double height_m = 0.0;  // (v_max - v_min + 1) * median depth / fy
  bool touches_border = false;
  double size_m() const { return width_m > height_m ? width_m : height_m; }
};

// Foreground blobs of `image` against `background` (same size), largest first;
// blobs of fewer than min_pixels are dropped.
std::vector<Blob> ForegroundBlobs(const DepthImage& image,
                                  const MinDepthBackground& background,
                                  const geometry::PinholeIntrinsics& k,
                                  const ForegroundOptions& options, int min_pixels);

// World point of pixel (u, v) at optical depth z (m) of a frame's camera.
Eigen::Vector3d PixelToWorld(const DepthFrame& frame, double u, double v, double z);

// ---- quadrotor -------------------------------------------------------------------

struct QuadrotorDetectorOptions {
  int warmup_frames = 30;  // background frames (1 s at 30 Hz), no detections meanwhile
  ForegroundOptions foreground;
  // Size = the larger of the blob's metric width and height.
  double size_m = 0.10;  // paper: (10 +- 3) cm
  double size_tolerance_m = 0.03;
  // The smaller extent must reach this too: the quadrotor seen level is still
  // ~2.6 cm tall (sheet, PCB, motors), while the 1 px slivers at the person's
  // outline (between arm and torso) are thinner.
  double min_extent_m = 0.015;
  int min_pixels = 4;
  // A blob cut by the image border has an unknown size: ignore it.
  bool reject_border_blobs = true;
  // The blob centre is on the visible surface; the body centre lies behind it.
  // The back-projected point is pushed along the viewing ray by
  // surface_to_centre * size / 2 * cos(elevation of the ray): seen level, the
  // median pixel of the sheet's rim and top lies ~0.35 of the radius in front
  // of its centre (measured on the simulated Crazyflie, 1.3-2.0 cm); seen from
  // above, the top face is centred.
  double surface_to_centre = 0.35;
  std::string validate() const;
};

// Candidates of the last frame (accepted or not), for diagnostics and tests.
struct QuadrotorCandidate {
  Blob blob;
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  bool accepted = false;
};

class QuadrotorDetector : public Detector {
 public:
  // Throws std::invalid_argument when options.validate() fails.
  explicit QuadrotorDetector(QuadrotorDetectorOptions options = {});
  // The first warmup_frames frames build the background and return nothing.
  std::vector<Detection> Detect(const DepthFrame& frame) override;
  bool warmed_up() const { return background_.frames() >= options_.warmup_frames; }
  const MinDepthBackground& background() const { return background_; }
  const std::vector<QuadrotorCandidate>& last_candidates() const { return candidates_; }

 private:
  QuadrotorDetectorOptions options_;
  MinDepthBackground background_;
  std::vector<QuadrotorCandidate> candidates_;
};

// ---- person -------------------------------------------------------------------

// How the shoulder line is found in the shoulder band (xy).
enum class FacingMethod {
  // PCA of the visible points (about their mean). Biased towards a frontal view
  // because only the camera-facing half is seen: badly for round torsos.
  kPca,
  // Visible depth profile completed by central symmetry, arc-length weighted,
  // moments about the fitted head centre (see person_detector.cpp).
  kProfile,
};

// Which of the two perpendiculars to the shoulder line was taken.
enum class FacingSign {
  kTowardsCamera,  // no prior: assume the camera sees the front
  kPrior,          // nearest to the prior (hint or this detector's last yaw)
};

struct PersonDetectorOptions {
  int warmup_frames = 30;
  ForegroundOptions foreground{.max_step_m = 0.15};
  int min_pixels = 150;
  double min_size_m = 0.3;      // blob extent; the quadrotor and noise are smaller
  double min_head_top_z = 0.9;  // m, world: plausible top of a head
  double max_head_top_z = 2.3;
  // The head cap: the top of the body column around the axis. Only the top
  // ~0.12 m is head alone on PersonScript's body (its torso capsule reaches up
  // to the chin), so not the 0.25 m of a real head and neck.
  double head_band_m = 0.12;
  double column_radius_m = 0.2;       // head column around the body axis (xy)
  double shoulder_band_top_m = 0.25;  // shoulder band below the top of the head
  double shoulder_band_bottom_m = 0.45;
  double shoulder_radius_m = 0.45;
  int min_head_points = 30;
  int min_shoulder_points = 40;
  // The head centre is fitted as a sphere of this radius through the cap's
  // visible points (the visible surface alone lies ~2 r / 3 in front of it).
  double head_radius_m = 0.10;
  FacingMethod facing_method = FacingMethod::kProfile;
  double profile_bin_m = 0.02;    // bearing bins of the depth profile, m at the body
  double profile_jump_m = 0.08;   // range step that is an occlusion, not surface
  double profile_min_cos = 0.25;  // caps the arc-length weight at 4
  // Below this shoulder-line linearity (1 - lambda2 / lambda1) no yaw is given.
  double min_linearity = 0.2;
  // This detector's own last yaw serves as the sign prior for this long (s).
  double prior_timeout_s = 1.0;
  int max_points = 20000;  // subsample large blobs
  std::string validate() const;
};

struct PersonObservation {
  Eigen::Vector3d head_world = Eigen::Vector3d::Zero();  // head centre estimate, m
  std::optional<double> yaw;  // facing direction, rad from world x, CCW
  double linearity = 0.0;     // of the shoulder band (0..1); yaw confidence
  FacingSign sign = FacingSign::kTowardsCamera;
  // |cos| of the angle between the facing and the horizontal direction to the
  // camera: near 1 the front (or back) is seen, near 0 the side.
  double frontality = 0.0;
  int num_points = 0;
  double depth_m = 0.0;  // camera to head, m
};

class PersonDetector : public Detector {
 public:
  // Throws std::invalid_argument when options.validate() fails.
  explicit PersonDetector(PersonDetectorOptions options = {});
  // The first warmup_frames frames build the background and return nothing.
  std::vector<Detection> Detect(const DepthFrame& frame) override;
  // The full observation behind the last Detect() (nullopt: no person).
  const std::optional<PersonObservation>& last_observation() const { return last_; }
  // A facing prior (e.g. the fused track's yaw, or the walking direction) used
  // to pick the sign of the next detections within prior_timeout_s of time_s;
  // replaces the detector's own last yaw (later detections update it).
  void SetYawHint(double yaw, double time_s);
  bool warmed_up() const { return background_.frames() >= options_.warmup_frames; }

  // The estimator alone on one frame against a given background (no state).
  static std::optional<PersonObservation> Observe(const DepthFrame& frame,
                                                  const MinDepthBackground& background,
                                                  const PersonDetectorOptions& options,
                                                  std::optional<double> yaw_prior);

 private:
  PersonDetectorOptions options_;
  MinDepthBackground background_;
  std::optional<PersonObservation> last_;
  std::optional<double> prior_yaw_;
  double prior_time_s_ = 0.0;
};

}  // namespace vantage::runtime
