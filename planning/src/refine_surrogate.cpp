#include "refine_surrogate.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace vantage::planning::detail {

namespace {

double Sigma(double t) { return 0.5 * (1.0 + t / std::sqrt(1.0 + t * t)); }

// Tile side (m) for about RefineSurrogate::kBlock points per tile: the points'
// xy density over their bounding box (an underestimate on L-shaped rooms, so
// tiles come out larger, never smaller).
double TileSide(const coverage::RoiSamples& roi, const float lo[3], const float hi[3]) {
  const double area = std::max(1e-6, static_cast<double>(hi[0] - lo[0])) *
                      std::max(1e-6, static_cast<double>(hi[1] - lo[1]));
  const double per_m2 = static_cast<double>(roi.size()) / area;
  return std::max(0.05, std::sqrt(static_cast<double>(RefineSurrogate::kBlock) / per_m2));
}

}  // namespace

RefineSurrogate::CutSigmoid::CutSigmoid(double w, double cutoff_m)
    : inv_w(1.0 / w), cutoff(cutoff_m) {
  if (std::isfinite(cutoff_m)) {
    const double s0 = Sigma(-cutoff_m / w);
    // (Sigma(t) - s0) / (1 - s0) = (0.5 - s0 + 0.5 u) / (1 - s0), u = t / sqrt(1 + t^2)
    scale = 0.5 / (1.0 - s0);
    offset = (0.5 - s0) / (1.0 - s0);
  }
}

double RefineSurrogate::CutSigma(double m, double w, double cutoff_m) {
  return CutSigmoid(w, cutoff_m).At(m);
}

RefineSurrogate::RefineSurrogate(const coverage::CoverageEngine& engine,
                                 const RefineOptions& options, int k)
    : occluder_(engine.occluder()),
      options_(options),
      k_(std::max(1, k)),
      sum_mode_(options.objective == RefineOptions::Objective::kSumN) {
  const geometry::FovLimits& fov = engine.fov();
  xmin_ = static_cast<float>(fov.x_min);
  xmax_ = static_cast<float>(fov.x_max);
  tan_h_ = static_cast<float>(fov.tan_half_h);
  tan_v_ = static_cast<float>(fov.tan_half_v);
  margin_y_ = static_cast<float>(fov.margin_y);
  margin_z_ = static_cast<float>(fov.margin_z);
  inv_nh_ = 1.0f / static_cast<float>(std::sqrt(1.0 + fov.tan_half_h * fov.tan_half_h));
  inv_nv_ = 1.0f / static_cast<float>(std::sqrt(1.0 + fov.tan_half_v * fov.tan_half_v));
  const double w = sum_mode_ ? std::max(options.sigmoid_width_m, options.coverage_width_m)
                             : options.margin_softness_m;
  ray_threshold_ = static_cast<float>(-4.0 * w);
  cutoff_m_ = sum_mode_ ? options.cutoff_widths * options.sigmoid_width_m
                        : std::numeric_limits<double>::infinity();
  sigma_ = CutSigmoid(options.sigmoid_width_m, cutoff_m_);
  coverage_sigma_ = CutSigmoid(options.coverage_width_m, cutoff_m_);

  // Tiles: xy squares, rows of tiles in y, then x; inside a tile the ROI's
  // own order (z-major), cut into blocks of at most kBlock.
  const coverage::RoiSamples& roi = engine.roi();
  const size_t n = roi.size();
  float lo[3] = {std::numeric_limits<float>::infinity(),
                 std::numeric_limits<float>::infinity(),
                 std::numeric_limits<float>::infinity()};
  float hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (size_t i = 0; i < n; ++i) {
    const float p[3] = {roi.x[i], roi.y[i], roi.z[i]};
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  }
  std::vector<uint64_t> tile(n, 0);
  if (n > 0) {
    const double side = TileSide(roi, lo, hi);
    const auto cols = static_cast<uint64_t>(std::floor((hi[0] - lo[0]) / side)) + 1;
    for (size_t i = 0; i < n; ++i) {
      const auto tx = static_cast<uint64_t>(std::floor((roi.x[i] - lo[0]) / side));
      const auto ty = static_cast<uint64_t>(std::floor((roi.y[i] - lo[1]) / side));
      tile[i] = ty * cols + std::min(tx, cols - 1);
    }
  }
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return tile[a] < tile[b]; });
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    x_[i] = roi.x[order[i]];
    y_[i] = roi.y[order[i]];
    z_[i] = roi.z[order[i]];
  }
  for (size_t begin = 0; begin < n;) {
    size_t end = begin + 1;
    while (end < n && end - begin < kBlock && tile[order[end]] == tile[order[begin]])
      ++end;
    Block b;
    b.begin = begin;
    b.end = end;
    for (int d = 0; d < 3; ++d) {
      b.lo[d] = std::numeric_limits<float>::infinity();
      b.hi[d] = -std::numeric_limits<float>::infinity();
    }
    for (size_t i = begin; i < end; ++i) {
      const float p[3] = {x_[i], y_[i], z_[i]};
      for (int d = 0; d < 3; ++d) {
        b.lo[d] = std::min(b.lo[d], p[d]);
        b.hi[d] = std::max(b.hi[d], p[d]);
      }
    }
    blocks_.push_back(b);
    begin = end;
  }
}

