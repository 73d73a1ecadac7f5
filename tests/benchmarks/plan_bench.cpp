// The set-cover planner on the seed lab: its stages (candidate sets, greedy,
// swap local search, one row-subset ILP, relaxed sets of the continuous bound)
// and whole runs. Figures go to docs/performance.md (scripts/bench.sh plan).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "vantage/coverage/engine.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/candidates.hpp"
#include "vantage/layout/relaxed_bound.hpp"
#include "vantage/layout/set_cover.hpp"
#include "vantage/layout/set_cover_planner.hpp"

#ifndef VANTAGE_SOURCE_DIR
#define VANTAGE_SOURCE_DIR "."
#endif

namespace {

using namespace vantage;

const geometry::Scene& SeedLab() {
  static const geometry::Scene scene = geometry::LoadScene(
      std::string(VANTAGE_SOURCE_DIR) + "/examples/seed-lab/scene.yaml");
  return scene;
}

const coverage::CoverageEngine& SeedLabEngine() {
  static const coverage::CoverageEngine engine = coverage::MakeEngine(SeedLab());
  return engine;
}

const std::vector<geometry::Pose>& Poses() {
  static const std::vector<geometry::Pose> poses = layout::CandidatePoses(
      SeedLab(), layout::MakeCandidates(SeedLab(), layout::CandidateGridOptions{}));
  return poses;
}

const layout::SetCoverProblem& Problem() {
  static const layout::SetCoverProblem problem = [] {
    layout::SetCoverProblem p;
    p.num_elements = SeedLabEngine().roi().size();
    p.columns = layout::CandidateVisibility(SeedLabEngine(), Poses());
    return p;
  }();
  return problem;
}

// Coverage sets of every default-grid candidate (18 705 x 21 204 points).
void BM_CandidateSets(benchmark::State& state) {
  for (auto _ : state) {
    auto sets = layout::CandidateVisibility(SeedLabEngine(), Poses());
    benchmark::DoNotOptimize(sets.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(Poses().size()) *
                          static_cast<int64_t>(SeedLabEngine().roi().size()));
  state.counters["candidates"] = static_cast<double>(Poses().size());
}
BENCHMARK(BM_CandidateSets)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Greedy(benchmark::State& state) {
  layout::SetCoverResult r;
  for (auto _ : state) r = layout::GreedyCover(Problem());
  state.counters["cameras"] = r.count;
}
BENCHMARK(BM_Greedy)->Unit(benchmark::kMillisecond);

// Exact selection on the grid, no continuous bound, no refinement.
void BM_SolveSetCover(benchmark::State& state) {
  layout::SetCoverResult r;
  for (auto _ : state) r = layout::SolveSetCover(Problem(), layout::SetCoverOptions{});
  state.counters["cameras"] = r.count;
  state.counters["lower_bound"] = r.lower_bound;
  state.counters["greedy"] = r.greedy_count;
  state.counters["rows"] = static_cast<double>(r.rows_used);
  state.counters["rounds"] = r.rounds;
}
BENCHMARK(BM_SolveSetCover)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Relaxed sets of every state cell (the continuous bound's columns).
void BM_RelaxedSets(benchmark::State& state) {
  const auto cells = layout::MakeStateCells(SeedLab(), layout::StateCellOptions{});
  std::vector<geometry::Pose> centres;
  for (const auto& c : cells) centres.push_back(SeedLab().rails[c.rail].WorldTCamera(c.centre));
  for (auto _ : state)
    for (size_t i = 0; i < cells.size(); ++i)
      benchmark::DoNotOptimize(layout::RelaxedVisible(SeedLabEngine().roi(), SeedLabEngine().fov(),
                                                      centres[i], cells[i].rotation_bound_rad,
                                                      cells[i].translation_bound_m));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(cells.size()) *
                          static_cast<int64_t>(SeedLabEngine().roi().size()));
  state.counters["cells"] = static_cast<double>(cells.size());
}
BENCHMARK(BM_RelaxedSets)->Unit(benchmark::kMillisecond)->Iterations(1);

// The whole default method (what `vantage plan` runs).
void BM_PlanSetCoverSeedLab(benchmark::State& state) {
  layout::SetCoverPlanOptions o;
  o.refine = state.range(0) != 0;
  o.continuous_bound = state.range(1) != 0;
  layout::PlanSummary r;
  for (auto _ : state) r = layout::PlanSetCover(SeedLab(), SeedLabEngine(), o, layout::StopToken{});
  state.counters["cameras"] = r.cameras;
  state.counters["lower_bound"] = r.lower_bound;
  state.counters["cont_bound"] = r.continuous_lower_bound;
  state.counters["uncovered"] = static_cast<double>(r.uncovered);
  state.counters["sum_n"] = static_cast<double>(r.sum_n);
  state.counters["margin_mm"] = 1000.0 * r.min_margin_m;
}
BENCHMARK(BM_PlanSetCoverSeedLab)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"refine", "bound"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
