#include "vantage/planning/refine.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <sstream>
#include <stdexcept>

#include "paper_pso_detail.hpp"
#include "refine_surrogate.hpp"
#include "run_helpers.hpp"
#include "vantage/coverage/report.hpp"
#include "vantage/geometry/format.hpp"
#include "vantage/planning/objectives.hpp"

namespace vantage::planning {

using detail::InArena;
using geometry::Fixed;

using coverage::Bitset;
using Clock = std::chrono::steady_clock;

namespace {

bool AlgorithmFromName(const std::string& name, bool sum_mode, nlopt::algorithm* out) {
  if (name == "auto")
    *out = sum_mode ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX;
  else if (name == "sbplx")
    *out = nlopt::LN_SBPLX;
  else if (name == "bobyqa")
    *out = nlopt::LN_BOBYQA;
  else if (name == "neldermead")
    *out = nlopt::LN_NELDERMEAD;
  else if (name == "cobyla")
    *out = nlopt::LN_COBYLA;
  else
    return false;
  return true;
}

// The exact objective of a state: feasible (nothing uncovered) and its value
// (sum n, or the min margin).
struct Exact {
  bool feasible = false;
  uint64_t sum_n = 0;
  double margin = -std::numeric_limits<double>::infinity();
};

// A surface camera the refinement moves: (u, v) within +-readjust_s_m of its
// input and inside the polygon (a point outside is moved to the nearest point
// of the boundary), pitch and yaw offset within +-readjust of the input and
// inside the surface's bounds. Box index 0 = u, 1 = v, 2 = pitch, 3 = yaw.
struct SurfaceMover {
  size_t camera = 0;  // index into the layout
  const geometry::Surface* surface = nullptr;
  geometry::SurfaceState initial;
  std::array<double, 4> lo{}, hi{};

