// Person detector: head position and facing direction from one depth frame.
//
// Largest person-sized foreground blob -> world points -> body axis (median xy
// of the upper body) -> head = sphere fitted to the top head_band_m of the
// column around the axis -> facing = perpendicular of the shoulder line (major
// axis of the shoulder band's second moments in xy), sign from a prior or
// towards the camera.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "vantage/runtime/detectors.hpp"

namespace vantage::runtime {
namespace {

struct Point {
  Eigen::Vector3d p;
  int u, v;
};

double Median(std::vector<double> values) {
  auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The height below which all but the top max(3, 0.2 %) points lie: the top of
// the head without isolated noisy pixels.
double RobustTop(const std::vector<const Point*>& pts) {
  std::vector<double> z;
  z.reserve(pts.size());
  for (const Point* q : pts) z.push_back(q->p.z());
  const size_t k = std::min(z.size() - 1, std::max<size_t>(2, z.size() / 500));
  std::nth_element(z.begin(), z.begin() + static_cast<long>(k), z.end(),
                   std::greater<double>());
  return z[k];
}

double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// Centre of a sphere of known radius through the visible head-cap points
// (Gauss-Newton on sum (|p - c| - r)^2, one pass of outlier trimming). Starts
// behind the cap's centroid, away from the camera.
Eigen::Vector3d FitHeadSphere(std::vector<Eigen::Vector3d> cap,
                              const Eigen::Vector3d& camera_world, double radius) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : cap) centroid += p;
  centroid /= static_cast<double>(cap.size());
  Eigen::Vector3d c = centroid + 0.6 * radius * (centroid - camera_world).normalized();
  for (int pass = 0; pass < 2; ++pass) {
    for (int it = 0; it < 15; ++it) {
      Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
      Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
      for (const auto& p : cap) {
        const Eigen::Vector3d d = p - c;
        const double n = d.norm();
        if (n < 1e-9) continue;
        const Eigen::Vector3d j = -d / n;  // d residual / d c
        jtj += j * j.transpose();
        jtr += j * (n - radius);
      }
      const Eigen::Vector3d step = jtj.ldlt().solve(-jtr);
      if (!step.allFinite()) break;
      c += step;
      if (step.norm() < 1e-5) break;
    }
    if (pass == 1) break;
    // Drop points whose residual exceeds 3 x the median absolute residual.
    std::vector<double> res;
    for (const auto& p : cap) res.push_back(std::abs((p - c).norm() - radius));
    const double limit = 3.0 * std::max(Median(res), 1e-3);
    std::vector<Eigen::Vector3d> kept;
    for (size_t i = 0; i < cap.size(); ++i)
      if (res[i] <= limit) kept.push_back(cap[i]);
    if (kept.size() < 10) break;
    cap.swap(kept);
  }
  return c;
}

// Second moments of the shoulder-band points about their mean.
Eigen::Matrix2d PcaMoments(const std::vector<Eigen::Vector2d>& band) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : band) mean += q;
  mean /= static_cast<double>(band.size());
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  for (const auto& q : band) m += (q - mean) * (q - mean).transpose();
  return m;
}