double RefineSurrogate::UpperMargin(const Camera& c, const Block& b) const {
  // Camera-frame extent of the box: centre +- |R| * half-size, per axis.
  const double centre[3] = {0.5 * (b.lo[0] + b.hi[0]) - c.ox,
                            0.5 * (b.lo[1] + b.hi[1]) - c.oy,
                            0.5 * (b.lo[2] + b.hi[2]) - c.oz};
  const double half[3] = {0.5 * (b.hi[0] - b.lo[0]), 0.5 * (b.hi[1] - b.lo[1]),
                          0.5 * (b.hi[2] - b.lo[2])};
  double mid[3], ext[3];
  for (int r = 0; r < 3; ++r) {
    mid[r] = c.c[r][0] * centre[0] + c.c[r][1] * centre[1] + c.c[r][2] * centre[2];
    ext[r] = std::fabs(c.c[r][0]) * half[0] + std::fabs(c.c[r][1]) * half[1] +
             std::fabs(c.c[r][2]) * half[2];
  }
  auto min_abs = [](double m, double e) { return std::max(0.0, std::fabs(m) - e); };
  const double x_lo = mid[0] - ext[0], x_hi = mid[0] + ext[0];
  const double a = std::min(x_hi - xmin_, xmax_ - x_lo);
  const double bh = (tan_h_ * x_hi - margin_y_ - min_abs(mid[1], ext[1])) * inv_nh_;
  const double bv = (tan_v_ * x_hi - margin_z_ - min_abs(mid[2], ext[2])) * inv_nv_;
  // Slack for the float arithmetic of the per-point margins.
  return std::min(a, std::min(bh, bv)) + 1e-3;
}

