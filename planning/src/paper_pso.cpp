#include "vantage/planning/paper_pso.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <sstream>
#include <stdexcept>

#include "paper_pso_detail.hpp"
#include "run_helpers.hpp"
#include "vantage/coverage/report.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/format.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::planning {

using detail::InArena;
using detail::SecondsSince;
using geometry::Fixed;

using coverage::Bitset;
using Clock = std::chrono::steady_clock;

// ------------------------------------------------------------------ validate

std::string PsoSettings::validate() const {
  if (!(omega >= 0.0 && omega <= 1.0)) return "pso omega must be in [0, 1]";
  if (!(eta1 >= 0.0 && eta1 <= 4.0) || !(eta2 >= 0.0 && eta2 <= 4.0))
    return "pso eta1 and eta2 must be in [0, 4]";
  if (!(max_vel > 0.0 && max_vel <= 1.0)) return "pso max_vel must be in (0, 1]";
  if (variant < 1 || variant > 6) return "pso variant must be 1..6";
  if (neighb_type < 1 || neighb_type > 4) return "pso neighb_type must be 1..4";
  if (neighb_param < 1) return "pso neighb_param must be >= 1";
  return {};
}

std::string FinalStepOptions::validate() const {
  if (swarm_size < 2)
    return "final swarm_size must be >= 2 (got " + std::to_string(swarm_size) + ")";
  if (generations < 0) return "final generations must be >= 0";
  if (max_passes < 0) return "final max_passes must be >= 0";
  if (stall_generations < 0) return "final stall_generations must be >= 0";
  if (threads < 0) return "threads must be >= 0";
  return pso.validate();
}

std::string PaperOptions::validate() const {
  if (swarm_size < 2)
    return "swarm_size must be >= 2 (got " + std::to_string(swarm_size) + ")";
  if (generations < 1)
    return "generations must be >= 1 (got " + std::to_string(generations) + ")";
  if (readjust_generations < 0) return "readjust_generations must be >= 0";
  if (max_cameras < 1)
    return "max_cameras must be >= 1 (got " + std::to_string(max_cameras) + ")";
  if (add_retries < 0) return "add_retries must be >= 0";
  if (stall_generations < 0) return "stall_generations must be >= 0";
  if (threads < 0) return "threads must be >= 0";
  if (final_step) {
    if (std::string e = final.validate(); !e.empty()) return e;
  }
  return pso.validate();
}

// ------------------------------------------------------------------- details

