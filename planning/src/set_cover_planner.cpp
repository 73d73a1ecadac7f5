#include "vantage/planning/set_cover_planner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "run_helpers.hpp"
#include "vantage/coverage/report.hpp"
#include "vantage/geometry/format.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/planning/continuous_bound.hpp"
#include "vantage/planning/objectives.hpp"
#include "vantage/planning/scale_planner.hpp"

namespace vantage::planning {
namespace {

using detail::SecondsSince;
using geometry::Fixed;

using Clock = std::chrono::steady_clock;
using coverage::Bitset;

// Per-element coverage counts of `sets`, saturating at 2^31.
std::vector<int> Counts(const std::vector<Bitset>& sets, size_t n) {
  std::vector<int> count(n, 0);
  for (const Bitset& s : sets)
    for (size_t e : s.Indices()) ++count[e];
  return count;
}

// What the grid selection hands to the rest of the plan.
struct Selection {
  std::vector<int> chosen;  // candidate indices, ascending
  int lower_bound = 0;      // proven over the grid
  size_t uncoverable = 0;   // required elements no candidate covers (or not k times)
  bool stopped = false;
  std::vector<int> demand;             // per element: what the cover must meet
  std::vector<size_t> final_rows;      // dense mode: the ILP's last rows (a bound hint)
  std::vector<uint32_t> bound_points;  // point mode: their ids in the ROI
  std::vector<int> bound_demand;       // their demand (dense mode: `demand`)
  std::vector<std::string> notes;
  size_t peak_bytes = 0;  // estimate of the selection's peak memory
  // Point mode: the final bound of the selection's restricted problem, still
  // to run (null: none needed); lower_bound is the bound before it.
  FinalBoundJob final_bound;
  std::string bound_method;  // how lower_bound was proven ("trivial": not at all)
  int Demand(size_t e) const { return demand[e]; }
};

// What a plan holds besides the selection: the ROI (SoA floats and grid
// indices, the engine's copy), the candidates and their poses, per-point
// counters of the checks and the libraries' baseline.
size_t FixedPlanMemory(const coverage::RoiSamples& roi, size_t candidates) {
  constexpr size_t kBaseline = size_t{48} << 20;
  if (candidates > (std::numeric_limits<size_t>::max() >> 10))
    return std::numeric_limits<size_t>::max();
  return kBaseline + roi.padded_size() * 3 * sizeof(float) +
         roi.size() * (sizeof(Eigen::Vector3i) + 16) +
         candidates * (sizeof(Candidate) + sizeof(geometry::Pose));
}

PlanSummary StoppedBeforeCover(PlanSummary& summary, Clock::time_point t0) {
  summary.status = PlanSummary::Status::kStopped;
  summary.uncovered = summary.elements;
  summary.notes.push_back("stopped while computing candidate sets: no layout yet");
  summary.seconds = SecondsSince(t0);
  return summary;
}

template <typename Sink>
Selection SelectDense(const SetCoverProblem& problem, const SetCoverPlanOptions& options,
                      const StopToken& stop, const ProgressSink& report,
                      const Sink& checkpoint) {
  Selection sel;
  const CoverDemand demand = ComputeDemand(problem);
  sel.uncoverable = demand.uncoverable + demand.short_of_k;
  SetCoverOptions cover;
  cover.seed = options.seed;
  cover.time_limit_s = options.ilp_time_limit_s;
  const CoverSink on_cover = [&](const std::vector<int>& chosen) { checkpoint(chosen); };
  const SetCoverResult result = SolveSetCover(problem, cover, &stop, report, on_cover);
  sel.chosen = result.chosen;
  sel.lower_bound = result.lower_bound;
  sel.stopped = result.status == SetCoverResult::Status::kStopped;
  sel.demand = demand.demand;
  sel.bound_demand = demand.demand;
  sel.final_rows = result.final_rows;
  if (result.time_limited)
    sel.notes.push_back(
        "the grid ILP hit its time limit (" + Fixed(options.ilp_time_limit_s, 1) +
        " s): the count may not be the grid optimum and a rerun may differ");
  return sel;
}

// A bound on a thread of its own. Join() rethrows what it threw; leaving
// scope with it still running (an exception, an early return) sets `abandon`,
// which the bound polls, and joins it, so the way out does not wait out the
// bound's budget.
class BoundThread {
 public:
  explicit BoundThread(std::atomic<bool>* abandon) : abandon_(abandon) {}
  BoundThread(const BoundThread&) = delete;
  BoundThread& operator=(const BoundThread&) = delete;
  ~BoundThread() {
    if (!thread_.joinable()) return;
    abandon_->store(true);
    thread_.join();
  }
  template <typename F>
  void Start(F f) {
    started_ = true;
    thread_ = std::thread([this, f = std::move(f)] {
      try {
        f();
      } catch (...) {
        error_ = std::current_exception();
      }
    });
  }
  bool started() const { return started_; }
  bool running() const { return thread_.joinable(); }
  void Join() {
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::atomic<bool>* abandon_;
  std::thread thread_;
  std::exception_ptr error_;
  bool started_ = false;
};

template <typename Sink, typename RowsSink>
Selection SelectRows(const coverage::CoverageEngine& engine,
                     const std::vector<geometry::Pose>& poses, int k,
                     const SetCoverPlanOptions& options, const StopToken& stop,
                     const ProgressSink& report, const Sink& checkpoint,
                     const RowsSink& on_first_rows) {
  RowGenerationOptions rg = options.selection;
  if (options.memory_limit_bytes > 0) {
    const size_t fixed = FixedPlanMemory(engine.roi(), poses.size());
    rg.memory_limit_bytes = options.memory_limit_bytes > fixed
                                ? options.memory_limit_bytes - fixed
                                : size_t{1};
  }
  rg.k = k;
  rg.seed = options.seed;
  rg.time_limit_s = options.ilp_time_limit_s;
  rg.threads = options.threads;
  rg.defer_final_bound = true;
  rg.on_first_rows = on_first_rows;
  RowGenerationResult r = SelectByRowGeneration(
      engine, poses, rg, stop, report,
      [&](const std::vector<uint32_t>& chosen) { checkpoint(chosen); });
  Selection sel;
  sel.chosen.assign(r.chosen.begin(), r.chosen.end());
  sel.lower_bound = r.lower_bound;
  sel.uncoverable = r.uncoverable + r.short_of_k;
  sel.stopped = r.stopped || !r.full;
  sel.demand.assign(engine.roi().size(), k);
  for (size_t i = 0; i < r.rows.size(); ++i) sel.demand[r.rows[i]] = r.row_demand[i];
  sel.bound_points = r.rows;
  sel.peak_bytes = r.peak_bytes;
  sel.bound_demand = r.row_demand;
  sel.final_bound = std::move(r.final_bound);
  sel.bound_method = r.bound_method.empty() ? "trivial" : r.bound_method;
  std::ostringstream os;
  os << "grid selection by row generation: " << r.rows.size() << " of "
     << engine.roi().size() << " points as rows after " << r.rounds << " rounds, "
     << r.nnz << " nonzeros over " << poses.size() << " candidates; reductions removed "
     << r.rows_reduced << " rows and " << r.columns_reduced << " candidates, forced "
     << r.columns_forced << "; memory estimate " << (r.peak_bytes >> 20) << " MiB, "
     << Fixed(r.seconds, 1) << " s";
  sel.notes.push_back(os.str());
  if (r.time_limited)
    sel.notes.push_back(
        "the grid selection hit its time limit (" + Fixed(options.ilp_time_limit_s, 1) +
        " s): the count may not be the grid optimum and a rerun may differ");
  return sel;
}

}  // namespace

std::string SetCoverPlanOptions::validate() const {
  if (std::string e = grid.validate(); !e.empty()) return e;
  if (std::string e = selection.validate(); !e.empty()) return "selection: " + e;
  if (!(refine_time_limit_s > 0.0)) return "refine time limit must be positive";
  if (face_direction_step_rad < 0.0 || !std::isfinite(face_direction_step_rad))
    return "face direction step must be >= 0 (0 = the scene's)";
  if (face_goal_distance_m < 0.0 || !std::isfinite(face_goal_distance_m))
    return "face goal distance must be >= 0 m (0 = every direction)";
  if (k < 0) return "k must be >= 0 (0 = the scene's)";
  if (!(ilp_time_limit_s > 0.0)) return "ILP time limit must be positive";
  if (!(bound_time_limit_s > 0.0)) return "bound time limit must be positive";
  for (double v : {cells.s_step_m, cells.pitch_step_rad, cells.yaw_step_rad})
    if (v < 0.0 || !std::isfinite(v)) return "cell steps must be >= 0 (0 = the grid's)";
  if (threads < 0) return "threads must be >= 0";
  if (refine)
    if (std::string e = refine_options.validate(); !e.empty()) return "refine: " + e;
  return {};
}

PlanSummary PlanSetCover(const geometry::Scene& scene,
                         const coverage::CoverageEngine& engine,
                         const SetCoverPlanOptions& options, const StopToken& stop,
                         const ProgressSink& progress, const LayoutSink& checkpoint) {
  if (std::string e = options.validate(); !e.empty())
    throw std::invalid_argument("setcover options: " + e);
  if (scene.rails.empty())
    throw std::invalid_argument("setcover: the scene has no rails");
  const auto t0 = Clock::now();
  PlanSummary summary;
  summary.method = "setcover";
  const int k = options.k > 0 ? options.k : std::max(1, scene.requirements.k);
  const bool face = options.face.value_or(scene.requirements.face.enabled);
  const bool horizontal = face && options.face_test == coverage::FaceFovTest::kHorizontal;
  const coverage::RoiSamples& roi = engine.roi();
  const geometry::FovLimits& fov = engine.fov();

  // Progress: the best cover and bounds known so far, whatever the phase.
  int best_cameras = 0;
  int best_bound = 0;
  size_t best_uncovered = 0;
  auto report = [&](const Progress& e) {
    if (!progress) return;
    Progress p = e;
    if (e.phase == "greedy" || e.phase == "ilp" || e.phase == "selection" ||
        e.phase == "search" || e.phase == "reduce" || e.phase == "grid-bound") {
      best_cameras = e.cameras;
      best_bound = std::max(best_bound, e.lower_bound);
    }
    p.cameras = best_cameras;
    p.lower_bound = std::max(best_bound, e.phase == "bound" ? e.lower_bound : 0);
    p.uncovered = best_uncovered;
    p.elapsed_s = SecondsSince(t0);
    progress(p);
  };
  auto phase = [&](const char* name) {
    Progress p;
    p.phase = name;
    report(p);
  };

  // 1. Candidates and their sets.
  CandidateGridOptions grid = options.grid;
  if (horizontal) grid.single_pitch = true;  // the 2-D face test ignores pitch
  const size_t fixed_bytes = FixedPlanMemory(roi, CountCandidates(scene, grid));
  if (options.memory_limit_bytes > 0 && fixed_bytes > options.memory_limit_bytes)
    throw MemoryLimitError(
        "the ROI (" + std::to_string(roi.size()) + " points) and the candidate grid (" +
        std::to_string(CountCandidates(scene, grid)) + " candidates) need about " +
        std::to_string(fixed_bytes >> 20) + " MiB, over the memory limit of " +
        std::to_string(options.memory_limit_bytes >> 20) +
        " MiB: raise --memory-limit or coarsen the candidate grid (--s-step, --yaw-step, "
        "--pitch-step)");
  const std::vector<Candidate> candidates = MakeCandidates(scene, grid);
  const std::vector<geometry::Pose> poses = CandidatePoses(scene, candidates);
  coverage::FaceElements faces;
  const double face_step = options.face_direction_step_rad > 0.0
                               ? options.face_direction_step_rad
                               : scene.requirements.face.direction_step_rad;
  const double face_angle = scene.requirements.face.max_angle_rad;
  if (face)
    faces = coverage::MakeFaceElements(roi, face_step, scene.requirements.face.height_m);
  const size_t num_elements = face ? faces.size() : roi.size();
  summary.elements = num_elements;
  best_uncovered = num_elements;

  SetCoverProblem problem;
  problem.num_elements = num_elements;
  problem.k = k;
  size_t required = num_elements;
  if (face && options.face_goal_distance_m > 0.0) {
    problem.required =
        coverage::TrackableFaceElements(faces, roi, options.face_goal_distance_m);
    required = problem.required.Count();
    summary.elements = required;
    summary.notes.push_back(std::to_string(required) + " of " +
                            std::to_string(num_elements) +
                            " face elements are required: the quadrotor's goal " +
                            Fixed(options.face_goal_distance_m, 2) +
                            " m ahead of the face stays over the ROI");
  }
  // 2. Selection on the grid: every candidate's set, greedy and the exact ILP
  // (face mode: dense sets), or row generation over sparse restricted sets
  // (point mode: scales with what cameras see, not with the room).
  auto checkpoint_cover = [&](const auto& chosen) {
    if (!checkpoint) return;
    Layout partial = LayoutFromCandidates(scene, candidates,
                                          std::vector<int>(chosen.begin(), chosen.end()));
    partial.metadata.method = "setcover";
    partial.metadata.seed = options.seed;
    partial.metadata.notes = "checkpoint: grid selection in progress";
    checkpoint(partial);
  };
  // 3. Bounds (they never change the layout): the final LP/Lagrangian bound
  // of the selection's restricted problem (point mode) and the continuous
  // bound. In point mode the continuous bound starts on a thread of its own
  // as soon as the selection has its first rows (a bound over a subset of the
  // points holds for all), and the final grid bound runs on another next to
  // the refinement. The threads write only their own fields of `bounds`,
  // merged after the joins, and never call the progress sink (whose contract
  // is the calling thread).
  struct Bounds {
    int grid = 0;
    std::string grid_method;
    double grid_seconds = 0.0;
    bool grid_time_limited = false;
    bool ran_grid = false;
    int continuous = 0;
    std::vector<std::string> notes;  // the continuous bound's
  } bounds;
  // Set when this function leaves with bound threads still running (an
  // exception, an early return): they stop at once instead of using up their
  // budgets before the way out can join them.
  std::atomic<bool> abandon_bounds{false};
  auto bounds_should_stop = [&] {
    return stop.stop_requested() || abandon_bounds.load();
  };
  const bool continuous = options.continuous_bound && scene.surfaces.empty();
  // Mounting surfaces: the continuous bound's state cells cover the rails only,
  // so it would not bound the problem.
  if (options.continuous_bound && !scene.surfaces.empty())
    summary.notes.push_back(
        "continuous bound skipped: it covers rail states only and the scene has "
        "mounting surfaces (the grid's ILP bound still holds for the grid)");
  ContinuousBoundOptions bo;
  bo.cells = options.cells;
  if (bo.cells.s_step_m <= 0.0) bo.cells.s_step_m = options.grid.s_step_m;
  if (bo.cells.pitch_step_rad <= 0.0)
    bo.cells.pitch_step_rad = options.grid.pitch_step_rad;
  if (bo.cells.yaw_step_rad <= 0.0) bo.cells.yaw_step_rad = options.grid.yaw_step_rad;
  if (horizontal) bo.cells.single_pitch = true;
  bo.cover.seed = options.seed;
  bo.cover.time_limit_s = options.bound_time_limit_s;
  bo.threads = options.threads;
  size_t continuous_bytes = 0;  // the continuous bound's peak estimate
  // Point mode: sparse relaxed sets over the rows (point ids), refined where
  // the relaxed cover needs it. known_cover: a full cover's size (0: none yet).
  auto point_continuous_bound = [&](const std::vector<uint32_t>& rows,
                                    const std::vector<int>& demand, int known_cover) {
    AdaptiveBoundOptions ao;
    ao.s_step_m = bo.cells.s_step_m;
    ao.pitch_step_rad = bo.cells.pitch_step_rad;
    ao.yaw_step_rad = bo.cells.yaw_step_rad;
    if (candidates.size() > options.coarse_bound_candidates) {
      // Big rooms: cells twice the grid's steps keep the first round short.
      ao.s_step_m *= 2.0;
      ao.pitch_step_rad *= 2.0;
      ao.yaw_step_rad *= 2.0;
    }
    ao.time_limit_s = options.bound_time_limit_s;
    ao.known_upper_bound = known_cover;
    ao.threads = options.threads;
    const ContinuousBoundResult cb = ComputeAdaptiveContinuousBound(
        scene, fov, roi, rows, demand, ao, bounds_should_stop);
    continuous_bytes = cb.peak_bytes;
    if (!cb.valid) return;
    bounds.continuous = cb.bound;
    bounds.notes.push_back("continuous bound over " + std::to_string(cb.cells) +
                           " state cells (" + std::to_string(cb.refinements) +
                           " refinements, " + std::to_string(cb.initial_cells) +
                           " at first) and " + std::to_string(rows.size()) +
                           " of the selection's rows");
  };
  // Threads for the bounds only where the plan may use more than one
  // (--threads 1 means one; a one-core machine gains nothing). Each is
  // declared after everything its thread uses, so it is joined first on the
  // way out.
  const int plan_threads = options.threads > 0
                               ? options.threads
                               : static_cast<int>(std::thread::hardware_concurrency());
  const bool bound_threads = plan_threads > 1;
  BoundThread continuous_thread(&abandon_bounds);  // started next to the selection
  // Next to the selection only when the memory limit leaves room for both:
  // the relaxed sets can take as much as the selection's rows again (measured:
  // 1.6 x on the 10 x 10 room, 0.14 x on the hall), so the limit must be at
  // least 4 x what the selection needs so far; otherwise after it.
  auto on_first_rows = [&](const std::vector<uint32_t>& rows,
                           const std::vector<int>& demand, size_t selection_bytes) {
    if (!continuous || !bound_threads || continuous_thread.started() ||
        stop.stop_requested())
      return;
    if (options.memory_limit_bytes > 0 &&
        options.memory_limit_bytes / 4 < fixed_bytes + selection_bytes)
      return;
    continuous_thread.Start(
        [&, rows, demand] { point_continuous_bound(rows, demand, 0); });
  };

  Selection sel;
  if (face) {
    problem.columns =
        CandidateFaceVisibility(faces, poses, fov, face_angle, engine.occluder(),
                                options.face_test, options.threads, &stop, report);
    if (problem.columns.size() < candidates.size())
      return StoppedBeforeCover(summary, t0);
    sel = SelectDense(problem, options, stop, report, checkpoint_cover);
  } else {
    sel = SelectRows(engine, poses, k, options, stop, report, checkpoint_cover,
                     on_first_rows);
    if (sel.chosen.empty() && sel.stopped) return StoppedBeforeCover(summary, t0);
  }
  summary.uncoverable = sel.uncoverable;
  summary.memory_estimate_bytes = fixed_bytes + sel.peak_bytes;
  for (std::string& note : sel.notes) summary.notes.push_back(std::move(note));
  Layout layout = LayoutFromCandidates(scene, candidates, sel.chosen);
  summary.cameras = static_cast<int>(sel.chosen.size());
  summary.lower_bound = sel.lower_bound;
  best_cameras = summary.cameras;
  best_bound = sel.lower_bound;
  best_uncovered = 0;
  bool stopped = sel.stopped;
  bounds.grid = sel.lower_bound;
  bounds.grid_method = sel.bound_method;

  // Face mode: the continuous bound now, on this thread.
  if (face && continuous && !stop.stop_requested()) {
    phase("bound");
    BoundElements be;
    be.faces = &faces;
    be.face_max_angle_rad = face_angle;
    be.face_test = options.face_test;
    bo.known_upper_bound = summary.cameras;
    // The rows that pinned down the grid optimum are good rows for the
    // relaxed cover too (same elements, larger sets).
    bo.cover.row_hint = sel.final_rows;
    const ContinuousBound cb =
        ComputeContinuousBound(scene, fov, be, sel.bound_demand, bo, &stop, report);
    if (cb.valid) {
      bounds.continuous = cb.bound;
      bounds.notes.push_back(
          "continuous bound over " + std::to_string(cb.cells) +
          " state cells (radii <= " + Fixed(geometry::RadToDeg(cb.max_rotation_rad), 2) +
          " deg, " + Fixed(cb.max_translation_m, 3) + " m); relaxed cover " +
          std::to_string(cb.relaxed_cover) + (cb.ilp_optimal ? " (optimal)" : ""));
    }
  }
  // Point mode, not started next to the selection (memory, or no first
  // round): on the final rows, after the final grid bound (whose restricted
  // problem is freed by then).
  const bool continuous_late = !face && continuous && !continuous_thread.started() &&
                               !stop.stop_requested() && !sel.bound_points.empty();
  auto run_grid_bound = [&] {
    const auto start = Clock::now();
    const FinalBoundResult b = sel.final_bound(bounds_should_stop);
    bounds.ran_grid = true;
    bounds.grid_seconds = SecondsSince(start);
    bounds.grid_time_limited = b.time_limited;
    if (b.lower_bound > bounds.grid) {
      bounds.grid = b.lower_bound;
      bounds.grid_method = b.method;
    }
    sel.final_bound = nullptr;  // frees the restricted problem
  };
  auto run_late_bounds = [&] {
    if (sel.final_bound && !bounds_should_stop()) run_grid_bound();
    if (continuous_late && !bounds_should_stop())
      point_continuous_bound(sel.bound_points, sel.bound_demand, summary.cameras);
  };

  // 4. Refinement (point mode, everything coverable, a full cover; not beyond
  // the joint phase's camera cap, where only the per-camera final step would
  // run, at a cost that grows with cameras x points).
  const bool refine_fits = layout.cameras.size() <=
                           static_cast<size_t>(options.refine_options.max_joint_cameras);
  if (!face && options.refine && !refine_fits)
    summary.notes.push_back(
        "refinement skipped: " + std::to_string(layout.cameras.size()) + " cameras > " +
        std::to_string(options.refine_options.max_joint_cameras));
  const bool refine = !face && options.refine && refine_fits &&
                      summary.uncoverable == 0 && !stop.stop_requested() &&
                      !layout.cameras.empty();
  const bool late_bounds =
      (sel.final_bound != nullptr || continuous_late) && !stop.stop_requested();
  // The bounds after the selection: declared after `sel` and the lambdas it
  // runs, so that it is joined before they go.
  BoundThread grid_thread(&abandon_bounds);
  if (late_bounds) {
    phase("bound");
    if (refine && bound_threads)
      grid_thread.Start(run_late_bounds);
    else
      run_late_bounds();
  }
  if (refine) {
    phase("refine");
    RefineOptions ro = options.refine_options;
    ro.seed = options.seed;
    ro.threads = options.threads;
    // Next to a bound's thread: one thread fewer (the result does not depend
    // on the thread count, refine.hpp).
    if (grid_thread.running() || continuous_thread.running())
      ro.threads = std::max(1, plan_threads - 1);
    // RefineLayout keeps the scene's k: hand it the k this plan is for.
    geometry::Scene scene_k = scene;
    scene_k.requirements.k = k;
    // Its own budget: on big layouts every evaluation re-checks many cameras.
    const StopToken refine_stop(
        stop,
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(options.refine_time_limit_s)));
    const PlanSummary refined =
        RefineLayout(scene_k, engine, layout, ro, refine_stop, report);
    if (refined.uncovered == 0 &&
        refined.layout.cameras.size() == layout.cameras.size() &&
        (refined.status == PlanSummary::Status::kComplete ||
         refined.status == PlanSummary::Status::kStopped))
      layout = refined.layout;
  }
  if (stop.stop_requested()) stopped = true;

