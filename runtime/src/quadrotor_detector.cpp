// Minimum-depth background, foreground blobs and the quadrotor detector
// (paper 001: background subtraction, blobs of (10 +- 3) cm).

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "vantage/runtime/detectors.hpp"

namespace vantage::runtime {

void MinDepthBackground::Add(const DepthImage& image) {
  if (frames_ == 0 || image.width != width_ || image.height != height_) {
    width_ = image.width;
    height_ = image.height;
    frames_ = 0;
    depth_.assign(image.depth.size(), std::numeric_limits<float>::infinity());
  }
  for (size_t i = 0; i < depth_.size(); ++i) {
    const float z = image.depth[i];
    if (z > 0.0f && z < depth_[i]) depth_[i] = z;
  }
  ++frames_;
}

std::string ForegroundOptions::validate() const {
  if (!(threshold_m > 0.0 && threshold_per_m2 >= 0.0))
    return "foreground threshold_m must be > 0 and threshold_per_m2 >= 0";
  if (!(max_step_m > 0.0 && max_step_relative >= 0.0))
    return "foreground max_step_m must be > 0 and max_step_relative >= 0";
  if (gap_px < 0 || gap_px > 3) return "foreground gap_px must be in [0, 3]";
  return {};
}

std::vector<Blob> ForegroundBlobs(const DepthImage& image,
                                  const MinDepthBackground& background,
                                  const geometry::PinholeIntrinsics& k,
                                  const ForegroundOptions& o, int min_pixels) {
  const int w = image.width, h = image.height;
  std::vector<Blob> blobs;
  if (background.frames() == 0 || background.width() != w || background.height() != h)
    return blobs;
  const size_t n = image.depth.size();
  // 0 = background/missing, 1 = foreground not yet visited, 2 = visited.
  std::vector<uint8_t> state(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const double z = image.depth[i];
    if (z <= 0.0) continue;
    const double bg = background.at(i);
    if (std::isinf(bg) || z < bg - (o.threshold_m + o.threshold_per_m2 * z * z))
      state[i] = 1;
  }
  // Neighbour offsets: 4- or 8-connected, widened by gap_px so that isolated
  // missing pixels (edge dropout, grazing) do not split a blob.
  std::vector<std::pair<int, int>> offsets;
  const int reach = 1 + o.gap_px;
  for (int dv = -reach; dv <= reach; ++dv) {
    for (int du = -reach; du <= reach; ++du) {
      if (du == 0 && dv == 0) continue;
      if (reach == 1 && !o.eight_connected && du != 0 && dv != 0) continue;
      offsets.emplace_back(du, dv);
    }
  }
  std::vector<int> stack;
  std::vector<float> depths;
  for (size_t seed = 0; seed < n; ++seed) {
    if (state[seed] != 1) continue;
    Blob blob;
    blob.u_min = blob.v_min = std::numeric_limits<int>::max();
    blob.u_max = blob.v_max = -1;
    stack.assign(1, static_cast<int>(seed));
    state[seed] = 2;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      blob.pixels.push_back(p);
      const int u = p % w, v = p / w;
      const double zp = image.depth[p];
      const double max_step = o.max_step_m + o.max_step_relative * zp;
      for (const auto& [du, dv] : offsets) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const int q = vv * w + uu;
        if (state[q] != 1 || std::abs(image.depth[q] - zp) >= max_step) continue;
        state[q] = 2;
        stack.push_back(q);
      }
    }
    if (static_cast<int>(blob.pixels.size()) < min_pixels) continue;
    double su = 0.0, sv = 0.0;
    depths.clear();
    for (int p : blob.pixels) {
      const int u = p % w, v = p / w;
      blob.u_min = std::min(blob.u_min, u);
      blob.u_max = std::max(blob.u_max, u);
      blob.v_min = std::min(blob.v_min, v);
      blob.v_max = std::max(blob.v_max, v);
      su += u;
      sv += v;
      depths.push_back(image.depth[p]);
    }
    const double count = static_cast<double>(blob.pixels.size());
    blob.centroid_uv = {su / count, sv / count};
    auto mid = depths.begin() + static_cast<long>(depths.size() / 2);
    std::nth_element(depths.begin(), mid, depths.end());
    blob.median_depth_m = *mid;
    blob.width_m = (blob.u_max - blob.u_min + 1) * blob.median_depth_m / k.fx;
    blob.height_m = (blob.v_max - blob.v_min + 1) * blob.median_depth_m / k.fy;
    blob.touches_border =
        blob.u_min == 0 || blob.v_min == 0 || blob.u_max == w - 1 || blob.v_max == h - 1;
    blobs.push_back(std::move(blob));
  }
  std::sort(blobs.begin(), blobs.end(), [](const Blob& a, const Blob& b) {
    return a.pixels.size() > b.pixels.size();
  });
  return blobs;
}

