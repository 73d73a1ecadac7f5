#pragma once
// The default planning method ("setcover"): candidate states on a grid along the
// rails, each candidate's coverage set computed once (bitsets, occlusion
// included), then an exact set cover -- greedy for an upper bound, CBC's ILP with
// lazy rows for the optimum over the grid and a proven lower bound -- plus a
// lower bound that holds for the continuous problem (relaxed_bound.hpp), then
// optional continuous refinement (refine.hpp) and an exact re-check.
//
// Point mode covers the ROI points k times (k = scene.requirements.k unless
// overridden). Face mode covers (face position, direction) elements
// (coverage/face.hpp, paper 001 eqs. 6-8) with the same machinery. Elements no
// candidate can cover are "uncoverable": they are counted separately and the
// cover is solved over the rest (status kIncomplete when there are any).
//
// Deterministic: same scene, options and seed => the same layout, byte for byte
// in its file (nothing timing-dependent is stored in it), provided no time limit
// cut the ILP short (PlanSummary notes say when one did).

#include <cstdint>
#include <optional>
#include <string>

#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/face.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/planning/candidates.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/planning/refine.hpp"
#include "vantage/planning/relaxed_bound.hpp"
#include "vantage/planning/scale_planner.hpp"
#include "vantage/planning/set_cover.hpp"

namespace vantage::planning {

struct SetCoverPlanOptions {
  CandidateGridOptions grid;  // s 0.1 m, pitch 5 deg, yaw 5 deg
  // Face mode: nullopt = scene.requirements.face.enabled.
  std::optional<bool> face;
  double face_direction_step_rad = 0.0;  // 0 = scene.requirements.face.direction_step_rad
  coverage::FaceFovTest face_test = coverage::FaceFovTest::kFov3d;  // kHorizontal: the
                                                                    // paper's 2-D test
  // Face mode: only the directions a face-following quadrotor can serve, i.e.
  // its goal this far ahead of the face stays over the ROI (paper 001; 1.5 m is
  // its d_goal). 0 = every direction.
  double face_goal_distance_m = 1.5;
  int k = 0;          // 0 = scene.requirements.k
  uint64_t seed = 1;  // row sampling of the lazy ILP, CBC's seed, refinement
  // The grid selection's own budget (s; the StopToken may end it earlier):
  // the ILP in face mode, row generation (local search, ILP, bound) in point
  // mode.
  double ilp_time_limit_s = 60.0;
  // Point mode: row generation's options; k, seed, time limit and threads are
  // set from this struct.
  RowGenerationOptions selection;
  bool continuous_bound = true;
  // Cells of the continuous bound; steps of 0 take the grid's.
  StateCellOptions cells{0.0, 0.0, 0.0, false};
  // The relaxed ILP's budget (s): long enough for the seed lab's bound to
  // settle, short enough for the whole default plan to meet its time target
  // there (docs/performance.md).
  double bound_time_limit_s = 3.0;
  // Point mode: above this many candidates the continuous bound starts from
  // cells twice the grid's steps (its first round computes every cell's set).
  size_t coarse_bound_candidates = 100'000;
  bool refine = true;                 // RefineLayout (point mode, full coverage only)
  RefineOptions refine_options;       // its seed and threads are set from this struct
  double refine_time_limit_s = 10.0;  // the refinement's own budget (s); a stopped
                                      // refinement keeps its best feasible layout
  int threads = 0;                    // TBB threads for face sets and bound sets, 0 = all
  // Memory the plan may use (bytes; 0 = no limit). The planner estimates what
  // it needs before allocating and throws MemoryLimitError (saying what it
  // needs and which option to change) when that does not fit; row generation
  // thins its rows to stay inside.
  size_t memory_limit_bytes = 0;
  std::string validate() const;  // empty = OK
};

// `engine` must be MakeEngine(scene) (its ROI, reduced FOV and occluder are the
// exact model). Returns the plan; never throws on algorithm outcomes (stops,
// time limits, uncoverable elements are statuses and notes). Throws
// std::invalid_argument when options.validate() fails or the scene has no rails;
// MemoryLimitError when the plan cannot fit options.memory_limit_bytes.
// Progress phases: "candidates", "greedy", "ilp", "bound-sets", "bound",
// "refine", "check". `checkpoint` gets every new best cover of the grid
// selection as a layout (full over the coverable elements, not yet refined).
PlanSummary PlanSetCover(const geometry::Scene& scene,
                         const coverage::CoverageEngine& engine,
                         const SetCoverPlanOptions& options, const StopToken& stop,
                         const ProgressSink& progress = {},
                         const LayoutSink& checkpoint = {});

}  // namespace vantage::planning
