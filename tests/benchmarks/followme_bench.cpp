// Speed of FollowMe's depth stabilisation (paper 000 eqs. 5-10) on one core:
// the z-buffered forward warp, the 5 x 5 median in each mode, and both together
// (the target: a 640 x 480 frame in <= 3 ms; the *Into forms reuse the
// output's storage as a frame loop does). The frame is a Kinect
// render of the seed lab with a standing person, seen from a camera 3 deg and
// 5 cm away from the virtual static one. Report CPU time (the machine is
// shared): ./vantage_bench_followme --benchmark_filter=640

#include <benchmark/benchmark.h>

#include <memory>
#include <numbers>

#include "median5x5.hpp"  // runtime/src: the instruction-set choice
#include "vantage/geometry/pose.hpp"
#include "vantage/runtime/depth_camera_sim.hpp"
#include "vantage/runtime/person_script.hpp"
#include "vantage/runtime/stabiliser.hpp"

namespace vantage::runtime {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Frame {
  geometry::PinholeIntrinsics k;
  DepthImage image;
  geometry::Pose world_T_static;
  geometry::Pose world_T_current;
};

const Frame& LabFrame(int width, int height) {
  static std::unique_ptr<Frame> cache[2];
  std::unique_ptr<Frame>& f = cache[width == 640 ? 1 : 0];
  if (f) return *f;
  geometry::Room room;
  AddEnclosure({-0.5, -0.5}, {3.5, 4.0}, 0.0, 3.0, &room);
  const DepthRenderer renderer(room);
  PersonScriptSpec spec;
  spec.start_xy = {3.0, 1.75};
  spec.start_yaw = std::numbers::pi;
  spec.actions.push_back(PersonAction::Stand(10.0));
  const PersonScript script(spec);
  DynamicScene scene;
  AddScriptedPerson(script, 0.0, 0, &scene);
  f = std::make_unique<Frame>();
  f->k = geometry::PinholeIntrinsics::FromFov(57.0 * kDeg, 43.0 * kDeg, width, height);
  f->world_T_static =
      geometry::MakeWorldTCamera({1.0, 1.75, 1.0}, {0.0, 5.0 * kDeg, 0.0});
  f->world_T_current = geometry::MakeWorldTCamera({1.05, 1.72, 1.03},
                                                  {2.0 * kDeg, 7.0 * kDeg, 1.5 * kDeg});
  const RenderedView view = renderer.Render(f->world_T_current, f->k, scene);
  f->image = ApplyKinectNoise(view, KinectNoiseOptions{}, 0.45, 4.5, 1);
  return *f;
}

// The benchmark's frame (range 0, 1: width, height), a stabiliser with the
// given median window and mode (range 2 when `mode_arg`), and its warp.
struct Setup {
  const Frame& f;
  Stabiliser s;
  DepthImage warped;
  Setup(const benchmark::State& state, int window, bool mode_arg)
      : f(LabFrame(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)))),
        s(f.k, f.k, Options(state, window, mode_arg)) {
    s.SetStaticPose(f.world_T_static);
    warped = s.Warp(f.image, f.world_T_current);
  }
  static StabiliserOptions Options(const benchmark::State& state, int window,
                                   bool mode_arg) {
    StabiliserOptions o;
    o.median_window = window;
    if (mode_arg) o.median_mode = static_cast<MedianMode>(state.range(2));
    return o;
  }
};

void BM_Warp(benchmark::State& state) {
  Setup x(state, 1, false);
  for (auto _ : state) benchmark::DoNotOptimize(x.s.Warp(x.f.image, x.f.world_T_current));
  state.SetItemsProcessed(state.iterations());
}

// The frame loop's form: the output's storage reused from frame to frame.
void BM_WarpInto(benchmark::State& state) {
  Setup x(state, 1, false);
  DepthImage out;
  for (auto _ : state) {
    x.s.Warp(x.f.image, x.f.world_T_current, &out);
    benchmark::DoNotOptimize(out.depth.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_WarpReference(benchmark::State& state) {
  Setup x(state, 1, false);
  for (auto _ : state)
    benchmark::DoNotOptimize(x.s.WarpReference(x.f.image, x.f.world_T_current));
  state.SetItemsProcessed(state.iterations());
}

// The instruction set of range 3 (1 SSE2, 2 AVX2); false (the benchmark
// skipped) when this CPU lacks it.
bool IsaOrSkip(benchmark::State& state, MedianIsa* isa) {
  *isa = static_cast<MedianIsa>(state.range(3));
  if (*isa == MedianIsa::kAvx2 && !detail::MedianAvx2Available()) {
    state.SkipWithError("no AVX2 on this CPU");
    return false;
  }
  return true;
}

// Range 3: the instruction set (1 SSE2, 2 AVX2).
void BM_MedianInto(benchmark::State& state) {
  Setup x(state, 5, true);
  MedianIsa isa;
  if (!IsaOrSkip(state, &isa)) return;
  DepthImage out;
  for (auto _ : state) {
    Stabiliser::Median(x.warped, 5, static_cast<MedianMode>(state.range(2)), &out, isa);
    benchmark::DoNotOptimize(out.depth.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Median(benchmark::State& state) {
  Setup x(state, 5, true);
  const auto mode = static_cast<MedianMode>(state.range(2));
  for (auto _ : state) benchmark::DoNotOptimize(Stabiliser::Median(x.warped, 5, mode));
  state.SetItemsProcessed(state.iterations());
}

void BM_MedianReference(benchmark::State& state) {
  Setup x(state, 5, false);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        Stabiliser::MedianReference(x.warped, 5, MedianMode::kValid));
  state.SetItemsProcessed(state.iterations());
}

void BM_Stabilise(benchmark::State& state) {
  Setup x(state, 5, true);
  for (auto _ : state)
    benchmark::DoNotOptimize(x.s.Stabilise(x.f.image, x.f.world_T_current));
  state.SetItemsProcessed(state.iterations());
}

// Stabilise's two steps into reused images, the median on the instruction set
// of range 3 (1 SSE2: the portable baseline alone; 2 AVX2).
void BM_StabiliseInto(benchmark::State& state) {
  Setup x(state, 5, true);
  const auto mode = static_cast<MedianMode>(state.range(2));
  MedianIsa isa;
  if (!IsaOrSkip(state, &isa)) return;
  DepthImage out, warped;
  for (auto _ : state) {
    x.s.Warp(x.f.image, x.f.world_T_current, &warped);
    Stabiliser::Median(warped, 5, mode, &out, isa);
    benchmark::DoNotOptimize(out.depth.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// Modes: 0 kWindow (paper eq. 10), 1 kValid (default), 2 kHolesOnly.
BENCHMARK(BM_Warp)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarpInto)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarpReference)->Args({640, 480})->Unit(benchmark::kMillisecond);
// Last argument: 1 SSE2, 2 AVX2 (MedianIsa).
BENCHMARK(BM_MedianInto)
    ->Args({640, 480, 1, 1})
    ->Args({640, 480, 1, 2})
    ->Args({640, 480, 0, 2})
    ->Args({640, 480, 2, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StabiliseInto)
    ->Args({320, 240, 1, 2})
    ->Args({640, 480, 1, 1})
    ->Args({640, 480, 0, 2})
    ->Args({640, 480, 1, 2})
    ->Args({640, 480, 2, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Median)
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Args({640, 480, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MedianReference)->Args({640, 480})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stabilise)
    ->Args({320, 240, 1})
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Args({640, 480, 2})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vantage::runtime

BENCHMARK_MAIN();
