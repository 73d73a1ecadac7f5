#include "vantage/planning/objectives.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "vantage/coverage/fov.hpp"
#include "vantage/coverage/report.hpp"

namespace vantage::planning {

using coverage::Bitset;

// ---------------------------------------------------------------- state space

RailStateSpace::RailStateSpace(const geometry::Scene& scene) : scene_(&scene) {
  if (scene.rails.empty())
    throw std::invalid_argument("RailStateSpace: the scene has no rails");
  offsets_.assign(1, 0.0);
  for (const auto& rail : scene.rails)
    offsets_.push_back(offsets_.back() + rail.length());
}

int RailStateSpace::RailOf(double s) const {
  // Last rail whose start is <= s; s == total length belongs to the last rail.
  const auto it = std::upper_bound(offsets_.begin(), offsets_.end() - 1, s);
  const int r = static_cast<int>(it - offsets_.begin()) - 1;
  return std::clamp(r, 0, num_rails() - 1);
}

geometry::RailState RailStateSpace::OnRail(const CameraState& state, int* rail) const {
  const int r = RailOf(state.s);
  // The full box is the hull of every rail's bounds: a state inside it but
  // outside its own rail's bounds is projected onto them.
  const geometry::StateBounds& b = scene_->RailBounds(r);
  if (rail) *rail = r;
  return geometry::RailState{state.s - offsets_[r],
                             std::clamp(state.pitch, b.pitch_min, b.pitch_max),
                             std::clamp(state.yaw, b.yaw_offset_min, b.yaw_offset_max)};
}

geometry::Pose RailStateSpace::WorldTCamera(const CameraState& state) const {
  int r = 0;
  const geometry::RailState rs = OnRail(state, &r);
  return scene_->rails[r].WorldTCamera(rs);
}

RailCameraState RailStateSpace::ToRailState(const CameraState& state) const {
  int r = 0;
  const geometry::RailState rs = OnRail(state, &r);
  return RailCameraState{scene_->rails[r].id(), rs};
}

CameraState RailStateSpace::FromRailState(const RailCameraState& state) const {
  for (int r = 0; r < num_rails(); ++r) {
    if (scene_->rails[r].id() != state.rail_id) continue;
    const double len = scene_->rails[r].length();
    double s = state.state.s;
    if (scene_->rails[r].closed()) {
      s = std::fmod(s, len);
      if (s < 0.0) s += len;
    } else {
      s = std::clamp(s, 0.0, len);
    }
    return CameraState{offsets_[r] + s, state.state.pitch, state.state.yaw_offset};
  }
  throw std::invalid_argument("RailStateSpace: no rail '" + state.rail_id +
                              "' in the scene");
}

StateBox RailStateSpace::FullBox() const {
  StateBox box{{0.0, INFINITY, INFINITY}, {total_length(), -INFINITY, -INFINITY}};
  for (int r = 0; r < num_rails(); ++r) {
    const auto& b = scene_->RailBounds(r);
    box.lo[1] = std::min(box.lo[1], b.pitch_min);
    box.lo[2] = std::min(box.lo[2], b.yaw_offset_min);
    box.hi[1] = std::max(box.hi[1], b.pitch_max);
    box.hi[2] = std::max(box.hi[2], b.yaw_offset_max);
  }
  return box;
}

StateBox RailStateSpace::ReadjustBox(const CameraState& state) const {
  const int r = RailOf(state.s);
  const auto& b = scene_->RailBounds(r);
  StateBox box;
  box.lo = {std::max(offsets_[r], state.s - b.readjust_s_m),
            std::max(b.pitch_min, state.pitch - b.readjust_pitch),
            std::max(b.yaw_offset_min, state.yaw - b.readjust_yaw)};
  box.hi = {std::min(offsets_[r + 1], state.s + b.readjust_s_m),
            std::min(b.pitch_max, state.pitch + b.readjust_pitch),
            std::min(b.yaw_offset_max, state.yaw + b.readjust_yaw)};
  // A state a rounding error outside the limits still gets a valid box.
  for (int i = 0; i < 3; ++i)
    if (box.hi[i] < box.lo[i]) box.hi[i] = box.lo[i];
  return box;
}

CameraState RailStateSpace::Clamp(const CameraState& state, const StateBox& box) {
  return CameraState{std::clamp(state.s, box.lo[0], box.hi[0]),
                     std::clamp(state.pitch, box.lo[1], box.hi[1]),
                     std::clamp(state.yaw, box.lo[2], box.hi[2])};
}

Layout RailStateSpace::ToLayout(const std::vector<CameraState>& states) const {
  std::vector<RailCameraState> rail_states;
  rail_states.reserve(states.size());
  for (const auto& s : states) rail_states.push_back(ToRailState(s));
  return LayoutFromRailStates(*scene_, rail_states);
}

// ------------------------------------------------------------------ objective

namespace {

// The SIMD kernel over all points costs about as much as the scalar test on
// 1/kSparseFactor of them (docs/performance.md, coverage: AVX-512 6.4 G
// tests/s vs scalar 0.17 G/s; 32 keeps SSE2-only machines from losing).
constexpr size_t kSparseFactor = 32;

void Resize(Bitset* b, size_t points) {
  if (b->size() != points) *b = Bitset(points);
}

}  // namespace

CoverageObjective::CoverageObjective(const coverage::CoverageEngine& engine, int k)
    : engine_(&engine), k_(std::max(1, k)) {}

size_t CoverageObjective::points() const { return engine_->roi().size(); }

void CoverageObjective::VisibleWithin(const geometry::Pose& pose,
                                      const Bitset& candidates, Bitset* out,
                                      ObjectiveScratch* scratch) const {
  const auto& roi = engine_->roi();
  const size_t n_points = roi.size();
  if (candidates.Count() * kSparseFactor < n_points) {
    // Few candidates: the scalar float reference on them only. fov.hpp
    // guarantees it agrees bit for bit with the engine's SIMD kernel.
    Resize(out, n_points);
    out->ResetAll();
    const coverage::FovCoeffs k = coverage::MakeFovCoeffs(engine_->fov(), pose);
    const auto& cw = candidates.words();
    for (size_t w = 0; w < cw.size(); ++w) {
      uint64_t bits = cw[w];
      while (bits) {
        const size_t i = w * 64 + std::countr_zero(bits);
        bits &= bits - 1;
        if (coverage::FovInsideFloat(k, roi.x[i], roi.y[i], roi.z[i])) out->Set(i);
      }
    }
  } else {
    engine_->FovMaskInto(pose, out);
    out->And(candidates);
  }
  const coverage::RayCaster* occluder = engine_->occluder();
  if (occluder == nullptr) return;
  // Gather the candidate FOV points (ascending, as the engine does), cast, clear.
  auto& idx = scratch->index;
  idx.clear();
  const auto& words = out->words();
  for (size_t w = 0; w < words.size(); ++w) {
    uint64_t bits = words[w];
    while (bits) {
      idx.push_back(static_cast<uint32_t>(w * 64 + std::countr_zero(bits)));
      bits &= bits - 1;
    }
  }
  const size_t n = idx.size();
  if (n == 0) return;
  scratch->tx.resize(n);
  scratch->ty.resize(n);
  scratch->tz.resize(n);
  scratch->occluded.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    scratch->tx[i] = roi.x[idx[i]];
    scratch->ty[i] = roi.y[idx[i]];
    scratch->tz[i] = roi.z[idx[i]];
  }
  // Same origin as CoverageEngine::Visible, so the answers agree bit for bit.
  const Eigen::Vector3f origin = pose.translation().cast<float>();
  occluder->Occluded(origin, scratch->tx.data(), scratch->ty.data(), scratch->tz.data(),
                     n, scratch->occluded.data());
  for (size_t i = 0; i < n; ++i)
    if (scratch->occluded[i]) out->Reset(idx[i]);
}

