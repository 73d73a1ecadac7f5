// Coverage hot path: FOV tests/s (point x camera) and occlusion rays/s on the
// seed lab (paper 001: 3 x 3.5 m floor, z 0.7..2.5 m, 0.1 m step, 21 204 points,
// reduced Kinect FOV of eq. 5). Figures go to docs/performance.md.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "../coverage/test_scenes.hpp"
#include "vantage/coverage/coverage.hpp"
#include "vantage/geometry/units.hpp"

namespace {

using namespace vantage;
using geometry::DegToRad;

using coverage::testing::PaperReducedFov;  // paper 001 eq. 5

// The seed lab ROI; `with_room` adds furniture (a pillar, a cabinet, a table, a
// shelf, a screen: 60 triangles) inside the ROI volume so rays are blocked.
geometry::Scene SeedLab(bool with_room) {
  geometry::Scene s = coverage::testing::SeedLab();
  s.source_path = "<bench>";
  if (with_room) {
    auto add = [&](const char* name, Eigen::Vector3d c, Eigen::Vector3d h, double yaw) {
      geometry::Box b;
      b.name = name;
      b.center = c;
      b.half_extents = h;
      b.yaw = yaw;
      s.room.boxes.push_back(b);
    };
    add("pillar", {1.52, 1.77, 1.4}, {0.13, 0.13, 1.4}, 0.0);
    add("cabinet", {0.27, 2.93, 0.9}, {0.22, 0.41, 0.9}, 0.0);
    add("table", {2.11, 0.83, 0.72}, {0.41, 0.31, 0.03}, 0.3);
    add("shelf", {2.83, 2.21, 1.1}, {0.13, 0.47, 1.1}, 0.0);
    add("screen", {1.03, 0.97, 1.2}, {0.02, 0.37, 0.5}, 0.7);
  }
  return s;
}

// Cameras on the seed-lab rail (the ROI's perimeter, 2.4 m high), facing
// inwards +- 70 deg, pitched down 10..30 deg. Seeded.
std::vector<geometry::Pose> RailPoses(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<geometry::Pose> out;
  const double w = 3.0, h = 3.5, per = 2 * (w + h);
  for (size_t i = 0; i < n; ++i) {
    double s = u(rng) * per;
    Eigen::Vector3d p(0, 0, 2.4);
    double inward;
    if (s < w) {
      p.x() = s;
      p.y() = 0;
      inward = DegToRad(90);
    } else if ((s -= w) < h) {
      p.x() = w;
      p.y() = s;
      inward = DegToRad(180);
    } else if ((s -= h) < w) {
      p.x() = w - s;
      p.y() = h;
      inward = DegToRad(-90);
    } else {
      s -= w;
      p.x() = 0;
      p.y() = h - s;
      inward = 0.0;
    }
    geometry::YawPitchRoll ypr;
    ypr.yaw = inward + DegToRad(-70.0 + 140.0 * u(rng));
    ypr.pitch = DegToRad(10.0 + 20.0 * u(rng));
    out.push_back(geometry::MakeWorldTCamera(p, ypr));
  }
  return out;
}

const coverage::RoiSamples& SeedLabRoi() {
  static const coverage::RoiSamples roi = coverage::SampleRoi(SeedLab(false));
  return roi;
}

coverage::FovKernel KernelArg(int64_t a) { return static_cast<coverage::FovKernel>(a); }

// ---- FOV, one camera at a time, one thread.
void BM_FovMask_SeedLab(benchmark::State& state) {
  const auto kernel = KernelArg(state.range(0));
  coverage::CoverageOptions opt;
  opt.kernel = kernel;
  opt.threads = 1;
  if (!opt.validate().empty()) {
    state.SkipWithError("kernel not available");
    return;
  }
  const coverage::CoverageEngine engine(SeedLabRoi(), PaperReducedFov(), nullptr, opt);
  const auto poses = RailPoses(64, 1);
  coverage::Bitset out;
  size_t i = 0, seen = 0;
  for (auto _ : state) {
    engine.FovMaskInto(poses[i++ & 63], &out);
    seen += out.words()[0] & 1;
    benchmark::DoNotOptimize(out.words().data());
  }
  benchmark::DoNotOptimize(seen);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(engine.roi().size()));
  state.SetLabel(coverage::FovKernelName(engine.kernel()));
}
BENCHMARK(BM_FovMask_SeedLab)
    ->ArgName("kernel")
    ->Arg(static_cast<int>(coverage::FovKernel::kScalar))
    ->Arg(static_cast<int>(coverage::FovKernel::kSse2))
    ->Arg(static_cast<int>(coverage::FovKernel::kAvx2))
    ->Arg(static_cast<int>(coverage::FovKernel::kAvx512));

