#pragma once
// Continuous refinement of a full-coverage layout (e.g. the set-cover selection
// or the paper's result): the rail cameras move inside their readjust boxes
// (+-readjust_s_m, +-readjust_pitch, +-readjust_yaw around their input states,
// truncated to the limits; objectives.hpp) to
//   kSumN:      maximise sum n(P) (paper eq. 4) keeping every point at n >= k;
//   kMinMargin: maximise the robustness margin (MinMargin in objectives.hpp): the
//               smallest distance by which the points sit inside the reduced FOV
//               of a camera that sees them, i.e. how much extra mounting error the
//               layout tolerates.
// NLopt (derivative-free, local) optimises a smoothed surrogate over all moving
// cameras at once:
//   kSumN:      sum_c sum_P sigma(m_c(P) / w) - coverage_weight * sum_P
//               (1 - sigma(M(P) / w_c)), with m_c(P) the signed inward distance
//               (m) of P to camera c's FOV planes (occluded: -inf), M(P) its k-th
//               largest over cameras, sigma(t) = (1 + t / sqrt(1 + t^2)) / 2,
//               w = sigmoid_width_m and w_c = coverage_width_m (the second sum
//               is a smoothed uncovered count); both sigmoids are rescaled to
//               reach 0 at m = -cutoff_widths * w (see cutoff_widths);
//   kMinMargin: the soft minimum -t log sum_P exp(-M(P) / t), t = margin_softness_m.
// Every evaluation is also checked on the exact model (CoverageEngine rule); the
// result is the best exactly-feasible point seen, and a change is accepted only if
// it keeps zero uncovered points and strictly improves the exact objective. For
// kSumN the paper's final step (paper_pso.hpp) then runs from the refined layout.
// Rail cameras move within their own rail's bounds. Surface cameras move too:
// (u, v) within +-readjust_s_m of their input and inside the surface's polygon
// (a point outside goes to the nearest boundary point), pitch and yaw within
// +-readjust and the surface's bounds; the paper's final step after NLopt moves
// only the rail cameras. Free-standing cameras stay fixed and count for coverage.
// Deterministic: same input and options => the same layout (NLopt's local
// algorithms are deterministic; sums are taken in a fixed order).

#include <cstdint>
#include <string>

#include "vantage/coverage/engine.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/layout/layout.hpp"
#include "vantage/planning/paper_pso.hpp"
#include "vantage/planning/planner.hpp"

namespace vantage::planning {

struct RefineOptions {
  enum class Objective { kSumN, kMinMargin };
  Objective objective = Objective::kSumN;
  // NLopt local derivative-free algorithm: "sbplx" (LN_SBPLX), "bobyqa"
  // (LN_BOBYQA), "neldermead" (LN_NELDERMEAD), "cobyla" (LN_COBYLA), or "auto":
  // bobyqa for kSumN, sbplx for kMinMargin (the best on the seed lab,
  // docs/performance.md).
  std::string algorithm = "auto";
  int max_evaluations = 600;  // NLopt objective evaluations
  // The joint NLopt phase runs only up to this many movable cameras (its
  // state grows with the square of 3 x cameras); above, the final step alone.
  int max_joint_cameras = 1000;
  // Initial step as a fraction of each box width; 0 = auto: 0.01 for kSumN (a
  // PSO result sits on the edge of feasibility: only small joint moves keep
  // every point), 0.25 for kMinMargin.
  double initial_step = 0.0;
  double sigmoid_width_m = 0.05;     // w of the kSumN surrogate, m
  double coverage_weight = 200.0;    // weight of the kSumN coverage penalty
  double coverage_width_m = 0.001;   // w_c of the kSumN coverage penalty, m
  double margin_softness_m = 0.005;  // t of the kMinMargin soft minimum, m
  // kSumN: a camera-point margin at or below -cutoff_widths * sigmoid_width_m
  // (default 20 widths, 1 m) adds exactly nothing to the surrogate (its
  // sigmoid is rescaled to reach 0 there; sigma(-20) is 6e-4 unscaled), so each
  // camera skips the point tiles it cannot bring within that distance
  // (refine_surrogate.hpp). > 0; +inf = the unscaled sigmoid, no skipping.
  double cutoff_widths = 20.0;
  // The paper's final step after NLopt; default on for kSumN. For kMinMargin it
  // would trade margin for sum n, so it is skipped there unless forced.
  bool final_step = true;
  bool final_step_for_margin = false;
  FinalStepOptions final;  // its threads and log_path are ignored (see below)
  uint64_t seed = 1;       // of the final step's PSO calls
  int threads = 0;         // TBB threads, 0 = all
  std::string log_path;    // JSON lines (NLopt phase + final-step PSO calls);
                           // truncated at the start; empty = none
  std::string validate() const;
};

// Refines `full_coverage_layout` (see above). If it leaves points uncovered the
// layout is returned unchanged with status kIncomplete. Otherwise kComplete (or
// kStopped when `stop` fired: the best exactly-feasible layout so far) with
// uncovered == 0 re-checked by engine.VisibleMany, the exact objective never
// below the input's (sum_n for kSumN, min_margin_m for kMinMargin), and
// min_margin_m = MinMargin of the result. Throws
// std::invalid_argument when options.validate() fails or a rail id is unknown.
PlanSummary RefineLayout(const geometry::Scene& scene,
                         const coverage::CoverageEngine& engine,
                         const Layout& full_coverage_layout, const RefineOptions& options,
                         const StopToken& stop, const ProgressSink& progress = {});

}  // namespace vantage::planning