namespace detail {

JsonLog::JsonLog(const std::string& path, bool truncate) : path_(path) {
  if (path.empty()) return;
  out_ = std::make_unique<std::ofstream>(
      path, truncate ? std::ios::out | std::ios::trunc : std::ios::out | std::ios::app);
  if (!*out_)
    throw vantage::InputError(path, 0, "log", "cannot open the log file for writing");
}

void JsonLog::Write(const Record& r) {
  if (!out_) return;
  nlohmann::json j;
  j["phase"] = r.phase;
  j["call"] = r.call;
  j["cameras"] = r.cameras;
  j["uncovered"] = r.uncovered;
  j["sum_n"] = r.sum_n;
  j["evaluations"] = r.evaluations;
  j["generations"] = r.generations;
  j["seconds"] = r.seconds;
  j["seed"] = r.seed;
  *out_ << j.dump() << '\n';
  out_->flush();
  if (!*out_) throw vantage::InputError(path_, 0, "log", "cannot write the log file");
}

uint64_t CallSeed(uint64_t run_seed, uint64_t index) {
  uint64_t z = run_seed + (index + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace detail

namespace {

// ---------------------------------------------------------------- PSO runner

// x -> fitness (lower is better); called concurrently with per-thread scratch.
using EvalFn = std::function<double(const double* x, ObjectiveScratch* scratch)>;

struct Evaluator {
  size_t dim = 0;
  std::vector<double> lb, ub;
  EvalFn fn;
  mutable tbb::enumerable_thread_specific<ObjectiveScratch> scratch;
};

// pagmo user-defined problem; batch_fitness spreads one swarm over the threads.
struct CoverageUdp {
  std::shared_ptr<const Evaluator> ev;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {ev->fn(x.data(), &ev->scratch.local())};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {ev->lb, ev->ub};
  }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    const size_t n = dvs.size() / ev->dim;
    pagmo::vector_double f(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                        ObjectiveScratch& s = ev->scratch.local();
                        for (size_t i = r.begin(); i < r.end(); ++i)
                          f[i] = ev->fn(dvs.data() + i * ev->dim, &s);
                      });
    return f;
  }
  std::string get_name() const { return "vantage coverage"; }
};

struct PsoResult {
  std::vector<double> x;
  double f = 0.0;
  uint64_t evaluations = 0;
  int generations = 0;
  bool stopped = false;
};

// Boxes of width 0 (a limit hit on both sides) get a hair of width so pagmo's
// uniform sampling is defined; evaluations clamp back into the true box.
void AppendBox(const StateBox& box, std::vector<double>* lb, std::vector<double>* ub) {
  for (int i = 0; i < 3; ++i) {
    lb->push_back(box.lo[i]);
    ub->push_back(std::max(box.hi[i], box.lo[i] + 1e-12));
  }
}

CameraState StateAt(const double* x, const StateBox& box) {
  return RailStateSpace::Clamp(CameraState{x[0], x[1], x[2]}, box);
}

// One PSO call: `generations` of pso_gen, one generation per evolve (velocities
// and memories kept), polling `stop` between generations; ends early once the
// best fitness reaches `target` or after `stall_generations` (> 0) generations
// without improvement. `initial` (optional) replaces particle 0.
PsoResult RunPso(std::shared_ptr<Evaluator> ev, const PsoSettings& st, int swarm,
                 int generations, uint64_t seed, const std::vector<double>* initial,
                 double target, const StopToken& stop, int stall_generations) {
  const auto pop_seed = static_cast<unsigned>(seed & 0xffffffffu);
  const auto algo_seed = static_cast<unsigned>(seed >> 32);
  pagmo::problem prob{CoverageUdp{ev}};
  pagmo::population pop{prob, pagmo::bfe{pagmo::member_bfe{}},
                        static_cast<pagmo::population::size_type>(swarm), pop_seed};
  if (initial != nullptr) pop.set_x(0, *initial);
  pagmo::pso_gen uda(1u, st.omega, st.eta1, st.eta2, st.max_vel, st.variant,
                     st.neighb_type, st.neighb_param, /*memory=*/true, algo_seed);
  uda.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
  pagmo::algorithm algo{uda};
  PsoResult r;
  double best = pop.champion_f()[0];
  int stalled = 0;
  for (int g = 0; g < generations; ++g) {
    if (pop.champion_f()[0] <= target) break;
    if (stall_generations > 0 && stalled >= stall_generations) break;
    if (stop.stop_requested()) {
      r.stopped = true;
      break;
    }
    pop = algo.evolve(pop);
    ++r.generations;
    if (pop.champion_f()[0] < best) {
      best = pop.champion_f()[0];
      stalled = 0;
    } else {
      ++stalled;
    }
  }
  r.x = pop.champion_x();
  r.f = pop.champion_f()[0];
  r.evaluations = pop.get_problem().get_fevals();
  return r;
}

}  // namespace

// ----------------------------------------------------------------- final step