  geometry::SurfaceState At(const double* unit) const {
    double v[4];
    for (int d = 0; d < 4; ++d)
      v[d] = std::clamp(lo[d] + unit[d] * (hi[d] - lo[d]), lo[d], hi[d]);
    Eigen::Vector2d q(v[0], v[1]);
    if (!surface->Contains(q.x(), q.y(), 0.0)) q = NearestOnBoundary(q);
    return {q.x(), q.y(), v[2], v[3]};
  }
  Eigen::Vector2d NearestOnBoundary(const Eigen::Vector2d& p) const {
    const auto& poly = surface->polygon_uv();
    Eigen::Vector2d best = poly.front();
    double best_d = INFINITY;
    for (size_t i = 0, n = poly.size(); i < n; ++i) {
      const Eigen::Vector2d a = poly[i], d = poly[(i + 1) % n] - a;
      const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      const Eigen::Vector2d c = a + t * d;
      if ((c - p).norm() < best_d) {
        best_d = (c - p).norm();
        best = c;
      }
    }
    return best;
  }
};

SurfaceMover MakeSurfaceMover(size_t camera, const geometry::Surface& surface,
                              const geometry::StateBounds& b,
                              const geometry::SurfaceState& s) {
  SurfaceMover m;
  m.camera = camera;
  m.surface = &surface;
  m.initial = s;
  const double c[4] = {s.u, s.v, s.pitch, s.yaw_offset};
  const double half[4] = {b.readjust_s_m, b.readjust_s_m, b.readjust_pitch,
                          b.readjust_yaw};
  const double lo[4] = {-INFINITY, -INFINITY, b.pitch_min, b.yaw_offset_min};
  const double hi[4] = {INFINITY, INFINITY, b.pitch_max, b.yaw_offset_max};
  for (int d = 0; d < 4; ++d) {
    m.lo[d] = std::max(lo[d], c[d] - half[d]);
    m.hi[d] = std::min(hi[d], c[d] + half[d]);
    // A state a rounding error outside its bounds still gets a valid box.
    if (m.hi[d] < m.lo[d]) m.lo[d] = m.hi[d] = c[d];
  }
  return m;
}

}  // namespace

std::string RefineOptions::validate() const {
  nlopt::algorithm a;
  if (!AlgorithmFromName(algorithm, true, &a))
    return "algorithm must be auto, sbplx, bobyqa, neldermead or cobyla (got " +
           algorithm + ")";
  if (max_evaluations < 0) return "max_evaluations must be >= 0";
  if (max_joint_cameras < 0) return "max_joint_cameras must be >= 0";
  if (!(initial_step >= 0.0 && initial_step <= 1.0))
    return "initial_step must be in [0, 1] (0 = auto)";
  if (!(sigmoid_width_m > 0.0) || !std::isfinite(sigmoid_width_m))
    return "sigmoid_width_m must be > 0";
  if (!(cutoff_widths > 0.0)) return "cutoff_widths must be > 0";
  if (!(coverage_weight >= 0.0) || !std::isfinite(coverage_weight))
    return "coverage_weight must be >= 0";
  if (!(coverage_width_m > 0.0) || !std::isfinite(coverage_width_m))
    return "coverage_width_m must be > 0";
  if (!(margin_softness_m > 0.0) || !std::isfinite(margin_softness_m))
    return "margin_softness_m must be > 0";
  if (threads < 0) return "threads must be >= 0";
  if (final_step) return final.validate();
  return {};
}

PlanSummary RefineLayout(const geometry::Scene& scene,
                         const coverage::CoverageEngine& engine, const Layout& input,
                         const RefineOptions& options, const StopToken& stop,
                         const ProgressSink& progress) {
  if (std::string e = options.validate(); !e.empty())
    throw std::invalid_argument("RefineLayout: " + e);
  const auto start = Clock::now();
  const RailStateSpace space(scene);
  const CoverageObjective objective(engine, scene.requirements.k);
  const int k = objective.k();
  const size_t points = objective.points();
  const bool sum_mode = options.objective == RefineOptions::Objective::kSumN;
  detail::JsonLog log(options.log_path, /*truncate=*/true);

  PlanSummary summary;
  summary.method = sum_mode ? "refine-sum-n" : "refine-margin";
  summary.layout = input;

  // Movable rail and surface cameras, and fixed free-standing ones.
  const detail::MovableSplit split = detail::SplitMovable(space, input);
  const std::vector<size_t>& movable = split.movable;
  const std::vector<CameraState>& initial = split.states;
  std::vector<SurfaceMover> surface_movers;
  std::vector<geometry::Pose> fixed_poses;
  for (size_t i = 0; i < input.cameras.size(); ++i) {
    const layout::PlacedCamera& cam = input.cameras[i];
    if (cam.rail) continue;
    const int f = cam.surface ? scene.SurfaceIndex(cam.surface->surface_id) : -1;
    if (f >= 0)
      surface_movers.push_back(MakeSurfaceMover(
          i, scene.surfaces[f], scene.SurfaceBounds(f), cam.surface->state));
    else
      fixed_poses.push_back(cam.world_T_camera());
  }
  const std::vector<Bitset> fixed_sets = engine.VisibleMany(fixed_poses);
  const std::vector<Bitset> input_sets = engine.VisibleMany(input.Poses());
  const uint64_t input_sum_n = SumN(input_sets);
  const double input_margin =
      MinMargin(engine.roi(), engine.fov(), input.Poses(), input_sets, k).min_margin_m;

  auto finish = [&](PlanSummary::Status status) {
    const std::vector<geometry::Pose> poses = summary.layout.Poses();
    const std::vector<Bitset> sets = engine.VisibleMany(poses);
    const coverage::CoverageReport report = coverage::Summarize(sets, points, k);
    summary.cameras = static_cast<int>(poses.size());
    summary.elements = points;
    summary.uncovered = points - report.k_covered;
    summary.sum_n = report.sum_n;
    const MarginReport margin = MinMargin(engine.roi(), engine.fov(), poses, sets, k);
    summary.min_margin_m = margin.min_margin_m;
    summary.min_margin_deg = margin.min_margin_deg;
    summary.notes.push_back(
        "sum n " + std::to_string(input_sum_n) + " -> " + std::to_string(summary.sum_n) +
        ", min margin " + Fixed(input_margin, 4) + " -> " +
        Fixed(margin.min_margin_m, 4) + " m (" + Fixed(margin.min_margin_deg, 2) +
        " deg at depth " + Fixed(margin.depth_m, 2) + " m, " +
        FovPlaneName(margin.plane) + " plane)");
    summary.seconds = detail::SecondsSince(start);
    summary.status = status;
    if (summary.uncovered > 0) summary.status = PlanSummary::Status::kIncomplete;
    return summary;
  };

  if (UncoveredCount(input_sets, points, k) > 0) {
    summary.notes.push_back("the input layout does not cover every point: unchanged");
    return finish(PlanSummary::Status::kIncomplete);
  }
  if (movable.empty() && surface_movers.empty()) {
    summary.notes.push_back("no rail or surface cameras to refine");
    return finish(PlanSummary::Status::kComplete);
  }

  // Exact evaluation of movable states (with the fixed cameras).
  ObjectiveScratch scratch;
  auto surface_poses = [&](const std::vector<geometry::SurfaceState>& ss) {
    std::vector<geometry::Pose> poses;
    for (size_t j = 0; j < ss.size(); ++j)
      poses.push_back(surface_movers[j].surface->WorldTCamera(ss[j]));
    return poses;
  };
  auto exact = [&](const std::vector<CameraState>& states,
                   const std::vector<geometry::SurfaceState>& ss) {
    Exact e;
    std::vector<Bitset> sets(states.size() + ss.size());
    std::vector<geometry::Pose> poses;
    for (size_t i = 0; i < states.size(); ++i) {
      poses.push_back(space.WorldTCamera(states[i]));
      objective.Visible(poses.back(), &sets[i], &scratch);
    }
    for (const geometry::Pose& p : surface_poses(ss)) {
      poses.push_back(p);
      objective.Visible(p, &sets[poses.size() - 1], &scratch);
    }
    for (size_t i = 0; i < fixed_sets.size(); ++i) {
      sets.push_back(fixed_sets[i]);
      poses.push_back(fixed_poses[i]);
    }
    e.feasible = UncoveredCount(sets, points, k) == 0;
    e.sum_n = SumN(sets);
    if (e.feasible && !sum_mode)
      e.margin = MinMargin(engine.roi(), engine.fov(), poses, sets, k).min_margin_m;
    return e;
  };
  auto better = [&](const Exact& a, const Exact& b) {  // a strictly better than b
    if (!a.feasible) return false;
    if (!b.feasible) return true;
    return sum_mode ? a.sum_n > b.sum_n : a.margin > b.margin;
  };

  std::vector<StateBox> boxes;
  for (const auto& s : initial) boxes.push_back(space.ReadjustBox(s));
  auto to_states = [&](const double* u) {
    std::vector<CameraState> states(initial.size());
    for (size_t c = 0; c < initial.size(); ++c) {
      const StateBox& b = boxes[c];
      const double v[3] = {b.lo[0] + u[3 * c] * (b.hi[0] - b.lo[0]),
                           b.lo[1] + u[3 * c + 1] * (b.hi[1] - b.lo[1]),
                           b.lo[2] + u[3 * c + 2] * (b.hi[2] - b.lo[2])};
      states[c] = RailStateSpace::Clamp(CameraState{v[0], v[1], v[2]}, b);
    }
    return states;
  };
  // Surface dimensions follow the rail ones in the NLopt vector, 4 per camera.
  const size_t surface_base = 3 * initial.size();
  auto to_surface = [&](const double* u) {
    std::vector<geometry::SurfaceState> ss;
    for (size_t j = 0; j < surface_movers.size(); ++j)
      ss.push_back(surface_movers[j].At(u + surface_base + 4 * j));
    return ss;
  };
  std::vector<geometry::SurfaceState> initial_surface;
  for (const SurfaceMover& m : surface_movers) initial_surface.push_back(m.initial);

  const detail::RefineSurrogate surrogate(engine, options, k);
  std::vector<CameraState> best_states = initial;
  std::vector<geometry::SurfaceState> best_surface = initial_surface;
  Exact best = exact(initial, initial_surface);
  int evaluations = 0;
  bool stopped = false;
  const auto nlopt_start = Clock::now();

  const unsigned dim = static_cast<unsigned>(surface_base + 4 * surface_movers.size());
  std::vector<double> u(dim), lb(dim, 0.0), ub(dim, 1.0), step(dim);
  for (size_t c = 0; c < initial.size(); ++c) {
    const CameraState& s = initial[c];
    const double v[3] = {s.s, s.pitch, s.yaw};
    for (int d = 0; d < 3; ++d) {
      const double width = boxes[c].hi[d] - boxes[c].lo[d];
      u[3 * c + d] = width > 0.0 ? (v[d] - boxes[c].lo[d]) / width : 0.0;
      // Degenerate (zero-width) dimensions are fixed by equal bounds.
      if (!(width > 1e-12)) ub[3 * c + d] = 0.0;
      step[3 * c + d] = options.initial_step > 0.0 ? options.initial_step
                        : sum_mode                 ? 0.01
                                                   : 0.25;
    }
  }
  for (size_t j = 0; j < surface_movers.size(); ++j) {
    const SurfaceMover& m = surface_movers[j];
    const double v[4] = {m.initial.u, m.initial.v, m.initial.pitch, m.initial.yaw_offset};
    for (int d = 0; d < 4; ++d) {
      const size_t at = surface_base + 4 * j + d;
      const double width = m.hi[d] - m.lo[d];
      u[at] = width > 1e-12 ? (v[d] - m.lo[d]) / width : 0.0;
      if (!(width > 1e-12)) ub[at] = 0.0;
      step[at] = options.initial_step > 0.0 ? options.initial_step
                 : sum_mode                 ? 0.01
                                            : 0.25;
    }
  }

  struct Context {
    std::function<double(const double*)> f;
  } ctx;
  nlopt::opt opt;
  nlopt::algorithm algorithm = nlopt::LN_SBPLX;
  AlgorithmFromName(options.algorithm, sum_mode, &algorithm);
  // NLopt's model-based methods hold O(dim^2) doubles (BOBYQA indexes them
  // with int and crashes beyond ~10^4 dimensions): large layouts skip the
  // joint phase.
  const bool joint = movable.size() <= static_cast<size_t>(options.max_joint_cameras);
  if (!joint)
    summary.notes.push_back(
        "joint NLopt phase skipped: " + std::to_string(movable.size()) +
        " movable cameras > " + std::to_string(options.max_joint_cameras));
  if (options.max_evaluations > 0 && joint) {
    opt = nlopt::opt(algorithm, dim);
    ctx.f = [&](const double* x) {
      if (stop.stop_requested()) {
        stopped = true;
        opt.force_stop();
        return -std::numeric_limits<double>::infinity();
      }
      ++evaluations;
      const std::vector<CameraState> states = to_states(x);
      const std::vector<geometry::SurfaceState> ss = to_surface(x);
      std::vector<geometry::Pose> poses;
      for (const auto& s : states) poses.push_back(space.WorldTCamera(s));
      for (const auto& p : surface_poses(ss)) poses.push_back(p);
      for (const auto& p : fixed_poses) poses.push_back(p);
      const double value = surrogate.Value(poses);
      const Exact e = exact(states, ss);
      if (better(e, best)) {
        best = e;
        best_states = states;
        best_surface = ss;
      }
      if (progress && evaluations % 50 == 0)
        progress(Progress{"refine", static_cast<int>(input.cameras.size()), 0, 0,
                          static_cast<double>(evaluations) / options.max_evaluations,
                          detail::SecondsSince(start)});
      return value;
    };
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_initial_step(step);
    opt.set_maxeval(options.max_evaluations);
    opt.set_xtol_abs(1e-6);
    opt.set_max_objective([](unsigned, const double* x, double*,
                             void* data) { return static_cast<Context*>(data)->f(x); },
                          &ctx);
    double value = 0.0;
    InArena(options.threads, [&] {
      try {
        opt.optimize(u, value);
      } catch (const nlopt::forced_stop&) {
      } catch (const nlopt::roundoff_limited&) {
      } catch (const std::invalid_argument&) {
        throw;
      } catch (const std::runtime_error&) {
        // NLopt's generic failure: the best exact point so far stands.
      }
      return 0;
    });
  }
  log.Write({sum_mode ? "refine-nlopt-sum-n" : "refine-nlopt-margin", 0,
             static_cast<int>(input.cameras.size()), 0, best.sum_n,
             static_cast<uint64_t>(evaluations), 0, detail::SecondsSince(nlopt_start),
             0});

  std::vector<CameraState> states = best_states;
  const bool run_final = sum_mode ? options.final_step : options.final_step_for_margin;
  int call = 0;
  if (run_final && !stopped && !states.empty()) {
    // The paper's final step moves the rail cameras; the (refined) surface
    // cameras count as fixed there.
    std::vector<Bitset> still = fixed_sets;
    for (auto& set : engine.VisibleMany(surface_poses(best_surface)))
      still.push_back(std::move(set));
    const detail::FinalStepResult f =
        detail::RunFinalStep(space, objective, states, still, options.final, options.seed,
                             &call, options.threads, stop, progress, &log, start);
    // In margin mode the final step may lower the margin: take it only if it
    // keeps the margin (it never loses coverage).
    const Exact e = exact(f.states, best_surface);
    if (sum_mode || !(e.margin < best.margin)) states = f.states;
    stopped = f.stopped;
  }

  for (size_t m = 0; m < movable.size(); ++m) {
    if (states[m] == initial[m]) continue;  // untouched cameras keep their input record
    auto& cam = summary.layout.cameras[movable[m]];
    const RailCameraState rs = space.ToRailState(states[m]);
    cam = MakeRailCamera(cam.id, *scene.FindRail(rs.rail_id), rs.state);
  }
  for (size_t j = 0; j < surface_movers.size(); ++j) {
    const SurfaceMover& m = surface_movers[j];
    const geometry::SurfaceState& ss = best_surface[j];
    if (ss.u == m.initial.u && ss.v == m.initial.v && ss.pitch == m.initial.pitch &&
        ss.yaw_offset == m.initial.yaw_offset)
      continue;  // untouched: keeps its input record
    auto& cam = summary.layout.cameras[m.camera];
    cam = layout::MakeSurfaceCamera(cam.id, *m.surface, ss);
  }
  const std::string algorithm_label =
      options.algorithm != "auto" ? options.algorithm : (sum_mode ? "bobyqa" : "sbplx");
  summary.notes.push_back("refine: NLopt " + algorithm_label + ", " +
                          std::to_string(evaluations) + " evaluations" +
                          (run_final ? ", then the paper's final step (" +
                                           std::to_string(call) + " PSO calls)"
                                     : std::string()));
  PlanSummary out =
      finish(stopped ? PlanSummary::Status::kStopped : PlanSummary::Status::kComplete);
  // A rounding-level disagreement between state and layout record (never seen)
  // must not hand back a worse layout than the input.
  if (out.uncovered > 0 ||
      (sum_mode ? out.sum_n < input_sum_n : out.min_margin_m < input_margin)) {
    PlanSummary fallback;
    fallback.method = out.method;
    fallback.layout = input;
    summary = fallback;
    summary.notes.push_back("refined layout failed the exact re-check: input kept");
    return finish(stopped ? PlanSummary::Status::kStopped
                          : PlanSummary::Status::kComplete);
  }
  return out;
}

}  // namespace vantage::planning