void CoverageObjective::Visible(const geometry::Pose& pose, Bitset* out,
                                ObjectiveScratch* scratch) const {
  Resize(&scratch->acc, points());
  scratch->acc.SetAll();
  VisibleWithin(pose, scratch->acc, out, scratch);
}

FixedCoverage CoverageObjective::MakeFixed(
    const std::vector<const Bitset*>& fixed) const {
  FixedCoverage f;
  f.points = points();
  f.k = k_;
  f.satisfied = coverage::AtLeastK(fixed, f.points, k_);
  f.needy = f.satisfied;
  f.needy.Flip();
  f.base_deficit = CoverageDeficit(fixed, f.points, k_);
  return f;
}

size_t CoverageObjective::UncoveredWith(const FixedCoverage& fixed,
                                        const geometry::Pose& pose,
                                        ObjectiveScratch* scratch) const {
  VisibleWithin(pose, fixed.needy, &scratch->a, scratch);
  return fixed.base_deficit - scratch->a.Count();
}

CoverageObjective::Move CoverageObjective::EvaluateMove(const FixedCoverage& others,
                                                        const geometry::Pose& pose,
                                                        ObjectiveScratch* scratch) const {
  Move m;
  // Needy points first: the move is infeasible as soon as one is missed, and
  // then its visible count is not needed.
  VisibleWithin(pose, others.needy, &scratch->a, scratch);
  m.missing = others.base_deficit - scratch->a.Count();
  if (m.missing > 0) return m;
  const size_t needy_seen = scratch->a.Count();
  Resize(&scratch->b, points());
  scratch->b = others.needy;
  scratch->b.Flip();
  VisibleWithin(pose, scratch->b, &scratch->a, scratch);
  m.visible = needy_seen + scratch->a.Count();
  return m;
}

