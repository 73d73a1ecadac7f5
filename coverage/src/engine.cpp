#include "vantage/coverage/engine.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <stdexcept>

#include "fov_kernel.hpp"

namespace vantage::coverage {
namespace {

// Occlusion rays per task: large enough to amortise task overhead (~30 us of
// Embree work), small enough to balance 2 cores on one camera.
constexpr size_t kRaysPerTask = 1024;

}  // namespace

std::string CoverageOptions::validate() const {
  if (threads < 0) return "threads must be >= 0 (got " + std::to_string(threads) + ")";
  if (!detail::KernelAvailable(kernel))
    return std::string("FOV kernel not supported by this CPU (got ") +
           FovKernelName(kernel) + ")";
  return {};
}

struct CoverageEngine::State {
  RoiSamples roi;
  geometry::FovLimits fov;
  std::shared_ptr<const RayCaster> occluder;  // null: FOV only
  CoverageOptions options;
  FovKernel kernel = FovKernel::kScalar;
  std::unique_ptr<tbb::task_arena> arena;  // only for threads >= 2

  template <typename F>
  void Run(F&& f) const {
    if (arena)
      arena->execute(f);
    else
      f();
  }
  bool parallel() const { return options.threads != 1; }

  void FovInto(const geometry::Pose& pose, Bitset* out) const {
    if (out->size() != roi.size()) *out = Bitset(roi.size());
    const FovCoeffs k = MakeFovCoeffs(fov, pose);
    detail::FovMaskWords(kernel, k, roi.x.data(), roi.y.data(), roi.z.data(),
                         out->num_words(), out->data());
    out->ClearPadding();
  }

  // Inside Run(): may use tbb::parallel_for in the current arena.
  Bitset VisibleImpl(const geometry::Pose& pose) const {
    Bitset mask(roi.size());
    FovInto(pose, &mask);
    if (!occluder) return mask;
    const std::vector<size_t> idx = mask.Indices();
    const size_t n = idx.size();
    if (n == 0) return mask;
    std::vector<float> tx(n), ty(n), tz(n);
    for (size_t i = 0; i < n; ++i) {
      tx[i] = roi.x[idx[i]];
      ty[i] = roi.y[idx[i]];
      tz[i] = roi.z[idx[i]];
    }
    std::vector<uint8_t> occluded(n, 0);
    const Eigen::Vector3f origin = pose.translation().cast<float>();
    auto cast = [&](size_t b, size_t e) {
      occluder->Occluded(origin, tx.data() + b, ty.data() + b, tz.data() + b, e - b,
                         occluded.data() + b);
    };
    if (parallel() && n > 2 * kRaysPerTask) {
      tbb::parallel_for(
          tbb::blocked_range<size_t>(0, n, kRaysPerTask),
          [&](const tbb::blocked_range<size_t>& r) { cast(r.begin(), r.end()); });
    } else {
      cast(0, n);
    }
    for (size_t i = 0; i < n; ++i)
      if (occluded[i]) mask.Reset(idx[i]);
    return mask;
  }
};

CoverageEngine::CoverageEngine(const RoiSamples& roi, const geometry::FovLimits& fov,
                               std::shared_ptr<const RayCaster> occluder,
                               const CoverageOptions& options) {
  if (std::string e = fov.validate(); !e.empty())
    throw std::invalid_argument("CoverageEngine: fov: " + e);
  if (std::string e = options.validate(); !e.empty())
    throw std::invalid_argument("CoverageEngine: options: " + e);
  if (roi.padded_size() % kRoiPadding != 0 || roi.y.size() != roi.x.size() ||
      roi.z.size() != roi.x.size() || roi.count > roi.x.size())
    throw std::invalid_argument("CoverageEngine: roi arrays are not padded SoA samples");
  auto s = std::make_shared<State>();
  s->roi = roi;
  s->fov = fov;
  s->options = options;
  if (options.occlusion) s->occluder = std::move(occluder);
  s->kernel = detail::ResolveKernel(options.kernel);
  if (options.threads >= 2) s->arena = std::make_unique<tbb::task_arena>(options.threads);
  state_ = std::move(s);
}

Bitset CoverageEngine::FovMask(const geometry::Pose& world_T_camera) const {
  Bitset out(state_->roi.size());
  state_->FovInto(world_T_camera, &out);
  return out;
}

void CoverageEngine::FovMaskInto(const geometry::Pose& world_T_camera,
                                 Bitset* out) const {
  state_->FovInto(world_T_camera, out);
}

Bitset CoverageEngine::Visible(const geometry::Pose& world_T_camera) const {
  Bitset out;
  state_->Run([&] { out = state_->VisibleImpl(world_T_camera); });
  return out;
}

std::vector<Bitset> CoverageEngine::VisibleMany(
    const std::vector<geometry::Pose>& poses) const {
  std::vector<Bitset> out(poses.size());
  const State& s = *state_;
  if (!s.parallel() || poses.size() <= 1) {
    s.Run([&] {
      for (size_t i = 0; i < poses.size(); ++i) out[i] = s.VisibleImpl(poses[i]);
    });
    return out;
  }
  s.Run([&] {
    tbb::parallel_for(size_t{0}, poses.size(),
                      [&](size_t i) { out[i] = s.VisibleImpl(poses[i]); });
  });
  return out;
}

const RoiSamples& CoverageEngine::roi() const { return state_->roi; }
const geometry::FovLimits& CoverageEngine::fov() const { return state_->fov; }
const CoverageOptions& CoverageEngine::options() const { return state_->options; }
FovKernel CoverageEngine::kernel() const { return state_->kernel; }
bool CoverageEngine::has_occlusion() const { return state_->occluder != nullptr; }
const RayCaster* CoverageEngine::occluder() const { return state_->occluder.get(); }

CoverageEngine MakeEngine(const geometry::Scene& scene, const CoverageOptions& options) {
  RoiSamples roi = SampleRoi(scene);
  std::shared_ptr<const RayCaster> caster;
  if (options.occlusion && scene.requirements.occlusion && !scene.room.empty())
    caster = std::make_shared<EmbreeRayCaster>(scene.room.Triangulate());
  return CoverageEngine(roi, scene.camera.ReducedFov(), std::move(caster), options);
}

}  // namespace vantage::coverage