// Second moments of the whole cross-section outline, completed by symmetry.
// The camera sees the front half of the band's outline; a centrally symmetric
// body (torso, two arms) has as its back half the point reflection of the
// front half through the body axis, so the full outline's moments about the
// axis are twice the visible half's: a hidden far arm is the reflection of the
// near one. The axis is the head centre (the head sits above the shoulders'
// centre; the silhouette extremes, the other candidate, are grazing and biased
// towards the camera). The visible half is reduced to a depth profile over
// bearing bins (median range per bin: robust to noise), weighted by arc length
// (1 / cos incidence) so that the camera's dense sampling of surfaces facing it
// does not dominate. Remaining bias: the torso behind the near arm is never
// seen (~15 deg at 60 deg off-frontal on PersonScript's body).
std::optional<Eigen::Matrix2d> ProfileMoments(const std::vector<Eigen::Vector2d>& band,
                                              const Eigen::Vector2d& camera_xy,
                                              const Eigen::Vector2d& axis,
                                              const Eigen::Vector2d& head_xy,
                                              const PersonDetectorOptions& o) {
  const double range = (axis - camera_xy).norm();
  const Eigen::Vector2d view = (axis - camera_xy) / range;
  const Eigen::Vector2d lateral(-view.y(), view.x());
  const double bin = o.profile_bin_m / range;    // rad
  std::vector<std::pair<double, double>> polar;  // bearing, range
  polar.reserve(band.size());
  double b_min = 1e9, b_max = -1e9;
  for (const auto& q : band) {
    const Eigen::Vector2d d = q - camera_xy;
    const double b = std::atan2(d.dot(lateral), d.dot(view));
    polar.emplace_back(b, d.norm());
    b_min = std::min(b_min, b);
    b_max = std::max(b_max, b);
  }
  const int num_bins = static_cast<int>((b_max - b_min) / bin) + 1;
  if (num_bins < 5 || num_bins > 1000) return std::nullopt;
  std::vector<std::vector<double>> bins(num_bins);
  for (const auto& [b, r] : polar)
    bins[std::min(num_bins - 1, static_cast<int>((b - b_min) / bin))].push_back(r);
  // Profile: one point per populated bin, ranges median-filtered over 3 bins.
  std::vector<double> rho(num_bins, -1.0);
  for (int j = 0; j < num_bins; ++j)
    if (static_cast<int>(bins[j].size()) >= 3) rho[j] = Median(bins[j]);
  std::vector<Eigen::Vector2d> pts;
  std::vector<int> index;
  for (int j = 0; j < num_bins; ++j) {
    if (rho[j] < 0.0) continue;
    std::vector<double> window{rho[j]};
    for (int k : {j - 1, j + 1})
      if (k >= 0 && k < num_bins && rho[k] >= 0.0 &&
          std::abs(rho[k] - rho[j]) < o.profile_jump_m)
        window.push_back(rho[k]);
    const double r = window.size() == 3 ? Median(window) : rho[j];
    const double b = b_min + (j + 0.5) * bin;
    pts.push_back(camera_xy + r * (std::cos(b) * view + std::sin(b) * lateral));
    index.push_back(j);
  }
  const size_t n = pts.size();
  if (n < 5) return std::nullopt;
  const Eigen::Vector2d& centre = head_xy;
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    // Tangent from the neighbouring profile points that continue the surface.
    const bool has_prev = i > 0 && index[i - 1] == index[i] - 1 &&
                          (pts[i] - pts[i - 1]).norm() < o.profile_jump_m;
    const bool has_next = i + 1 < n && index[i + 1] == index[i] + 1 &&
                          (pts[i + 1] - pts[i]).norm() < o.profile_jump_m;
    double weight = 1.0;
    if (has_prev || has_next) {
      const Eigen::Vector2d t =
          (has_next ? pts[i + 1] : pts[i]) - (has_prev ? pts[i - 1] : pts[i]);
      const Eigen::Vector2d ray = (pts[i] - camera_xy).normalized();
      const double cos_incidence = std::abs(t.x() * ray.y() - t.y() * ray.x()) / t.norm();
      weight = 1.0 / std::max(cos_incidence, o.profile_min_cos);
    }
    m += weight * (pts[i] - centre) * (pts[i] - centre).transpose();
  }
  return m;
}

}  // namespace

