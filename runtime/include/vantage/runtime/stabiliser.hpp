#pragma once
// FollowMe depth-image stabilisation (paper 000 eqs. 5-10): every pixel of the
// current image is back-projected (rho), moved into a virtual static camera
// (T_static^k = (T_world^static)^-1 T_world^k), projected (pi) and written at the
// rounded pixel, the z-buffer keeping the nearer point; a 5x5 median then
// closes the holes forward warping leaves.
// Poses are body-frame camera poses (geometry/pose.hpp, x forward); pixels and
// depths use the optical frame (z forward) as in geometry/pinhole.hpp.

#include <string>

#include "vantage/geometry/pinhole.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/runtime/sensor.hpp"

namespace vantage::runtime {

struct StabiliserOptions {
  int median_window = 5;  // odd; 1 disables the median (paper: 5x5)
  // Paper eq. 10 takes the median over the whole window, missing pixels (0)
  // included: isolated holes fill, large empty areas stay empty. true: median of
  // the valid neighbours only, and only at missing pixels.
  bool median_fills_only_holes = false;
  std::string validate() const;
};

class Stabiliser {
 public:
  // `input` describes the current camera, `output` the virtual one (often the
  // same). Precondition: options.validate() is empty.
  Stabiliser(const geometry::PinholeIntrinsics& input,
             const geometry::PinholeIntrinsics& output,
             const StabiliserOptions& options = {});

  // FollowMe: the pose at the start of tracking, kept while tracking succeeds.
  void SetStaticPose(const geometry::Pose& world_T_static) {
    world_T_static_ = world_T_static;
  }
  const geometry::Pose& static_pose() const { return world_T_static_; }

  // Eqs. 5-9 only (z-buffered forward warp). image must match the input size.
  DepthImage Warp(const DepthImage& image, const geometry::Pose& world_T_current) const;
  // Warp followed by the median (eq. 10).
  DepthImage Stabilise(const DepthImage& image,
                       const geometry::Pose& world_T_current) const;

  // window x window median, clipped at the borders. Pure => thread-safe.
  static DepthImage Median(const DepthImage& image, int window, bool fill_only_holes);

 private:
  geometry::PinholeIntrinsics input_;
  geometry::PinholeIntrinsics output_;
  StabiliserOptions options_;
  geometry::Pose world_T_static_ = geometry::Pose::Identity();
};

}  // namespace vantage::runtime
