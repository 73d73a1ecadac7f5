#pragma once
// The rail camera state space and the coverage objectives shared by the paper's
// PSO (paper_pso.hpp) and the continuous refinement (refine.hpp).
//
// State of one rail camera (paper 001, "Particle's state"): (s, pitch, yaw), with
//   s     = arc length (m) along the *concatenation* of the scene's rails in file
//           order: rail r owns [offset_r, offset_r + length_r), the last rail also
//           owns its end; offset_0 = 0. A one-rail scene (the seed lab) is the
//           paper's x_state in [0, 12.73] m.
//   pitch = rad, positive looks down, in the owning rail's
//           [pitch_min, pitch_max] (Scene::RailBounds);
//   yaw   = yaw offset (rad) from the rail's inward normal / corner bisector, in
//           the owning rail's [yaw_offset_min, yaw_offset_max].
// The pose is geometry::Rail::WorldTCamera of the owning rail (roll 0). With
// per-rail bounds the space is not a box: FullBox is the hull of every rail's
// bounds, and WorldTCamera / ToRailState project pitch and yaw onto the owning
// rail's bounds, so every state an optimiser proposes maps inside them.
// Mounting surfaces are not part of this space (the refinement moves their
// cameras on its own, refine.cpp; the paper's PSO refuses scenes with surfaces).
//
// The optimisers minimise the coverage *deficit* D = sum over points of
// max(0, k - n(P)) (k = scene.requirements.k). For the paper's k = 1 it is the
// uncovered count of eq. 3; for k > 1 it still rewards a first camera on a point
// and is 0 exactly when every point has n >= k. Visibility is exactly
// CoverageEngine::Visible (FOV rule of fov.hpp plus occlusion rays); the
// incremental functions below cast rays only for the points whose answer can
// change the result, and give the same counts as a from-scratch Summarize.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vantage/coverage/bitset.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/layout/layout.hpp"
#include "vantage/planning/planner.hpp"

namespace vantage::planning {

struct CameraState {
  double s = 0.0;      // m along the concatenated rails
  double pitch = 0.0;  // rad
  double yaw = 0.0;    // rad, offset from the rail's reference direction
  bool operator==(const CameraState&) const = default;
};

// Axis-aligned box in state space: index 0 = s, 1 = pitch, 2 = yaw.
struct StateBox {
  std::array<double, 3> lo{};
  std::array<double, 3> hi{};
};

// The scene's rails as one state space. Keeps a pointer to the scene, which must
// outlive it. const => thread-safe.
class RailStateSpace {
 public:
  // Throws std::invalid_argument when the scene has no rails.
  explicit RailStateSpace(const geometry::Scene& scene);

  double total_length() const { return offsets_.back(); }
  int num_rails() const { return static_cast<int>(offsets_.size()) - 1; }
  // Index of the rail owning concatenated s (s clamped to [0, total_length]).
  int RailOf(double s) const;
  double RailStart(int rail) const { return offsets_[rail]; }
  double RailEnd(int rail) const { return offsets_[rail + 1]; }

  geometry::Pose WorldTCamera(const CameraState& state) const;
  RailCameraState ToRailState(const CameraState& state) const;
  // Throws std::invalid_argument when the rail id is not in the scene.
  CameraState FromRailState(const RailCameraState& state) const;

  // The paper's extreme limits: s over all rails, pitch and yaw over the hull of
  // the rails' bounds.
  StateBox FullBox() const;
  // The paper's readjust box around `state`: +-readjust_s_m, +-readjust_pitch,
  // +-readjust_yaw, truncated to the limits and to the span of the camera's own
  // rail (a readjusted camera never jumps to another rail).
  StateBox ReadjustBox(const CameraState& state) const;
  // Clamps a state into a box (used on optimiser outputs, which may sit a
  // rounding error outside).
  static CameraState Clamp(const CameraState& state, const StateBox& box);

  // Layout with ids cam1..camN (LayoutFromRailStates).
  Layout ToLayout(const std::vector<CameraState>& states) const;

  const geometry::Scene& scene() const { return *scene_; }

 private:
  // The rail state of `state` (pitch and yaw projected onto the rail's bounds)
  // and its rail index.
  geometry::RailState OnRail(const CameraState& state, int* rail) const;

  const geometry::Scene* scene_;
  std::vector<double> offsets_;  // rail r spans [offsets_[r], offsets_[r+1]]
};

// Coverage of a set of cameras that stay fixed while one more camera (the add
// step's new camera, the final step's moved camera) is evaluated against them:
//   satisfied = points with n_fixed >= k (done whatever the moving camera does),
//   needy     = the others: the moving camera lowers the deficit by one on each
//               needy point it sees.
struct FixedCoverage {
  coverage::Bitset satisfied;
  coverage::Bitset needy;
  size_t base_deficit = 0;  // deficit of the fixed cameras alone
  size_t points = 0;
  int k = 1;
};

// Per-thread working memory of the objectives (reused between calls, so the hot
// path does not allocate). Not thread-safe: one per thread.
struct ObjectiveScratch {
  coverage::Bitset fov;
  coverage::Bitset a;
  coverage::Bitset b;
  coverage::Bitset acc;
  std::vector<coverage::Bitset> sets;
  std::vector<float> tx, ty, tz;
  std::vector<uint8_t> occluded;
  std::vector<uint32_t> index;
};

// Wraps a CoverageEngine (which must outlive it). const => thread-safe (each
// thread passes its own scratch).
class CoverageObjective {
 public:
  explicit CoverageObjective(const coverage::CoverageEngine& engine, int k = 1);