std::string PersonDetectorOptions::validate() const {
  std::ostringstream os;
  if (warmup_frames < 1)
    os << "warmup_frames must be >= 1 (got " << warmup_frames << ")";
  else if (min_pixels < 1)
    os << "min_pixels must be >= 1";
  else if (!(min_size_m > 0.0))
    os << "min_size_m must be > 0";
  else if (!(max_head_top_z > min_head_top_z))
    os << "max_head_top_z must be > min_head_top_z";
  else if (!(head_band_m > 0.0))
    os << "head_band_m must be > 0";
  else if (!(column_radius_m > 0.0 && shoulder_radius_m > 0.0))
    os << "column_radius_m and shoulder_radius_m must be > 0";
  else if (!(shoulder_band_bottom_m > shoulder_band_top_m && shoulder_band_top_m >= 0.0))
    os << "shoulder band must satisfy 0 <= top < bottom";
  else if (min_head_points < 1 || min_shoulder_points < 3)
    os << "min_head_points must be >= 1 and min_shoulder_points >= 3";
  else if (!(head_radius_m > 0.0))
    os << "head_radius_m must be > 0";
  else if (!(profile_bin_m > 0.0 && profile_jump_m > 0.0 && profile_min_cos > 0.0 &&
             profile_min_cos <= 1.0))
    os << "profile_bin_m, profile_jump_m must be > 0 and profile_min_cos in (0, 1]";
  else if (!(min_linearity >= 0.0 && min_linearity < 1.0))
    os << "min_linearity must be in [0, 1)";
  else if (!(prior_timeout_s >= 0.0))
    os << "prior_timeout_s must be >= 0";
  else if (max_points < 100)
    os << "max_points must be >= 100";
  else
    os << foreground.validate();
  return os.str();
}

PersonDetector::PersonDetector(PersonDetectorOptions options)
    : options_(std::move(options)) {
  if (const std::string problem = options_.validate(); !problem.empty())
    throw std::invalid_argument("PersonDetectorOptions: " + problem);
}

void PersonDetector::SetYawHint(double yaw, double time_s) {
  prior_yaw_ = yaw;
  prior_time_s_ = time_s;
}

std::vector<Detection> PersonDetector::Detect(const DepthFrame& frame) {
  std::vector<Detection> detections;
  last_.reset();
  if (!warmed_up()) {
    background_.Add(frame.image);
    return detections;
  }
  std::optional<double> prior;
  if (prior_yaw_ &&
      std::abs(frame.timestamp_s - prior_time_s_) <= options_.prior_timeout_s)
    prior = prior_yaw_;
  last_ = Observe(frame, background_, options_, prior);
  if (!last_) return detections;
  if (last_->yaw) {
    prior_yaw_ = last_->yaw;
    prior_time_s_ = frame.timestamp_s;
  }
  Detection d;
  d.camera_id = frame.camera_id;
  d.timestamp_s = frame.timestamp_s;
  d.kind = ObjectKind::kPerson;
  d.position_world = last_->head_world;
  d.yaw = last_->yaw;
  d.depth_m = last_->depth_m;
  detections.push_back(d);
  return detections;
}

