#pragma once
// Visibility of ROI points from camera poses: FOV test (SIMD, fov.hpp) plus
// optional occlusion (ray_caster.hpp). One camera over all points -> a Bitset.

#include <memory>
#include <string>
#include <vector>

#include "vantage/coverage/bitset.hpp"
#include "vantage/coverage/fov.hpp"
#include "vantage/coverage/ray_caster.hpp"
#include "vantage/coverage/roi.hpp"
#include "vantage/geometry/camera_model.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/geometry/scene.hpp"

namespace vantage::coverage {

struct CoverageOptions {
  bool occlusion = true;  // cast rays (MakeEngine: and scene.requirements.occlusion)
  int threads = 0;        // TBB threads for VisibleMany/Visible: 0 = all, 1 = serial
  FovKernel kernel = FovKernel::kAuto;  // tests pin one; results never depend on it
  // Empty when usable, else what is wrong (threads < 0, kernel not available).
  std::string validate() const;
};

// Immutable after construction: const => thread-safe. Cheap to copy (shared
// state). Results do not depend on the kernel or the thread count.
class CoverageEngine {
 public:
  // occluder == nullptr (or options.occlusion false): FOV only.
  // Throws std::invalid_argument when fov.validate() or options.validate() fail.
  CoverageEngine(const RoiSamples& roi, const geometry::FovLimits& fov,
                 std::shared_ptr<const RayCaster> occluder,
                 const CoverageOptions& options = {});

  // FOV only, one thread, no allocation with the Into variant (out is resized).
  Bitset FovMask(const geometry::Pose& world_T_camera) const;
  void FovMaskInto(const geometry::Pose& world_T_camera, Bitset* out) const;
  // FOV and not occluded; occlusion rays only for points passing the FOV test,
  // batched, split over threads when there are many.
  Bitset Visible(const geometry::Pose& world_T_camera) const;
  // Visible() for each pose, parallel over cameras (TBB); out[i] for poses[i].
  std::vector<Bitset> VisibleMany(
      const std::vector<geometry::Pose>& world_T_cameras) const;

  const RoiSamples& roi() const;
  const geometry::FovLimits& fov() const;
  const CoverageOptions& options() const;
  FovKernel kernel() const;  // the resolved kernel (never kAuto)
  bool has_occlusion() const;
  const RayCaster* occluder() const;  // null when FOV only

 private:
  struct State;
  std::shared_ptr<const State> state_;
};

// ROI = SampleRoi(scene), FOV = scene.camera.ReducedFov(), occluder = an
// EmbreeRayCaster over scene.room.Triangulate() when options.occlusion,
// scene.requirements.occlusion and the room is not empty. Throws InputError
// (ROI) or std::invalid_argument (options).
CoverageEngine MakeEngine(const geometry::Scene& scene,
                          const CoverageOptions& options = {});

}  // namespace vantage::coverage