size_t CoverageObjective::UncoveredJoint(const std::vector<geometry::Pose>& poses,
                                         ObjectiveScratch* scratch) const {
  const size_t n = points();
  if (k_ == 1) {
    // Lazy union: each camera is only asked about points no earlier camera sees.
    Resize(&scratch->acc, n);
    scratch->acc.ResetAll();  // covered so far
    Resize(&scratch->b, n);
    for (const auto& pose : poses) {
      scratch->b = scratch->acc;
      scratch->b.Flip();
      VisibleWithin(pose, scratch->b, &scratch->a, scratch);
      scratch->acc.Or(scratch->a);
    }
    return n - scratch->acc.Count();
  }
  scratch->sets.resize(poses.size());
  std::vector<const Bitset*> ptrs;
  ptrs.reserve(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    Visible(poses[i], &scratch->sets[i], scratch);
    ptrs.push_back(&scratch->sets[i]);
  }
  return CoverageDeficit(ptrs, n, k_);
}

std::vector<Bitset> CoverageObjective::VisibleSets(
    const std::vector<geometry::Pose>& poses) const {
  return engine_->VisibleMany(poses);
}

uint64_t SumN(const std::vector<Bitset>& visible) {
  uint64_t sum = 0;
  for (const auto& v : visible) sum += v.Count();
  return sum;
}

size_t UncoveredCount(const std::vector<Bitset>& visible, size_t points, int k) {
  return points - coverage::AtLeastK(visible, points, std::max(1, k)).Count();
}

size_t CoverageDeficit(const std::vector<const Bitset*>& visible, size_t points, int k) {
  // sum_P max(0, k - n) = sum_{j=1..k} |{P : n(P) < j}|.
  size_t deficit = 0;
  for (int j = 1; j <= k; ++j)
    deficit += points - coverage::AtLeastK(visible, points, j).Count();
  return deficit;
}

size_t CoverageDeficit(const std::vector<Bitset>& visible, size_t points, int k) {
  std::vector<const Bitset*> ptrs;
  for (const auto& v : visible) ptrs.push_back(&v);
  return CoverageDeficit(ptrs, points, k);
}

// -------------------------------------------------------------------- margins

double InwardMargin(const geometry::FovLimits& fov, const Eigen::Vector3d& p,
                    int* plane) {
  const double norm_h = std::sqrt(1.0 + fov.tan_half_h * fov.tan_half_h);
  const double norm_v = std::sqrt(1.0 + fov.tan_half_v * fov.tan_half_v);
  const double side_y = fov.tan_half_h * p.x() - fov.margin_y;
  const double side_z = fov.tan_half_v * p.x() - fov.margin_z;
  const double d[6] = {p.x() - fov.x_min,         fov.x_max - p.x(),
                       (side_y - p.y()) / norm_h, (side_y + p.y()) / norm_h,
                       (side_z - p.z()) / norm_v, (side_z + p.z()) / norm_v};
  int best = 0;
  for (int i = 1; i < 6; ++i)
    if (d[i] < d[best]) best = i;
  if (plane) *plane = best;
  return d[best];
}

const char* FovPlaneName(int plane) {
  switch (plane) {
    case 0:
      return "near";
    case 1:
      return "far";
    case 2:
      return "left";
    case 3:
      return "right";
    case 4:
      return "top";
    case 5:
      return "bottom";
    default:
      return "none";
  }
}