std::optional<PersonObservation> PersonDetector::Observe(
    const DepthFrame& frame, const MinDepthBackground& background,
    const PersonDetectorOptions& o, std::optional<double> yaw_prior) {
  const DepthImage& image = frame.image;
  const int w = image.width, h = image.height;
  const std::vector<Blob> blobs =
      ForegroundBlobs(image, background, frame.intrinsics, o.foreground, o.min_pixels);
  const Eigen::Vector3d camera_world = frame.world_T_camera.translation();
  const Eigen::Vector2d camera_xy = camera_world.head<2>();

  for (const Blob& blob : blobs) {
    if (blob.size_m() < o.min_size_m) continue;
    const size_t stride =
        std::max<size_t>(1, (blob.pixels.size() + o.max_points - 1) / o.max_points);
    std::vector<Point> points;
    points.reserve(blob.pixels.size() / stride + 1);
    for (size_t j = 0; j < blob.pixels.size(); j += stride) {
      const int p = blob.pixels[j];
      const int u = p % w, v = p / w;
      points.push_back({PixelToWorld(frame, u, v, image.depth[p]), u, v});
    }
    std::vector<const Point*> all;
    for (const Point& q : points) all.push_back(&q);
    const double top = RobustTop(all);
    if (top < o.min_head_top_z || top > o.max_head_top_z) continue;

    // Body axis: median xy of the upper body; raised arms and a stretched
    // hand are too few points to move it.
    std::vector<double> xs, ys;
    for (const Point& q : points) {
      if (q.p.z() > top - 0.9 && q.p.z() < top - 0.2) {
        xs.push_back(q.p.x());
        ys.push_back(q.p.y());
      }
    }
    if (xs.size() < 10) continue;
    const Eigen::Vector2d axis(Median(xs), Median(ys));

    // Limbs cut off from the body in the image (a gap of grazing or edge pixels
    // between arm and torso) are blobs of their own: take those near the axis.
    for (const Blob& other : blobs) {
      if (&other == &blob || other.pixels.size() < 10) continue;
      const Eigen::Vector3d c = PixelToWorld(frame, other.centroid_uv.x(),
                                             other.centroid_uv.y(), other.median_depth_m);
      if ((c.head<2>() - axis).norm() > o.shoulder_radius_m + 0.1) continue;
      for (size_t j = 0; j < other.pixels.size(); j += stride) {
        const int p = other.pixels[j];
        const int u = p % w, v = p / w;
        points.push_back({PixelToWorld(frame, u, v, image.depth[p]), u, v});
      }
    }

    std::vector<const Point*> column;
    for (const Point& q : points)
      if ((q.p.head<2>() - axis).norm() <= o.column_radius_m) column.push_back(&q);
    if (static_cast<int>(column.size()) < o.min_head_points) continue;
    const double top_c = RobustTop(column);
    std::vector<Eigen::Vector3d> cap;
    bool head_cut = false;
    for (const Point* q : column) {
      if (q->p.z() < top_c - o.head_band_m) continue;
      cap.push_back(q->p);
      head_cut |= q->u == 0 || q->v == 0 || q->u == w - 1 || q->v == h - 1;
    }
    if (static_cast<int>(cap.size()) < o.min_head_points) continue;
    // A head cut by the image border gives a wrong centre: no detection.
    if (head_cut) return std::nullopt;

    PersonObservation obs;
    obs.head_world = FitHeadSphere(cap, camera_world, o.head_radius_m);
    obs.depth_m = (obs.head_world - camera_world).norm();
    obs.num_points = static_cast<int>(points.size());

    // Shoulder band, xy.
    std::vector<Eigen::Vector2d> band;
    bool band_cut = false;
    for (const Point& q : points) {
      const double dz = top_c - q.p.z();
      if (dz < o.shoulder_band_top_m || dz > o.shoulder_band_bottom_m) continue;
      if ((q.p.head<2>() - axis).norm() > o.shoulder_radius_m) continue;
      band.push_back(q.p.head<2>());
      band_cut |= q.u == 0 || q.u == w - 1;
    }
    if (static_cast<int>(band.size()) < o.min_shoulder_points || band_cut) return obs;

    Eigen::Vector2d to_camera = camera_xy - axis;
    const double range_xy = to_camera.norm();
    if (range_xy < 1e-6) return obs;  // camera straight above: no viewing side
    to_camera /= range_xy;

    const std::optional<Eigen::Matrix2d> second =
        o.facing_method == FacingMethod::kPca
            ? std::optional<Eigen::Matrix2d>(PcaMoments(band))
            : ProfileMoments(band, camera_xy, axis, obs.head_world.head<2>(), o);
    if (!second) return obs;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(*second);
    const double l_minor = eig.eigenvalues()(0), l_major = eig.eigenvalues()(1);
    obs.linearity = l_major > 0.0 ? 1.0 - l_minor / l_major : 0.0;
    if (obs.linearity < o.min_linearity) return obs;
    const Eigen::Vector2d shoulder = eig.eigenvectors().col(1);
    Eigen::Vector2d facing(-shoulder.y(), shoulder.x());
    if (yaw_prior) {
      const Eigen::Vector2d prior_dir(std::cos(*yaw_prior), std::sin(*yaw_prior));
      if (facing.dot(prior_dir) < 0.0) facing = -facing;
      obs.sign = FacingSign::kPrior;
    } else {
      if (facing.dot(to_camera) < 0.0) facing = -facing;
      obs.sign = FacingSign::kTowardsCamera;
    }
    obs.frontality = std::abs(facing.dot(to_camera));
    obs.yaw = WrapAngle(std::atan2(facing.y(), facing.x()));
    return obs;
  }
  return std::nullopt;
}

}  // namespace vantage::runtime
