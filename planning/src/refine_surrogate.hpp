#pragma once
// The smoothed objective the refinement's NLopt phase maximises (refine.hpp):
//   kSumN:      sum_c sum_P S(m_c(P), w) - coverage_weight * sum_P (1 - S(M(P), w_c))
//   kMinMargin: -t log sum_P exp(-M(P) / t)
// with m_c(P) the signed inward distance (m) of P to camera c's reduced-FOV
// planes (occluded: far outside), M(P) its k-th largest over cameras, and S a
// sigmoid of compact support below: S(m, w) = 0 for m <= -cutoff_m, else
// (sigma(m / w) - sigma(-cutoff_m / w)) / (1 - sigma(-cutoff_m / w)), with
// sigma(t) = (1 + t / sqrt(1 + t^2)) / 2. Because a point farther than
// cutoff_m outside a camera's FOV adds exactly nothing, each camera skips the
// point tiles whose bounding box it cannot bring within cutoff_m (a
// conservative bound of m over the box): on a room many times a camera's
// footprint most camera-tile pairs are never touched. kMinMargin has no
// cutoff (every pair is evaluated).
// Points are grouped into tiles (xy squares sized to hold about kBlock
// points, split into blocks of at most kBlock); the sum is taken block by
// block in a fixed order, so the value does not depend on the thread count.
// const => thread-safe (per-thread scratch).

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/coverage/engine.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/planning/refine.hpp"

namespace vantage::planning::detail {

class RefineSurrogate {
 public:
  // Points per block, at most.
  static constexpr size_t kBlock = 1024;
  // Margin given to an occluded camera-point pair, m (far outside).
  static constexpr float kOccludedMargin = -1e3f;

  // Keeps references to engine's ROI, FOV and occluder and to options (they
  // must outlive this). k >= 1.
  RefineSurrogate(const coverage::CoverageEngine& engine, const RefineOptions& options,
                  int k);

  // The objective above for cameras at `world_T_cameras`.
  double Value(const std::vector<geometry::Pose>& world_T_cameras) const;

  // S(m, w) above (exposed for tests): 0 at and below -cutoff_m, continuous,
  // increasing, -> 1.
  static double CutSigma(double m, double w, double cutoff_m);

  size_t num_blocks() const { return blocks_.size(); }
  double cutoff_m() const { return cutoff_m_; }
  // Camera-block pairs evaluated / skipped by Value so far (statistics).
  uint64_t pairs_evaluated() const;
  uint64_t pairs_skipped() const;

 private:
  struct Camera {
    float ox, oy, oz;
    float c[3][3];  // camera_R_world rows
  };
  struct Block {
    size_t begin = 0, end = 0;     // into the tiled point arrays
    float lo[3] = {}, hi[3] = {};  // bounding box, world, m
  };
  struct Sum {
    double sigma = 0.0, penalty = 0.0;
    double min_m = 0.0, exp_sum = 0.0;
  };
  // S(., w) of the header with its constants folded: 0 at and below -cutoff,
  // else offset + scale * t / sqrt(1 + t^2), t = m / w.
  struct CutSigmoid {
    CutSigmoid() = default;
    CutSigmoid(double w, double cutoff_m);
    double At(double m) const {
      if (!(m > -cutoff)) return 0.0;  // also -inf and NaN
      const double t = m * inv_w;
      return offset + scale * t / std::sqrt(1.0 + t * t);
    }
    double inv_w = 1.0, cutoff = 0.0, scale = 0.5, offset = 0.5;
  };
  struct Scratch {
    std::vector<float> m, top;
    std::vector<float> tx, ty, tz;
    std::vector<uint8_t> occ;
    std::vector<uint32_t> idx;
    uint64_t evaluated = 0, skipped = 0;
  };

  // An upper bound of m_c(P) over block b's box.
  double UpperMargin(const Camera& c, const Block& b) const;
  Sum EvaluateBlock(const std::vector<Camera>& cams, const Block& b) const;

  const coverage::RayCaster* occluder_;
  const RefineOptions& options_;
  int k_;
  bool sum_mode_;
  double cutoff_m_;  // +inf: no culling
  CutSigmoid sigma_, coverage_sigma_;
  float xmin_, xmax_, tan_h_, tan_v_, margin_y_, margin_z_, inv_nh_, inv_nv_;
  float ray_threshold_;
  std::vector<float> x_, y_, z_;  // the ROI points, tile by tile
  std::vector<Block> blocks_;
  mutable tbb::enumerable_thread_specific<Scratch> scratch_;
};

}  // namespace vantage::planning::detail