RefineSurrogate::Sum RefineSurrogate::EvaluateBlock(const std::vector<Camera>& cams,
                                                    const Block& blk) const {
  Scratch& buf = scratch_.local();
  const size_t len = blk.end - blk.begin;
  const int k = k_;
  buf.m.resize(len);
  buf.top.assign(len * static_cast<size_t>(k), -std::numeric_limits<float>::infinity());
  const bool cull = std::isfinite(cutoff_m_);
  Sum out;
  const float* px = x_.data() + blk.begin;
  const float* py = y_.data() + blk.begin;
  const float* pz = z_.data() + blk.begin;
  for (const Camera& c : cams) {
    if (cull && UpperMargin(c, blk) <= -cutoff_m_) {
      ++buf.skipped;  // every m here is <= -cutoff: S = 0, and it is no top-k margin
      continue;
    }
    ++buf.evaluated;
    float* m = buf.m.data();
    for (size_t i = 0; i < len; ++i) {
      const float dx = px[i] - c.ox, dy = py[i] - c.oy, dz = pz[i] - c.oz;
      const float x = c.c[0][0] * dx + c.c[0][1] * dy + c.c[0][2] * dz;
      const float y = c.c[1][0] * dx + c.c[1][1] * dy + c.c[1][2] * dz;
      const float z = c.c[2][0] * dx + c.c[2][1] * dy + c.c[2][2] * dz;
      const float a = std::min(x - xmin_, xmax_ - x);
      const float b = (tan_h_ * x - margin_y_ - std::fabs(y)) * inv_nh_;
      const float d = (tan_v_ * x - margin_z_ - std::fabs(z)) * inv_nv_;
      m[i] = std::min(a, std::min(b, d));
    }
    if (occluder_ != nullptr) {
      buf.idx.clear();
      for (size_t i = 0; i < len; ++i)
        if (m[i] > ray_threshold_) buf.idx.push_back(static_cast<uint32_t>(i));
      const size_t r = buf.idx.size();
      if (r > 0) {
        buf.tx.resize(r);
        buf.ty.resize(r);
        buf.tz.resize(r);
        buf.occ.assign(r, 0);
        for (size_t j = 0; j < r; ++j) {
          buf.tx[j] = px[buf.idx[j]];
          buf.ty[j] = py[buf.idx[j]];
          buf.tz[j] = pz[buf.idx[j]];
        }
        occluder_->Occluded(Eigen::Vector3f(c.ox, c.oy, c.oz), buf.tx.data(),
                            buf.ty.data(), buf.tz.data(), r, buf.occ.data());
        for (size_t j = 0; j < r; ++j)
          if (buf.occ[j]) m[buf.idx[j]] = kOccludedMargin;
      }
    }
    for (size_t i = 0; i < len; ++i) {
      if (sum_mode_) out.sigma += sigma_.At(static_cast<double>(m[i]));
      // Keep the k largest margins of the point, descending.
      float* top = buf.top.data() + i * static_cast<size_t>(k);
      float v = m[i];
      for (int j = 0; j < k; ++j)
        if (v > top[j]) std::swap(v, top[j]);
    }
  }
  out.min_m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < len; ++i) {
    const double mk = buf.top[i * static_cast<size_t>(k) + (k - 1)];
    if (sum_mode_) {
      // A smoothed uncovered count: 1 far outside, 1/2 on the boundary.
      out.penalty += 1.0 - coverage_sigma_.At(mk);
    } else {
      out.min_m = std::min(out.min_m, mk);
    }
  }
  if (!sum_mode_) {
    const double t = options_.margin_softness_m;
    for (size_t i = 0; i < len; ++i)
      out.exp_sum +=
          std::exp(-(buf.top[i * static_cast<size_t>(k) + (k - 1)] - out.min_m) / t);
  }
  return out;
}

double RefineSurrogate::Value(const std::vector<geometry::Pose>& world_T_cameras) const {
  std::vector<Camera> cams;
  cams.reserve(world_T_cameras.size());
  for (const geometry::Pose& pose : world_T_cameras) {
    Camera c;
    const Eigen::Matrix3d camera_R_world = pose.linear().transpose();
    const Eigen::Vector3d o = pose.translation();
    c.ox = static_cast<float>(o.x());
    c.oy = static_cast<float>(o.y());
    c.oz = static_cast<float>(o.z());
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col)
        c.c[r][col] = static_cast<float>(camera_R_world(r, col));
    cams.push_back(c);
  }
  std::vector<Sum> sums(blocks_.size());
  tbb::parallel_for(size_t{0}, blocks_.size(),
                    [&](size_t b) { sums[b] = EvaluateBlock(cams, blocks_[b]); });
  if (sum_mode_) {
    double sigma = 0.0, penalty = 0.0;
    for (const Sum& s : sums) {
      sigma += s.sigma;
      penalty += s.penalty;
    }
    return sigma - options_.coverage_weight * penalty;
  }
  // Soft minimum, combined from per-block (minimum, scaled sum) pairs.
  double gmin = std::numeric_limits<double>::infinity();
  for (const Sum& s : sums) gmin = std::min(gmin, s.min_m);
  const double t = options_.margin_softness_m;
  double total = 0.0;
  for (const Sum& s : sums) total += s.exp_sum * std::exp(-(s.min_m - gmin) / t);
  return gmin - t * std::log(total);
}

uint64_t RefineSurrogate::pairs_evaluated() const {
  uint64_t total = 0;
  for (const Scratch& s : scratch_) total += s.evaluated;
  return total;
}

uint64_t RefineSurrogate::pairs_skipped() const {
  uint64_t total = 0;
  for (const Scratch& s : scratch_) total += s.skipped;
  return total;
}

}  // namespace vantage::planning::detail