  // 5. Exact re-check of what will be written.
  phase("check");
  const std::vector<geometry::Pose> layout_poses = layout.Poses();
  std::vector<Bitset> visible;
  if (face) {
    for (const geometry::Pose& pose : layout_poses)
      visible.push_back(coverage::FaceVisible(faces, pose, fov, face_angle,
                                              engine.occluder(), options.face_test));
  } else {
    visible = engine.VisibleMany(layout_poses);
  }
  const std::vector<int> n = Counts(visible, num_elements);
  summary.uncovered = 0;
  for (size_t e = 0; e < num_elements; ++e)
    if (n[e] < sel.Demand(e)) ++summary.uncovered;
  summary.sum_n = SumN(visible);
  if (!face && !visible.empty()) {
    // Against the demand the plan met (k capped at what the candidates allow).
    const MarginReport margin = MinMargin(roi, fov, layout_poses, visible, k, sel.demand);
    summary.min_margin_m = margin.min_margin_m;
    summary.min_margin_deg = margin.min_margin_deg;
  }

  // The bounds, joined here when they ran on threads of their own.
  if (grid_thread.running() || continuous_thread.running()) phase("bound");
  grid_thread.Join();
  continuous_thread.Join();
  if (stop.stop_requested()) stopped = true;
  summary.lower_bound = std::max(summary.lower_bound, bounds.grid);
  if (!face)
    summary.notes.push_back(
        "grid bound " + std::to_string(bounds.grid) + " (" + bounds.grid_method +
        (bounds.ran_grid ? "; the final bound of the restricted problem took " +
                               Fixed(bounds.grid_seconds, 1) + " s" +
                               (bounds.grid_time_limited ? ", time-limited" : "")
                         : std::string()) +
        ")");
  if (bounds.continuous > 0) {
    summary.continuous_lower_bound = bounds.continuous;
    // Grid layouts are continuous layouts: the bound holds for the grid too.
    summary.lower_bound = std::max(summary.lower_bound, bounds.continuous);
  }
  for (std::string& note : bounds.notes) summary.notes.push_back(std::move(note));
  summary.optimal_for_grid = summary.lower_bound >= summary.cameras;
  // Next to the selection, the relaxed sets add to its peak; after it, they
  // replace it.
  summary.memory_estimate_bytes =
      continuous_thread.started()
          ? summary.memory_estimate_bytes + continuous_bytes
          : std::max(summary.memory_estimate_bytes, fixed_bytes + continuous_bytes);