MarginReport MinMargin(const coverage::RoiSamples& roi, const geometry::FovLimits& fov,
                       const std::vector<geometry::Pose>& poses,
                       const std::vector<Bitset>& visible, int k,
                       std::span<const int> demand) {
  k = std::max(1, k);
  const size_t n = roi.size();
  if (!demand.empty() && demand.size() != n)
    throw std::invalid_argument("MinMargin: " + std::to_string(demand.size()) +
                                " demands for " + std::to_string(n) + " points");
  MarginReport report;
  report.min_margin_m = std::numeric_limits<double>::infinity();
  const size_t cams = poses.size();
  std::vector<Eigen::Matrix3d> rt(cams);
  std::vector<Eigen::Vector3d> origin(cams);
  for (size_t c = 0; c < cams; ++c) {
    rt[c] = poses[c].linear().transpose();
    origin[c] = poses[c].translation();
  }
  struct Entry {
    double margin;
    int camera, plane;
    double depth;
  };
  auto entry = [&](size_t c, size_t i) {
    const Eigen::Vector3d pc = rt[c] * (roi.point(i) - origin[c]);
    int plane = -1;
    const double m = InwardMargin(fov, pc, &plane);
    return Entry{m, static_cast<int>(c), plane, pc.x()};
  };
  auto by_margin = [](const Entry& a, const Entry& b) { return a.margin > b.margin; };
  // The margins of the cameras that see each point, gathered camera by camera
  // over their visible sets (points x cameras would be quadratic in the room),
  // one chunk of points at a time (memory ~ the chunk's pairs, not all pairs:
  // k-coverage layouts have thousands of cameras): CSR by point, cameras
  // ascending within a point.
  constexpr size_t kChunkWords = 16;  // 1024 points
  const size_t words = (n + 63) / 64;
  std::vector<uint32_t> start;
  std::vector<Entry> seen_all, all;
  for (size_t w0 = 0; w0 < words; w0 += kChunkWords) {
    const size_t w1 = std::min(words, w0 + kChunkWords);
    const size_t p0 = w0 * 64, p1 = std::min(n, w1 * 64);
    auto for_each_seen = [&](size_t c, auto&& f) {
      const std::vector<uint64_t>& w = visible[c].words();
      for (size_t b = w0; b < std::min(w1, w.size()); ++b)
        for (uint64_t h = w[b]; h; h &= h - 1) {
          const size_t i = b * 64 + static_cast<size_t>(std::countr_zero(h));
          if (i < n) f(i);
        }
    };
    start.assign(p1 - p0 + 1, 0);
    for (size_t c = 0; c < cams; ++c)
      for_each_seen(c, [&](size_t i) { ++start[i - p0 + 1]; });
    for (size_t i = 0; i + p0 < p1; ++i) start[i + 1] += start[i];
    seen_all.resize(start.back());
    {
      std::vector<uint32_t> fill(start.begin(), start.end() - 1);
      for (size_t c = 0; c < cams; ++c)
        for_each_seen(c, [&](size_t i) { seen_all[fill[i - p0]++] = entry(c, i); });
    }
    for (size_t i = p0; i < p1; ++i) {
      const int need = demand.empty() ? k : demand[i];
      if (need <= 0) continue;  // nothing asked of this point
      const auto seen_begin = seen_all.begin() + start[i - p0];
      const auto seen_end = seen_all.begin() + start[i - p0 + 1];
      Entry binding{-std::numeric_limits<double>::infinity(), -1, -1, 0.0};
      if (seen_end - seen_begin >= need) {
        std::nth_element(seen_begin, seen_begin + (need - 1), seen_end, by_margin);
        binding = *(seen_begin + (need - 1));
      } else if (cams >= static_cast<size_t>(need)) {
        // Short of its demand: the need-th best of every camera, capped at 0
        // (rare on a cover, so the full scan is affordable here).
        all.clear();
        for (size_t c = 0; c < cams; ++c) all.push_back(entry(c, i));
        std::nth_element(all.begin(), all.begin() + (need - 1), all.end(), by_margin);
        binding = all[need - 1];
        binding.margin = std::min(0.0, binding.margin);
      }
      if (binding.margin < report.min_margin_m) {
        report.min_margin_m = binding.margin;
        report.point = i;
        report.camera = binding.camera;
        report.plane = binding.plane;
        report.depth_m = binding.depth;
      }
    }
  }
  if (roi.size() == 0) report.min_margin_m = 0.0;
  report.min_margin_deg =
      report.depth_m > 0.0 && std::isfinite(report.min_margin_m)
          ? std::atan(report.min_margin_m / report.depth_m) * (180.0 / 3.141592653589793)
          : 0.0;
  return report;
}

}  // namespace vantage::planning