namespace detail {

MovableSplit SplitMovable(const RailStateSpace& space, const Layout& layout) {
  MovableSplit split;
  for (size_t i = 0; i < layout.cameras.size(); ++i) {
    const auto& cam = layout.cameras[i];
    if (cam.rail) {
      split.movable.push_back(i);
      split.states.push_back(space.FromRailState({cam.rail->rail_id, cam.rail->state}));
    } else {
      split.fixed_poses.push_back(cam.world_T_camera());
    }
  }
  return split;
}

FinalStepResult RunFinalStep(const RailStateSpace& space,
                             const CoverageObjective& objective,
                             std::vector<CameraState> states,
                             const std::vector<Bitset>& fixed_sets,
                             const FinalStepOptions& options, uint64_t run_seed,
                             int* call, int threads, const StopToken& stop,
                             const ProgressSink& progress, JsonLog* log,
                             Clock::time_point start) {
  FinalStepResult result;
  const size_t cams = states.size();
  ObjectiveScratch scratch;
  std::vector<Bitset> sets(cams);
  for (size_t i = 0; i < cams; ++i)
    objective.Visible(space.WorldTCamera(states[i]), &sets[i], &scratch);
  uint64_t f_cur = SumN(sets) + SumN(fixed_sets);
  uint64_t f_loop = f_cur;
  const int total_cams = static_cast<int>(cams + fixed_sets.size());
  while (result.passes < options.max_passes && !result.stopped && cams > 0) {
    ++result.passes;
    for (size_t i = 0; i < cams && !result.stopped; ++i) {
      const auto call_start = Clock::now();
      std::vector<const Bitset*> others;
      for (size_t j = 0; j < cams; ++j)
        if (j != i) others.push_back(&sets[j]);
      for (const auto& f : fixed_sets) others.push_back(&f);
      const FixedCoverage fixed = objective.MakeFixed(others);
      const StateBox box = space.ReadjustBox(states[i]);
      auto ev = std::make_shared<Evaluator>();
      ev->dim = 3;
      AppendBox(box, &ev->lb, &ev->ub);
      ev->fn = [&space, &objective, &fixed, box](const double* x, ObjectiveScratch* s) {
        const auto m =
            objective.EvaluateMove(fixed, space.WorldTCamera(StateAt(x, box)), s);
        // Feasible moves (<= 0) always beat infeasible ones (>= 1).
        return m.missing > 0 ? static_cast<double>(m.missing)
                             : -static_cast<double>(m.visible);
      };
      const std::vector<double> initial = {states[i].s, states[i].pitch, states[i].yaw};
      const uint64_t seed = CallSeed(run_seed, static_cast<uint64_t>((*call)++));
      const PsoResult r = InArena(threads, [&] {
        return RunPso(ev, options.pso, options.swarm_size, options.generations, seed,
                      &initial, -std::numeric_limits<double>::infinity(), stop,
                      options.stall_generations);
      });
      result.evaluations += r.evaluations;
      result.stopped = r.stopped;
      const double current = -static_cast<double>(sets[i].Count());
      if (r.f < current) {
        const CameraState moved = StateAt(r.x.data(), box);
        Bitset moved_set;
        objective.Visible(space.WorldTCamera(moved), &moved_set, &scratch);
        // Re-checked from scratch before it is taken.
        std::vector<const Bitset*> all = others;
        all.push_back(&moved_set);
        if (objective.points() -
                    coverage::AtLeastK(all, objective.points(), objective.k()).Count() ==
                0 &&
            moved_set.Count() > sets[i].Count()) {
          f_cur += moved_set.Count() - sets[i].Count();
          states[i] = moved;
          sets[i] = std::move(moved_set);
          ++result.improvements;
        }
      }
      if (log)
        log->Write({"final", *call - 1, total_cams, 0, f_cur, r.evaluations,
                    r.generations, SecondsSince(call_start), seed});
      if (progress)
        progress(Progress{"final", total_cams, 0, 0,
                          static_cast<double>(i + 1) / static_cast<double>(cams),
                          SecondsSince(start)});
    }
    if (f_cur <= f_loop) break;  // a pass without improvement: converged
    f_loop = f_cur;
  }
  result.states = std::move(states);
  result.sum_n = f_cur;
  return result;
}

}  // namespace detail

