#include "vantage/planning/candidates.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace vantage::planning {
namespace {

constexpr double kSameS = 1e-9;  // m: samples closer than this are one sample

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string CandidateGridOptions::validate() const {
  if (!Positive(s_step_m)) return "s step must be a positive number of metres";
  if (!Positive(pitch_step_rad)) return "pitch step must be a positive angle";
  if (!Positive(yaw_step_rad)) return "yaw step must be a positive angle";
  return {};
}

std::vector<double> AxisSamples(double lo, double hi, double step) {
  const double span = hi - lo;
  if (span <= 1e-12) return {lo};
  const int intervals = std::max(1, static_cast<int>(std::ceil(span / step - 1e-9)));
  std::vector<double> out(intervals + 1);
  for (int i = 0; i <= intervals; ++i)
    out[i] = i == intervals ? hi : lo + span * static_cast<double>(i) / intervals;
  return out;
}

std::vector<double> RailSSamples(const geometry::Rail& rail, double s_step_m,
                                 bool include_vertices) {
  const double length = rail.length();
  std::vector<double> s;
  for (int i = 0;; ++i) {
    const double v = i * s_step_m;
    if (v >= length - kSameS) break;
    s.push_back(v);
  }
  if (!rail.closed()) s.push_back(length);
  if (include_vertices) {
    const auto& cum = rail.cumulative_lengths();
    for (size_t e = 1; e + 1 < cum.size(); ++e) s.push_back(cum[e]);
  }
  std::sort(s.begin(), s.end());
  std::vector<double> out;
  for (double v : s)
    if (out.empty() || v - out.back() > kSameS) out.push_back(v);
  return out;
}

namespace {

// The pitch and yaw samples of one mount's bounds.
std::pair<std::vector<double>, std::vector<double>> AngleSamples(
    const geometry::StateBounds& b, const CandidateGridOptions& options) {
  std::vector<double> pitch =
      options.single_pitch
          ? std::vector<double>{0.5 * (b.pitch_min + b.pitch_max)}
          : AxisSamples(b.pitch_min, b.pitch_max, options.pitch_step_rad);
  return {std::move(pitch),
          AxisSamples(b.yaw_offset_min, b.yaw_offset_max, options.yaw_step_rad)};
}

}  // namespace

std::vector<Candidate> MakeCandidates(const geometry::Scene& scene,
                                      const CandidateGridOptions& options) {
  if (std::string e = options.validate(); !e.empty())
    throw std::invalid_argument("candidate grid: " + e);
  if (scene.rails.empty())
    throw std::invalid_argument("candidate grid: the scene has no rails");
  std::vector<Candidate> out;
  for (size_t r = 0; r < scene.rails.size(); ++r) {
    const auto [pitch, yaw] = AngleSamples(scene.RailBounds(r), options);
    const std::vector<double> s =
        RailSSamples(scene.rails[r], options.s_step_m, options.include_vertices);
    out.reserve(out.size() + s.size() * pitch.size() * yaw.size());
    for (double sv : s)
      for (double p : pitch)
        for (double y : yaw) {
          Candidate c;
          c.rail = static_cast<int>(r);
          c.state = {sv, p, y};
          out.push_back(c);
        }
  }
  for (size_t f = 0; f < scene.surfaces.size(); ++f) {
    const geometry::Surface& surface = scene.surfaces[f];
    const auto [pitch, yaw] = AngleSamples(scene.SurfaceBounds(f), options);
    const std::vector<Eigen::Vector2d> uv =
        geometry::SurfaceGrid(surface, surface.spacing_m());
    out.reserve(out.size() + uv.size() * pitch.size() * yaw.size());
    for (const Eigen::Vector2d& q : uv)
      for (double p : pitch)
        for (double y : yaw) {
          Candidate c;
          c.surface = static_cast<int>(f);
          c.surface_state = {q.x(), q.y(), p, y};
          out.push_back(c);
        }
  }
  return out;
}

size_t CountCandidates(const geometry::Scene& scene,
                       const CandidateGridOptions& options) {
  if (!options.validate().empty()) return 0;
  auto samples = [](double lo, double hi, double step) {
    const double span = hi - lo;
    if (!(span > 1e-12)) return 1.0;
    return std::max(1.0, std::ceil(span / step - 1e-9)) + 1.0;
  };
  auto per_position = [&](const geometry::StateBounds& b) {
    return (options.single_pitch
                ? 1.0
                : samples(b.pitch_min, b.pitch_max, options.pitch_step_rad)) *
           samples(b.yaw_offset_min, b.yaw_offset_max, options.yaw_step_rad);
  };
  double total = 0.0;
  for (size_t r = 0; r < scene.rails.size(); ++r) {
    const geometry::Rail& rail = scene.rails[r];
    const double s = std::floor(rail.length() / options.s_step_m) + 2.0 +
                     static_cast<double>(rail.cumulative_lengths().size());
    total += s * per_position(scene.RailBounds(r));
  }
  for (size_t f = 0; f < scene.surfaces.size(); ++f) {
    // The polygon's bounding grid: an upper bound of SurfaceGrid's size.
    const geometry::Surface& surface = scene.surfaces[f];
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
    for (const Eigen::Vector2d& p : surface.polygon_uv()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector2d cells = ((hi - lo) / surface.spacing_m()).array().floor() + 1.0;
    total += cells.prod() * per_position(scene.SurfaceBounds(f));
  }
  if (!(total < static_cast<double>(std::numeric_limits<size_t>::max() / 2)))
    return std::numeric_limits<size_t>::max();
  return static_cast<size_t>(total);
}

geometry::Pose CandidatePose(const geometry::Scene& scene, const Candidate& c) {
  if (c.surface >= 0) return scene.surfaces[c.surface].WorldTCamera(c.surface_state);
  return scene.rails[c.rail].WorldTCamera(c.state);
}

layout::PlacedCamera CandidateCamera(const geometry::Scene& scene, const Candidate& c,
                                     std::string id) {
  if (c.surface >= 0)
    return layout::MakeSurfaceCamera(std::move(id), scene.surfaces[c.surface],
                                     c.surface_state);
  return MakeRailCamera(std::move(id), scene.rails[c.rail], c.state);
}

Layout LayoutFromCandidates(const geometry::Scene& scene,
                            const std::vector<Candidate>& candidates,
                            const std::vector<int>& chosen) {
  Layout layout;
  layout.scene = scene.source_path.empty() ? scene.name : scene.source_path;
  layout.cameras.reserve(chosen.size());
  for (size_t i = 0; i < chosen.size(); ++i)
    layout.cameras.push_back(
        CandidateCamera(scene, candidates[chosen[i]], "cam" + std::to_string(i + 1)));
  return layout;
}

std::vector<geometry::Pose> CandidatePoses(const geometry::Scene& scene,
                                           const std::vector<Candidate>& candidates) {
  std::vector<geometry::Pose> poses;
  poses.reserve(candidates.size());
  for (const Candidate& c : candidates) poses.push_back(CandidatePose(scene, c));
  return poses;
}

namespace {

// Runs `compute(begin, end, out)` over chunks of the poses, honouring stop and
// reporting progress between chunks.
template <typename Compute>
std::vector<coverage::Bitset> Chunked(size_t n, const StopToken* stop,
                                      const ProgressSink& progress, size_t chunk,
                                      Compute&& compute) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<coverage::Bitset> out;
  out.reserve(n);
  for (size_t begin = 0; begin < n; begin += chunk) {
    if (stop && stop->stop_requested()) break;
    const size_t end = std::min(n, begin + chunk);
    compute(begin, end, &out);
    if (progress) {
      Progress p;
      p.phase = "candidates";
      p.fraction = static_cast<double>(end) / static_cast<double>(n);
      p.elapsed_s = SecondsSince(t0);
      progress(p);
    }
  }
  return out;
}

}  // namespace

std::vector<coverage::Bitset> CandidateVisibility(
    const coverage::CoverageEngine& engine, const std::vector<geometry::Pose>& poses,
    const StopToken* stop, const ProgressSink& progress) {
  return Chunked(poses.size(), stop, progress, 2048,
                 [&](size_t b, size_t e, std::vector<coverage::Bitset>* out) {
                   std::vector<geometry::Pose> part(poses.begin() + b, poses.begin() + e);
                   for (auto& set : engine.VisibleMany(part))
                     out->push_back(std::move(set));
                 });
}

std::vector<coverage::Bitset> CandidateFaceVisibility(
    const coverage::FaceElements& elements, const std::vector<geometry::Pose>& poses,
    const geometry::FovLimits& fov, double max_angle_rad,
    const coverage::RayCaster* occluder, coverage::FaceFovTest test, int threads,
    const StopToken* stop, const ProgressSink& progress) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  return Chunked(poses.size(), stop, progress, 512,
                 [&](size_t b, size_t e, std::vector<coverage::Bitset>* out) {
                   std::vector<coverage::Bitset> part(e - b);
                   arena.execute([&] {
                     tbb::parallel_for(tbb::blocked_range<size_t>(b, e),
                                       [&](const tbb::blocked_range<size_t>& r) {
                                         for (size_t i = r.begin(); i < r.end(); ++i)
                                           part[i - b] = coverage::FaceVisible(
                                               elements, poses[i], fov, max_angle_rad,
                                               occluder, test);
                                       });
                   });
                   for (auto& set : part) out->push_back(std::move(set));
                 });
}

}  // namespace vantage::planning