// ---- FOV over random points in a 6 x 6 x 3 m volume, size sweep, best kernel.
void BM_FovMask_Size(benchmark::State& state) {
  const size_t n = static_cast<size_t>(state.range(0));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1.5, 4.5), uz(0.0, 3.0);
  std::vector<Eigen::Vector3d> pts(n);
  for (auto& p : pts) p = {ux(rng), ux(rng), uz(rng)};
  coverage::CoverageOptions opt;
  opt.threads = 1;
  const coverage::CoverageEngine engine(coverage::MakeSamples(pts), PaperReducedFov(),
                                        nullptr, opt);
  const auto poses = RailPoses(64, 2);
  coverage::Bitset out;
  size_t i = 0;
  for (auto _ : state) {
    engine.FovMaskInto(poses[i++ & 63], &out);
    benchmark::DoNotOptimize(out.words().data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
  state.SetLabel(coverage::FovKernelName(engine.kernel()));
}
BENCHMARK(BM_FovMask_Size)->RangeMultiplier(4)->Range(1 << 10, 1 << 20);

// ---- Many cameras (the optimiser's batch), FOV only, threads = 1 or 2.
void BM_FovMany_SeedLab(benchmark::State& state) {
  coverage::CoverageOptions opt;
  opt.threads = static_cast<int>(state.range(0));
  const coverage::CoverageEngine engine(SeedLabRoi(), PaperReducedFov(), nullptr, opt);
  const auto poses = RailPoses(256, 3);
  for (auto _ : state) {
    auto sets = engine.VisibleMany(poses);
    benchmark::DoNotOptimize(sets.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(poses.size()) *
                          static_cast<int64_t>(engine.roi().size()));
  state.SetLabel(coverage::FovKernelName(engine.kernel()));
}
// Wall clock (what a caller sees; depends on other load on the machine) and
// process CPU time (all threads: per-core efficiency, robust to other load).
BENCHMARK(BM_FovMany_SeedLab)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();
BENCHMARK(BM_FovMany_SeedLab)->ArgName("threads")->Arg(2)->MeasureProcessCPUTime();

// ---- Visibility with occlusion (Embree) over many cameras, threads = 1 or 2.
// items = FOV tests; rays/s = occlusion segments cast (FOV-passing points).
void BM_VisibleMany_SeedLabRoom(benchmark::State& state) {
  coverage::CoverageOptions opt;
  opt.threads = static_cast<int>(state.range(0));
  const bool with_room = state.range(1) != 0;
  const coverage::CoverageEngine engine = coverage::MakeEngine(SeedLab(with_room), opt);
  const auto poses = RailPoses(64, 4);
  size_t rays_per_iter = 0;
  for (const auto& p : poses) rays_per_iter += engine.FovMask(p).Count();
  if (!engine.has_occlusion()) rays_per_iter = 0;
  for (auto _ : state) {
    auto sets = engine.VisibleMany(poses);
    benchmark::DoNotOptimize(sets.data());
  }
  const double iters = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(poses.size()) *
                          static_cast<int64_t>(engine.roi().size()));
  state.counters["rays_per_second"] = benchmark::Counter(
      iters * static_cast<double>(rays_per_iter), benchmark::Counter::kIsRate);
  state.counters["triangles"] =
      static_cast<double>(engine.occluder() ? engine.occluder()->num_triangles() : 0);
  state.SetLabel(with_room ? "room" : "empty room (FOV only)");
}
BENCHMARK(BM_VisibleMany_SeedLabRoom)
    ->ArgNames({"threads", "room"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 0})
    ->Args({2, 0})
    ->UseRealTime();
BENCHMARK(BM_VisibleMany_SeedLabRoom)
    ->ArgNames({"threads", "room"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({2, 0})
    ->MeasureProcessCPUTime();

// ---- One camera with occlusion (rays split over threads).
void BM_Visible_SeedLabRoom(benchmark::State& state) {
  coverage::CoverageOptions opt;
  opt.threads = static_cast<int>(state.range(0));
  const coverage::CoverageEngine engine = coverage::MakeEngine(SeedLab(true), opt);
  const auto poses = RailPoses(64, 5);
  std::vector<size_t> rays(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) rays[i] = engine.FovMask(poses[i]).Count();
  size_t i = 0;
  double total_rays = 0;
  for (auto _ : state) {
    const size_t c = i++ & 63;
    auto set = engine.Visible(poses[c]);
    total_rays += static_cast<double>(rays[c]);
    benchmark::DoNotOptimize(set.words().data());
  }
  state.counters["rays_per_second"] =
      benchmark::Counter(total_rays, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Visible_SeedLabRoom)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();
BENCHMARK(BM_Visible_SeedLabRoom)->ArgName("threads")->Arg(2)->MeasureProcessCPUTime();

// ---- The ray caster alone: FOV-passing segments of the same 64 rail cameras
// as BM_VisibleMany_SeedLabRoom, one thread.
void BM_EmbreeOccluded_SeedLabRoom(benchmark::State& state) {
  const geometry::Scene scene = SeedLab(true);
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  coverage::EmbreeOptions eo;
  eo.query = static_cast<coverage::EmbreeQuery>(state.range(0));
  eo.robust = state.range(1) != 0;
  const coverage::EmbreeRayCaster caster(scene.room.Triangulate(), eo);
  const coverage::CoverageEngine engine(roi, PaperReducedFov(), nullptr);
  struct Batch {
    Eigen::Vector3f origin;
    std::vector<float> x, y, z;
  };
  std::vector<Batch> batches;
  size_t total = 0;
  for (const auto& p : RailPoses(64, 4)) {
    Batch b;
    b.origin = p.translation().cast<float>();
    for (size_t i : engine.FovMask(p).Indices()) {
      b.x.push_back(roi.x[i]);
      b.y.push_back(roi.y[i]);
      b.z.push_back(roi.z[i]);
    }
    total += b.x.size();
    batches.push_back(std::move(b));
  }
  std::vector<uint8_t> occ(roi.size());
  for (auto _ : state) {
    for (const auto& b : batches)
      caster.Occluded(b.origin, b.x.data(), b.y.data(), b.z.data(), b.x.size(),
                      occ.data());
    benchmark::DoNotOptimize(occ.data());
  }
  state.counters["rays_per_second"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(total),
      benchmark::Counter::kIsRate);
  const char* names[] = {"rtcOccluded16", "rtcOccluded1M", "rtcOccluded1"};
  state.SetLabel(names[state.range(0)]);
}
BENCHMARK(BM_EmbreeOccluded_SeedLabRoom)
    ->ArgNames({"query", "robust"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({0, 0});

}  // namespace

BENCHMARK_MAIN();