// ------------------------------------------------------------------ the paper

namespace {

void FillSummary(const coverage::CoverageEngine& engine,
                 const CoverageObjective& objective, PlanSummary* summary) {
  const std::vector<geometry::Pose> poses = summary->layout.Poses();
  const std::vector<Bitset> sets = engine.VisibleMany(poses);
  const coverage::CoverageReport report =
      coverage::Summarize(sets, objective.points(), objective.k());
  summary->cameras = static_cast<int>(summary->layout.cameras.size());
  summary->elements = objective.points();
  summary->uncovered = objective.points() - report.k_covered;
  summary->sum_n = report.sum_n;
  const MarginReport margin =
      MinMargin(engine.roi(), engine.fov(), poses, sets, objective.k());
  summary->min_margin_m = margin.min_margin_m;
  summary->min_margin_deg = margin.min_margin_deg;
  if (!poses.empty() && std::isfinite(margin.min_margin_m))
    summary->notes.push_back("min margin " + Fixed(margin.min_margin_m, 4) + " m (" +
                             Fixed(margin.min_margin_deg, 2) + " deg at depth " +
                             Fixed(margin.depth_m, 2) + " m, " +
                             FovPlaneName(margin.plane) + " plane of " +
                             summary->layout.cameras[margin.camera].id + ")");
}

}  // namespace

