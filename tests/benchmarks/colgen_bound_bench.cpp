// The column-generation LP bound (colgen_bound.hpp) on a dumped planner instance
// (binary SparseCover, planner_dump.hpp): bound against time, round by
// round. The seed cover is GreedyCover's (its time is reported apart).
// Usage: colgen_bound_bench DUMP [time limit s (15)] [upper bound (0 = none)]
//        [threads (2)] [smoothing] [columns per round] [row generation 0/1]
//        [initial rows] [rows per round]   (omitted = ColgenOptions' defaults)
// Environment overrides (tuning): CG_PURGE, CG_SHARE (simplex_time_share),
// CG_STEP, CG_PERIOD, CG_CPR (core columns per row), CG_CORE (0 = no core phase).
// Figures go to docs/performance.md.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "planner_dump.hpp"
#include "vantage/planning/colgen_bound.hpp"
#include "vantage/planning/cover_bound.hpp"
#include "vantage/planning/sparse_cover.hpp"

namespace {

using namespace vantage::planning;

using bench::LoadPlannerDump;

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: %s DUMP [time limit s] [upper bound] [threads] [smoothing] "
                 "[columns per round]\n",
                 argv[0]);
    return 2;
  }
  try {
    auto t = std::chrono::steady_clock::now();
    const SparseCover p = LoadPlannerDump(argv[1]);
    std::printf("%s: %u rows x %zu cols, %zu nnz, load %.2f s\n", argv[1], p.num_rows,
                p.num_cols(), p.nnz(), Since(t));
    t = std::chrono::steady_clock::now();
    const std::vector<std::vector<uint32_t>> seeds = {GreedyCover(p)};
    std::printf("greedy cover %zu, %.2f s\n", seeds[0].size(), Since(t));
    ColgenOptions options;
    if (argc > 2) options.time_limit_s = std::atof(argv[2]);
    if (argc > 3) options.upper_bound = std::atoll(argv[3]);
    if (argc > 4) options.threads = std::atoi(argv[4]);
    if (argc > 5) options.smoothing = std::atof(argv[5]);
    if (argc > 6) options.max_columns_per_round = std::strtoull(argv[6], nullptr, 10);
    if (argc > 7) options.row_generation = std::atoi(argv[7]) != 0;
    if (argc > 8) options.initial_rows = std::strtoull(argv[8], nullptr, 10);
    if (argc > 9) options.max_rows_per_round = std::strtoull(argv[9], nullptr, 10);
    if (const char* v = std::getenv("CG_PURGE"))
      options.purge_reduced_cost = std::atof(v);
    if (const char* v = std::getenv("CG_SHARE"))
      options.simplex_time_share = std::atof(v);
    if (const char* v = std::getenv("CG_STEP")) options.core_step = std::atof(v);
    if (const char* v = std::getenv("CG_PERIOD"))
      options.core_pricing_period = std::atoi(v);
    if (const char* v = std::getenv("CG_CPR"))
      options.core_columns_per_row = std::atoi(v);
    if (const char* v = std::getenv("CG_CORE"))
      options.core_subgradient = std::atoi(v) != 0;
    options.on_round = [](int round, double seconds, long double best, double master,
                          size_t rows, size_t columns) {
      std::printf(
          "  round %4d %7.2f s  L %10.4f (bound %lld)  master %10.4f  rows %zu cols "
          "%zu\n",
          round, seconds, static_cast<double>(best),
          static_cast<long long>(ProvenBound(best)), master, rows, columns);
      std::fflush(stdout);
    };
    const ColgenResult r = ColgenBound(p, seeds, options);
    std::printf(
        "bound %lld value %.6f lp_optimal %d rounds %d passes %d master rows %zu cols "
        "%zu "
        "simplex it %d (%.2f s) core it %d time_limited %d reached_ub %d %.2f s\n",
        static_cast<long long>(r.bound), static_cast<double>(r.value), r.lp_optimal,
        r.rounds, r.pricing_passes, r.master_rows, r.master_columns, r.simplex_iterations,
        r.master_seconds, r.core_iterations, r.time_limited, r.reached_upper_bound,
        r.seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