  layout.metadata.method = "setcover";
  layout.metadata.seed = options.seed;
  if (summary.continuous_lower_bound > 0)
    layout.metadata.lower_bound = summary.continuous_lower_bound;
  layout.metadata.stats["grid_lower_bound"] = summary.lower_bound;
  layout.metadata.stats["candidates"] = static_cast<double>(candidates.size());
  layout.metadata.stats["elements"] = static_cast<double>(num_elements);
  layout.metadata.stats["uncoverable"] = static_cast<double>(summary.uncoverable);
  layout.metadata.stats["sum_n"] = static_cast<double>(summary.sum_n);
  if (!face) layout.metadata.stats["min_margin_m"] = summary.min_margin_m;
  if (face)
    layout.metadata.notes = "face coverage, direction step " +
                            Fixed(geometry::RadToDeg(face_step), 3) + " deg, " +
                            (horizontal ? "horizontal" : "3-D") + " FOV test";
  summary.layout = std::move(layout);

  if (summary.uncovered > 0) {
    // The selection covers every demand by construction; a refinement that lost
    // coverage is rejected above, so this is a bug worth saying out loud.
    summary.notes.push_back("re-check found " + std::to_string(summary.uncovered) +
                            " coverable elements uncovered");
    summary.status = PlanSummary::Status::kIncomplete;
  } else if (stopped) {
    summary.status = PlanSummary::Status::kStopped;
  } else if (summary.uncoverable > 0) {
    summary.status = PlanSummary::Status::kIncomplete;
  } else {
    summary.status = PlanSummary::Status::kComplete;
  }
  if (summary.uncoverable > 0)
    summary.notes.push_back(
        std::to_string(summary.uncoverable) + " of " + std::to_string(required) +
        (face ? " face elements" : " points") + " cannot be covered " +
        (k > 1 ? "k times " : "") + "from any candidate; coverage is over the other " +
        std::to_string(required - summary.uncoverable));
  summary.seconds = SecondsSince(t0);
  return summary;
}

}  // namespace vantage::planning