  size_t points() const;
  int k() const { return k_; }
  const coverage::CoverageEngine& engine() const { return *engine_; }

  // out = engine.Visible(pose), bit for bit.
  void Visible(const geometry::Pose& world_T_camera, coverage::Bitset* out,
               ObjectiveScratch* scratch) const;
  // out = engine.Visible(pose) & candidates; occlusion rays only for points in
  // the FOV and in `candidates`.
  void VisibleWithin(const geometry::Pose& world_T_camera,
                     const coverage::Bitset& candidates, coverage::Bitset* out,
                     ObjectiveScratch* scratch) const;

  // Summary of fixed cameras' visible sets (null entries skipped).
  FixedCoverage MakeFixed(const std::vector<const coverage::Bitset*>& fixed) const;

  // Deficit of fixed + one camera at `world_T_camera` (paper eq. 3 for the add
  // step). Rays only for needy points in the camera's FOV.
  size_t UncoveredWith(const FixedCoverage& fixed, const geometry::Pose& world_T_camera,
                       ObjectiveScratch* scratch) const;

  // A move of one camera against the others (the final step): `missing` =
  // deficit with the camera at the pose; `visible` = its visible count,
  // computed only when missing == 0 (else 0).
  struct Move {
    size_t missing = 0;
    size_t visible = 0;
  };
  Move EvaluateMove(const FixedCoverage& others, const geometry::Pose& world_T_camera,
                    ObjectiveScratch* scratch) const;

  // Deficit of the cameras together (readjust step). For k = 1 each point is
  // ray-tested only until a camera sees it.
  size_t UncoveredJoint(const std::vector<geometry::Pose>& world_T_cameras,
                        ObjectiveScratch* scratch) const;

  // Exact visible sets (engine.VisibleMany).
  std::vector<coverage::Bitset> VisibleSets(
      const std::vector<geometry::Pose>& world_T_cameras) const;

 private:
  const coverage::CoverageEngine* engine_;
  int k_;
};

// Paper eq. 4: sum over points of n(P) = sum of the sets' popcounts.
uint64_t SumN(const std::vector<coverage::Bitset>& visible);
// Points with n(P) < k.
size_t UncoveredCount(const std::vector<coverage::Bitset>& visible, size_t points, int k);
// sum over points of max(0, k - n(P)); null entries skipped.
size_t CoverageDeficit(const std::vector<const coverage::Bitset*>& visible, size_t points,
                       int k);
size_t CoverageDeficit(const std::vector<coverage::Bitset>& visible, size_t points,
                       int k);

// Signed inward distance (m) of p_camera to the planes of `fov` (tolerance 0):
// the minimum over x - x_min, x_max - x, and the Euclidean distances to the four
// side planes |y| = tan_half_h x - margin_y, |z| = tan_half_v x - margin_z.
// Positive inside. `plane` (optional) receives which plane binds: 0 near, 1 far,
// 2 +y (left), 3 -y (right), 4 +z (top), 5 -z (bottom).
double InwardMargin(const geometry::FovLimits& fov, const Eigen::Vector3d& p_camera,
                    int* plane = nullptr);
const char* FovPlaneName(int plane);

// The robustness measure: for every point the k-th largest InwardMargin among
// the cameras that see it (visible[c] bit set), then the minimum over points.
// A point seen by fewer than k cameras contributes min(0, k-th largest margin
// over all cameras) (<= 0); with fewer than k cameras the result is -infinity.
// `demand` (empty, or one per point): the count each point needs instead of k
// (a plan's demand capped at what the candidates allow; 0 = the point is left
// out). Memory: the (point, camera) pairs of 1024 points at a time.
// How much extra mounting error the layout tolerates:
// metres, and degrees at the binding point's depth, atan(margin / x).
struct MarginReport {
  double min_margin_m = 0.0;
  double min_margin_deg = 0.0;  // atan(min_margin_m / depth) (0 when depth <= 0)
  size_t point = 0;             // binding ROI point
  int camera = -1;              // binding camera (-1 when no camera)
  int plane = -1;               // binding plane (InwardMargin)
  double depth_m = 0.0;         // x of the point in the binding camera
};
MarginReport MinMargin(const coverage::RoiSamples& roi, const geometry::FovLimits& fov,
                       const std::vector<geometry::Pose>& world_T_cameras,
                       const std::vector<coverage::Bitset>& visible, int k = 1,
                       std::span<const int> demand = {});

}  // namespace vantage::planning
