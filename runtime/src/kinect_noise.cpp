// Kinect v1-like depth noise (see KinectNoiseOptions in depth_camera_sim.hpp).

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "vantage/runtime/depth_camera_sim.hpp"

namespace vantage::runtime {
namespace {

// Random stream of one image row (counter-based SplitMix64): rows are the unit
// of parallel work, so the noise does not depend on the thread schedule.
class RowStream {
 public:
  explicit RowStream(uint64_t seed) : counter_(seed) {}
  double Uniform() { return detail::UnitFromHash(detail::SplitMix64(counter_++)); }
  // Marsaglia's polar method: one log and one sqrt per two normals.
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double x, y, s;
    do {
      x = 2.0 * Uniform() - 1.0;
      y = 2.0 * Uniform() - 1.0;
      s = x * x + y * y;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = y * m;
    has_spare_ = true;
    return x * m;
  }

 private:
  uint64_t counter_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace

std::string KinectNoiseOptions::validate() const {
  std::ostringstream os;
  if (!(focal_px > 0.0))
    os << "focal_px must be > 0 (got " << focal_px << ")";
  else if (!(baseline_m > 0.0))
    os << "baseline_m must be > 0 (got " << baseline_m << ")";
  else if (!(disparity_step_px >= 0.0))
    os << "disparity_step_px must be >= 0 (got " << disparity_step_px << ")";
  else if (!(disparity_sigma_px >= 0.0))
    os << "disparity_sigma_px must be >= 0 (got " << disparity_sigma_px << ")";
  else if (!(sigma0_m >= 0.0))
    os << "sigma0_m must be >= 0 (got " << sigma0_m << ")";
  else if (!(max_incidence_rad > 0.0 && max_incidence_rad <= 0.5 * std::numbers::pi))
    os << "max_incidence_rad must be in (0, pi/2] (got " << max_incidence_rad << ")";
  else if (!(edge_jump_m > 0.0 && edge_jump_relative >= 0.0))
    os << "edge_jump_m must be > 0 and edge_jump_relative >= 0";
  else if (edge_radius_px < 0 || edge_radius_px > 5)
    os << "edge_radius_px must be in [0, 5] (got " << edge_radius_px << ")";
  else if (!(near_edge_drop_probability >= 0.0 && near_edge_drop_probability <= 1.0))
    os << "near_edge_drop_probability must be in [0, 1]";
  else if (!(random_drop_probability >= 0.0 && random_drop_probability <= 1.0))
    os << "random_drop_probability must be in [0, 1]";
  return os.str();
}

double KinectNoiseOptions::AxialSigma(double z) const {
  return sigma0_m + disparity_sigma_px / (focal_px * baseline_m) * z * z;
}

double KinectNoiseOptions::QuantisationStep(double z) const {
  return disparity_step_px / (focal_px * baseline_m) * z * z;
}

DepthImage ApplyKinectNoise(const RenderedView& ideal, const KinectNoiseOptions& noise,
                            double min_depth_m, double max_depth_m, uint64_t frame_key) {
  const int w = ideal.depth.width, h = ideal.depth.height;
  DepthImage out(w, h, 0.0f);
  const std::vector<float>& z = ideal.depth.depth;
  const auto in_range = [&](double d) { return d >= min_depth_m && d <= max_depth_m; };
  if (!noise.enabled) {
    for (size_t i = 0; i < z.size(); ++i)
      if (z[i] > 0.0f && in_range(z[i])) out.depth[i] = z[i];
    return out;
  }
  const uint64_t key = detail::MixKey(noise.seed, frame_key);
  const double fb = noise.focal_px * noise.baseline_m;
  const float min_cos = static_cast<float>(std::cos(noise.max_incidence_rad));
  const int r = noise.edge_radius_px;
  const bool have_cos = ideal.cos_incidence.size() == z.size();

  const double sigma_per_z2 = noise.disparity_sigma_px / fb;
  const double step = noise.disparity_step_px;

  tbb::parallel_for(
      tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
        for (int v = rows.begin(); v != rows.end(); ++v) {
          RowStream random(detail::MixKey(key, static_cast<uint64_t>(v)));
          for (int u = 0; u < w; ++u) {
            const size_t i = static_cast<size_t>(v) * w + u;
            const double zi = z[i];
            if (zi <= 0.0) continue;                                     // no surface
            if (have_cos && ideal.cos_incidence[i] < min_cos) continue;  // grazing
            if (noise.random_drop_probability > 0.0 &&
                random.Uniform() < noise.random_drop_probability)
              continue;
            // Depth edges in the ideal image: a neighbour nearer by more than the jump
            // shadows this pixel; a farther one (or none) puts it on an object's rim.
            const double jump = noise.edge_jump_m + noise.edge_jump_relative * zi;
            bool far_side = false, near_side = false;
            for (int dv = -r; dv <= r && !far_side; ++dv) {
              const int vv = v + dv;
              if (vv < 0 || vv >= h) continue;
              const float* row = z.data() + static_cast<size_t>(vv) * w;
              for (int du = -r; du <= r; ++du) {
                const int uu = u + du;
                if ((du == 0 && dv == 0) || uu < 0 || uu >= w) continue;
                const double zj = row[uu];
                if (zj > 0.0 && zi - zj > jump) {
                  far_side = true;
                  break;
                }
                if (zj <= 0.0 || zj - zi > jump) near_side = true;
              }
            }
            if (far_side) continue;
            if (near_side && random.Uniform() < noise.near_edge_drop_probability)
              continue;
            // Axial Gaussian noise, then rounding of the disparity d = f b / z.
            double zn =
                zi + (noise.sigma0_m + sigma_per_z2 * zi * zi) * random.Gaussian();
            if (zn <= 0.0) continue;
            if (step > 0.0) {
              const double dq = std::round(fb / zn / step) * step;
              if (dq <= 0.0) continue;
              zn = fb / dq;
            }
            if (in_range(zn)) out.depth[i] = static_cast<float>(zn);
          }
        }
      });
  return out;
}

}  // namespace vantage::runtime