Eigen::Vector3d PixelToWorld(const DepthFrame& frame, double u, double v, double z) {
  const Eigen::Vector3d p_optical =
      geometry::BackProject(frame.intrinsics, Eigen::Vector2d(u, v), z);
  return frame.world_T_camera * (geometry::CameraRotationFromOptical() * p_optical);
}

std::string QuadrotorDetectorOptions::validate() const {
  std::ostringstream os;
  if (warmup_frames < 1)
    os << "warmup_frames must be >= 1 (got " << warmup_frames << ")";
  else if (!(size_m > 0.0 && size_tolerance_m >= 0.0 && size_tolerance_m < size_m))
    os << "size_m must be > 0 and 0 <= size_tolerance_m < size_m";
  else if (!(min_extent_m >= 0.0))
    os << "min_extent_m must be >= 0";
  else if (min_pixels < 1)
    os << "min_pixels must be >= 1 (got " << min_pixels << ")";
  else if (!(surface_to_centre >= 0.0 && surface_to_centre <= 1.0))
    os << "surface_to_centre must be in [0, 1] (got " << surface_to_centre << ")";
  else
    os << foreground.validate();
  return os.str();
}

QuadrotorDetector::QuadrotorDetector(QuadrotorDetectorOptions options)
    : options_(std::move(options)) {
  if (const std::string problem = options_.validate(); !problem.empty())
    throw std::invalid_argument("QuadrotorDetectorOptions: " + problem);
}

std::vector<Detection> QuadrotorDetector::Detect(const DepthFrame& frame) {
  candidates_.clear();
  std::vector<Detection> detections;
  if (!warmed_up()) {
    background_.Add(frame.image);
    return detections;
  }
  std::vector<Blob> blobs = ForegroundBlobs(frame.image, background_, frame.intrinsics,
                                            options_.foreground, options_.min_pixels);
  const Eigen::Vector3d camera_world = frame.world_T_camera.translation();
  for (Blob& blob : blobs) {
    QuadrotorCandidate c;
    const Eigen::Vector3d surface = PixelToWorld(
        frame, blob.centroid_uv.x(), blob.centroid_uv.y(), blob.median_depth_m);
    const Eigen::Vector3d ray = (surface - camera_world).normalized();
    const double cos_elevation = std::sqrt(std::max(0.0, 1.0 - ray.z() * ray.z()));
    c.position_world =
        surface + options_.surface_to_centre * 0.5 * blob.size_m() * cos_elevation * ray;
    c.accepted = std::abs(blob.size_m() - options_.size_m) <= options_.size_tolerance_m &&
                 std::min(blob.width_m, blob.height_m) >= options_.min_extent_m &&
                 !(options_.reject_border_blobs && blob.touches_border);
    if (c.accepted) {
      Detection d;
      d.camera_id = frame.camera_id;
      d.timestamp_s = frame.timestamp_s;
      d.kind = ObjectKind::kQuadrotor;
      d.position_world = c.position_world;
      d.depth_m = (c.position_world - camera_world).norm();
      detections.push_back(d);
    }
    c.blob = std::move(blob);
    candidates_.push_back(std::move(c));
  }
  return detections;
}

}  // namespace vantage::runtime