PlanSummary PlanPaper(const geometry::Scene& scene,
                      const coverage::CoverageEngine& engine, const PaperOptions& options,
                      const StopToken& stop, const ProgressSink& progress) {
  if (std::string e = options.validate(); !e.empty())
    throw std::invalid_argument("PlanPaper: " + e);
  // Its state space is the rails' (objectives.hpp); surface cameras have two
  // position coordinates.
  if (!scene.surfaces.empty())
    throw std::invalid_argument(
        "PlanPaper: surfaces: not supported by --method paper, use setcover");
  const auto start = Clock::now();
  const RailStateSpace space(scene);
  const CoverageObjective objective(engine, scene.requirements.k);
  detail::JsonLog log(options.log_path, /*truncate=*/true);
  const size_t points = objective.points();

  PlanSummary summary;
  summary.method = "paper";
  std::vector<CameraState> states;
  std::vector<Bitset> sets;
  size_t deficit = points * static_cast<size_t>(objective.k());
  int call = 0;
  uint64_t evaluations = 0;
  bool stopped = false;
  bool gave_up = false;
  ObjectiveScratch scratch;
  auto report = [&](const char* phase, double fraction) {
    if (progress)
      progress(Progress{phase, static_cast<int>(states.size()), deficit, 0, fraction,
                        detail::SecondsSince(start)});
  };

  while (deficit > 0 && !stopped) {
    if (static_cast<int>(states.size()) >= options.max_cameras) {
      gave_up = true;
      summary.notes.push_back(
          "stopped at max_cameras = " + std::to_string(options.max_cameras) + " with " +
          std::to_string(deficit) + " still missing (coverage deficit)");
      break;
    }
    // Add step: the new camera against the fixed ones (paper eq. 3).
    std::vector<const Bitset*> fixed_ptrs;
    for (const auto& s : sets) fixed_ptrs.push_back(&s);
    const FixedCoverage fixed = objective.MakeFixed(fixed_ptrs);
    const StateBox full = space.FullBox();
    PsoResult best;
    bool added = false;
    for (int attempt = 0; attempt <= options.add_retries && !added; ++attempt) {
      const auto call_start = Clock::now();
      auto ev = std::make_shared<Evaluator>();
      ev->dim = 3;
      AppendBox(full, &ev->lb, &ev->ub);
      ev->fn = [&space, &objective, &fixed, full](const double* x, ObjectiveScratch* s) {
        return static_cast<double>(
            objective.UncoveredWith(fixed, space.WorldTCamera(StateAt(x, full)), s));
      };
      const uint64_t seed = detail::CallSeed(options.seed, static_cast<uint64_t>(call++));
      best = InArena(options.threads, [&] {
        return RunPso(ev, options.pso, options.swarm_size, options.generations, seed,
                      nullptr, 0.0, stop, options.stall_generations);
      });
      evaluations += best.evaluations;
      const size_t after = static_cast<size_t>(best.f);
      log.Write({"add", call - 1, static_cast<int>(states.size()) + 1, after, 0,
                 best.evaluations, best.generations, detail::SecondsSince(call_start),
                 seed});
      if (best.stopped) {
        stopped = true;  // the partial add is dropped: the last complete layout stays
        break;
      }
      added = after < deficit;
    }
    if (stopped) break;
    if (!added) {
      gave_up = true;
      summary.notes.push_back(
          "the add step found no camera lowering the coverage deficit of " +
          std::to_string(deficit));
      break;
    }
    states.push_back(StateAt(best.x.data(), full));
    sets.emplace_back();
    objective.Visible(space.WorldTCamera(states.back()), &sets.back(), &scratch);
    deficit = CoverageDeficit(sets, points, objective.k());
    report("add", -1.0);
    if (deficit == 0 || options.readjust_generations == 0) continue;

    // Readjust step: all cameras jointly inside their boxes, kept if better.
    const auto call_start = Clock::now();
    std::vector<StateBox> boxes;
    auto ev = std::make_shared<Evaluator>();
    ev->dim = 3 * states.size();
    std::vector<double> initial;
    for (const auto& s : states) {
      boxes.push_back(space.ReadjustBox(s));
      AppendBox(boxes.back(), &ev->lb, &ev->ub);
      initial.insert(initial.end(), {s.s, s.pitch, s.yaw});
    }
    ev->fn = [&space, &objective, boxes](const double* x, ObjectiveScratch* s) {
      std::vector<geometry::Pose> poses;
      poses.reserve(boxes.size());
      for (size_t c = 0; c < boxes.size(); ++c)
        poses.push_back(space.WorldTCamera(StateAt(x + 3 * c, boxes[c])));
      return static_cast<double>(objective.UncoveredJoint(poses, s));
    };
    const uint64_t seed = detail::CallSeed(options.seed, static_cast<uint64_t>(call++));
    const PsoResult r = InArena(options.threads, [&] {
      return RunPso(ev, options.pso, options.swarm_size, options.readjust_generations,
                    seed, &initial, 0.0, stop, options.stall_generations);
    });
    evaluations += r.evaluations;
    if (r.f < static_cast<double>(deficit)) {
      std::vector<CameraState> moved;
      for (size_t c = 0; c < boxes.size(); ++c)
        moved.push_back(StateAt(r.x.data() + 3 * c, boxes[c]));
      std::vector<Bitset> moved_sets(moved.size());
      for (size_t c = 0; c < moved.size(); ++c)
        objective.Visible(space.WorldTCamera(moved[c]), &moved_sets[c], &scratch);
      const size_t moved_uncovered = CoverageDeficit(moved_sets, points, objective.k());
      if (moved_uncovered < deficit) {
        states = std::move(moved);
        sets = std::move(moved_sets);
        deficit = moved_uncovered;
      }
    }
    log.Write({"readjust", call - 1, static_cast<int>(states.size()), deficit, 0,
               r.evaluations, r.generations, detail::SecondsSince(call_start), seed});
    report("readjust", -1.0);
    stopped = r.stopped;
  }

  int final_passes = 0;
  if (deficit == 0 && !stopped && options.final_step && !states.empty()) {
    const detail::FinalStepResult f =
        detail::RunFinalStep(space, objective, states, {}, options.final, options.seed,
                             &call, options.threads, stop, progress, &log, start);
    states = f.states;
    evaluations += f.evaluations;
    final_passes = f.passes;
    stopped = f.stopped;
  }

  summary.layout = space.ToLayout(states);
  summary.layout.metadata.method = "paper";
  summary.layout.metadata.seed = options.seed;
  FillSummary(engine, objective, &summary);
  summary.seconds = detail::SecondsSince(start);
  summary.layout.metadata.stats["runtime_s"] = summary.seconds;
  summary.layout.metadata.stats["sum_n"] = static_cast<double>(summary.sum_n);
  summary.layout.metadata.stats["evaluations"] = static_cast<double>(evaluations);
  summary.layout.metadata.stats["pso_calls"] = call;
  summary.layout.metadata.stats["final_passes"] = final_passes;
  if ((summary.uncovered == 0) != (deficit == 0))
    summary.notes.push_back("internal coverage deficit " + std::to_string(deficit) +
                            " disagrees with the engine re-check (" +
                            std::to_string(summary.uncovered) + " uncovered)");
  summary.notes.push_back("paper PSO: swarm " + std::to_string(options.swarm_size) +
                          ", generations add " + std::to_string(options.generations) +
                          " / readjust " + std::to_string(options.readjust_generations) +
                          " / final " + std::to_string(options.final.generations) +
                          ", seed " + std::to_string(options.seed) + ", " +
                          std::to_string(call) + " PSO calls, " +
                          std::to_string(evaluations) + " evaluations");
  if (stopped)
    summary.status = PlanSummary::Status::kStopped;
  else if (gave_up || summary.uncovered > 0)
    summary.status = PlanSummary::Status::kIncomplete;
  else
    summary.status = PlanSummary::Status::kComplete;
  return summary;
}

