#include "vantage/runtime/stabiliser.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

namespace vantage::runtime {

std::string StabiliserOptions::validate() const {
  std::ostringstream err;
  if (median_window < 1 || median_window % 2 == 0)
    err << "median_window must be odd and >= 1 (got " << median_window << ")";
  return err.str();
}

Stabiliser::Stabiliser(const geometry::PinholeIntrinsics& input,
                       const geometry::PinholeIntrinsics& output,
                       const StabiliserOptions& options)
    : input_(input), output_(output), options_(options) {
  assert(options_.validate().empty());
}

DepthImage Stabiliser::Warp(const DepthImage& image,
                            const geometry::Pose& world_T_current) const {
  assert(image.width == input_.width && image.height == input_.height);
  DepthImage out(output_.width, output_.height, 0.0f);
  // Optical(current) -> optical(static), one affine map for all pixels.
  const Eigen::Matrix3d& body_R_optical = geometry::CameraRotationFromOptical();
  const geometry::Pose static_T_current = world_T_static_.inverse() * world_T_current;
  const Eigen::Matrix3d r =
      body_R_optical.transpose() * static_T_current.linear() * body_R_optical;
  const Eigen::Vector3d t = body_R_optical.transpose() * static_T_current.translation();
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const float z = image.at(u, v);
      if (!(z > 0.0f)) continue;
      const Eigen::Vector3d p_k =
          geometry::BackProject(input_, Eigen::Vector2d(u, v), z);  // eq. 5
      const Eigen::Vector3d p_s = r * p_k + t;                      // eq. 7
      if (!(p_s.z() > 0.0)) continue;  // behind the virtual camera
      const Eigen::Vector2d uv = geometry::Project(output_, p_s);                 // eq. 8
      const double fu = std::floor(uv.x() + 0.5), fv = std::floor(uv.y() + 0.5);  // eq. 9
      if (fu < 0 || fv < 0 || fu >= out.width || fv >= out.height) continue;
      float& dst = out.at(static_cast<int>(fu), static_cast<int>(fv));
      const float zs = static_cast<float>(p_s.z());
      if (dst == 0.0f || zs < dst) dst = zs;  // the farther point is occluded
    }
  return out;
}

DepthImage Stabiliser::Stabilise(const DepthImage& image,
                                 const geometry::Pose& world_T_current) const {
  DepthImage warped = Warp(image, world_T_current);
  if (options_.median_window <= 1) return warped;
  return Median(warped, options_.median_window, options_.median_fills_only_holes);
}

DepthImage Stabiliser::Median(const DepthImage& in, int window, bool fill_only_holes) {
  const int r = window / 2;
  DepthImage out(in.width, in.height, 0.0f);
  std::vector<float> values;
  values.reserve(static_cast<size_t>(window) * window);
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      if (fill_only_holes && in.at(u, v) > 0.0f) {
        out.at(u, v) = in.at(u, v);
        continue;
      }
      values.clear();
      for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du) {
          if (!in.Contains(u + du, v + dv)) continue;
          const float z = in.at(u + du, v + dv);
          if (fill_only_holes && !(z > 0.0f)) continue;
          values.push_back(z);
        }
      if (values.empty()) continue;
      // Lower median: for an even count (clipped borders) take the lower middle.
      const size_t mid = (values.size() - 1) / 2;
      std::nth_element(values.begin(), values.begin() + mid, values.end());
      out.at(u, v) = values[mid];
    }
  return out;
}

}  // namespace vantage::runtime