PlanSummary PaperFinalStep(const geometry::Scene& scene,
                           const coverage::CoverageEngine& engine, const Layout& layout,
                           const FinalStepOptions& options, const StopToken& stop,
                           const ProgressSink& progress) {
  if (std::string e = options.validate(); !e.empty())
    throw std::invalid_argument("PaperFinalStep: " + e);
  const auto start = Clock::now();
  const RailStateSpace space(scene);
  const CoverageObjective objective(engine, scene.requirements.k);
  detail::JsonLog log(options.log_path, /*truncate=*/false);

  PlanSummary summary;
  summary.method = "paper-final";
  summary.layout = layout;
  // Movable: rail cameras; fixed: the rest (their exact sets).
  const detail::MovableSplit split = detail::SplitMovable(space, layout);
  const std::vector<size_t>& movable = split.movable;
  const std::vector<CameraState>& states = split.states;
  const std::vector<Bitset> fixed_sets = engine.VisibleMany(split.fixed_poses);
  const std::vector<Bitset> input_sets = engine.VisibleMany(layout.Poses());
  bool stopped = false;
  if (UncoveredCount(input_sets, objective.points(), objective.k()) == 0) {
    int call = 0;
    const detail::FinalStepResult f =
        detail::RunFinalStep(space, objective, states, fixed_sets, options, options.seed,
                             &call, options.threads, stop, progress, &log, start);
    stopped = f.stopped;
    if (f.improvements > 0) {
      for (size_t m = 0; m < movable.size(); ++m) {
        if (f.states[m] == states[m]) continue;
        auto& cam = summary.layout.cameras[movable[m]];
        const RailCameraState rs = space.ToRailState(f.states[m]);
        cam = MakeRailCamera(cam.id, *scene.FindRail(rs.rail_id), rs.state);
      }
    }
  } else {
    summary.notes.push_back("the input layout does not cover every point: unchanged");
  }
  FillSummary(engine, objective, &summary);
  summary.seconds = detail::SecondsSince(start);
  if (stopped)
    summary.status = PlanSummary::Status::kStopped;
  else if (summary.uncovered > 0)
    summary.status = PlanSummary::Status::kIncomplete;
  else
    summary.status = PlanSummary::Status::kComplete;
  return summary;
}

}  // namespace vantage::planning
