#pragma once
// A lower bound on a unicost set multicover (SparseCover) from its LP relaxation
// solved by column and row generation: a restricted master LP (COIN-OR Clp,
// warm-started between rounds) over a few of the rows and columns; every round
// prices all columns with the master's (smoothed) duals and adds the most
// negative ones, adds the rows the master's solution leaves short, and drops
// columns that have become useless. When nothing prices out and no row is
// short, the master's optimum is the LP optimum. For the planner's large,
// dense-ish geometric instances (each row covered by thousands of columns),
// where that can take longer than the time limit, a core subgradient phase
// (Caprara, Fischetti, Toth 1999) continues from the best duals.
//
// Contract:
// - Validity: the bound never relies on Clp's objective or status. Every
//   pricing pass evaluates, for the duals u >= 0 it prices with,
//     L(u) = sum_r d_r u_r + sum_j min(0, 1 - sum_{r in j} u_r)   (all columns)
//   which is <= the LP optimum (x in [0, 1]) <= every cover's size. The duals
//   with the best L are returned and the bound is recomputed from them with
//   LagrangianValue (cover_bound.hpp): bound = ProvenBound(value) exactly. An
//   infeasible demand (a row with fewer columns than its demand) gives
//   bound = num_cols() + 1 and infeasible = true.
// - Units of work: a pricing pass reads every list entry once (O(nnz)), split
//   over `threads` threads; a round is one master solve plus one pass (two when
//   the smoothed prices find nothing); a core step reads the core's entries
//   once or twice (one thread). The time limit is checked between master
//   iterations, rounds and core steps: a call can overrun it by one pricing
//   pass plus the final LagrangianValue (one more pass, one thread).
// - Determinism: no randomness; the pricing is cut into fixed blocks combined
//   in order, so the result does not depend on the thread count or scheduling.
//   It is a function of the input unless the time limit or should_stop cuts a
//   run short.
// - Thread safety: concurrent calls are safe (each owns its Clp model and TBB
//   arena; the problem is only read). should_stop and on_round are called from
//   the calling thread only.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "vantage/planning/sparse_cover.hpp"

namespace vantage::planning {

// simplex_time_share's auto rule: problems with more list entries than this
// give the master 0.2 of the time, the others 0.6.
inline constexpr size_t kColgenLargeNnz = 40'000'000;

struct ColgenOptions {
  // Wall-clock limit of the whole call, seconds (> 0). The master solve is
  // limited to the time left; the last pricing pass may overrun it by one pass.
  double time_limit_s = 15.0;
  // A known cover size: stop once the bound reaches it. <= 0 = none.
  int64_t upper_bound = 0;
  // Initial master: the seed covers' columns plus, per row, its this many
  // largest columns (ties: lowest index). >= 0.
  int initial_columns_per_row = 1;
  // Per round at most this many columns enter (> 0), the most negative reduced
  // costs first, and a column only while one of its rows has had fewer than
  // columns_per_row_round entering columns this round (>= 1).
  size_t max_columns_per_round = 3000;
  int columns_per_row_round = 2;
  // Row generation: the master starts with the (at most 256) rows of positive
  // demand covered by the fewest columns plus, up to initial_rows in all
  // (0 = max(256, rows / 20)), rows the first seed cover meets exactly, one
  // per coverage pattern (set of seed columns covering the row). Per round it
  // takes in at most max_rows_per_round (> 0) of the rows its primal solution
  // leaves short, most short first, one per coverage pattern (neighbouring
  // rows share one, and the columns fixing one fix the others). Off = every
  // row from the start.
  bool row_generation = true;
  size_t initial_rows = 0;
  size_t max_rows_per_round = 1000;
  // Wentges smoothing, [0, 1): price at alpha * u_best + (1 - alpha) * u_master
  // (u_best = the duals of the best L so far). When that finds no column, the
  // master's own duals are priced. 0 = plain column generation.
  double smoothing = 0.8;
  // After an optimal master solve, its columns at 0 with reduced cost above
  // this are dropped (they may price back in), except a cover kept for
  // feasibility (the first seed that is one, else each row's demand largest
  // columns). 0 = keep every column.
  double purge_reduced_cost = 0.2;
  // Reduced costs below -pricing_tolerance price out (> 0).
  double pricing_tolerance = 1e-7;
  // Pricing threads (>= 1); the master LP is single-threaded.
  int threads = 2;
  // When the master has not reached the LP optimum after simplex_time_share
  // of the time limit ([0, 1]), a Caprara-Fischetti-Toth core subgradient
  // takes over from the best duals: subgradient steps on the Lagrangian of a
  // core (per row its core_columns_per_row (>= 1) + demand - 1 columns of
  // least reduced cost, plus up to 20000 columns of reduced cost < 0.1),
  // step = f (target - L_core) / |g|^2 towards upper_bound (else the first
  // seed that is a cover, else 1.05 L + 1), capped at 2 L + 1 (L the best so
  // far: a greedy cover far above the LP made the steps too long), f starting
  // at core_step ((0, 2]) and halved after 20 steps without a better L_core;
  // every core_pricing_period (>= 1) steps a full pricing pass (a valid L)
  // rebuilds the core. The master pays off on small and mid-size problems,
  // the core phase on the largest: simplex_time_share 0 = auto, 0.6 up to
  // kColgenLargeNnz list entries, 0.2 above (best on the planner's r10.4 and
  // hall.6 dumps). Off = the master only, up to the time limit.
  bool core_subgradient = true;
  double simplex_time_share = 0.0;
  // 1 (with the cap): the hall's final R (2.2 x 10^8 nonzeros) gets 111 in
  // 40 s, against 99 with 0.1 and no cap (docs/performance.md, session 10).
  double core_step = 1.0;
  int core_pricing_period = 30;
  int core_columns_per_row = 2;
  // Upper limit on rounds (>= 1).
  int max_rounds = 100000;

  // Polled between rounds and between simplex iterations; true = stop now (the
  // bound so far is still valid).
  std::function<bool()> should_stop;
  // Called after every round's pricing from the calling thread (progress
  // reports); null = none. Arguments: rounds so far, seconds since the call,
  // best L so far (approximate: double per column), Clp's master objective,
  // rows and columns in the master. In the core phase, after each full
  // pricing: the core's best Lagrangian of the period, 0 rows, core columns.
  std::function<void(int, double, long double, double, size_t, size_t)> on_round;

  // Empty when usable, else every problem (one per line).
  std::string validate() const;
};

struct ColgenResult {
  int64_t bound = 0;              // proven: ProvenBound(value), >= 0
  long double value = 0.0L;       // LagrangianValue(duals), recomputed
  std::vector<double> duals;      // u per row, >= 0 (0 for rows of demand 0)
  bool lp_optimal = false;        // no column priced out at optimal master duals:
                                  // value = LP optimum (up to tolerances)
  double master_objective = 0.0;  // Clp's last master objective (reports only)
  int rounds = 0;                 // master solves
  int pricing_passes = 0;
  size_t master_rows = 0;     // rows in the master at the end
  size_t master_columns = 0;  // columns in the master at the end
  int simplex_iterations = 0;
  double master_seconds = 0.0;  // time spent before the core phase
  int core_iterations = 0;      // subgradient steps on the core
  bool time_limited = false;
  bool stopped = false;  // should_stop ended it
  bool reached_upper_bound = false;
  bool infeasible = false;     // some demand exceeds the row's columns
  bool master_failed = false;  // Clp gave up on the master (numerics): the bound
                               // so far, core phase if enabled
  double seconds = 0.0;
};

// Requires problem.validate() to be empty (not re-checked). Seed covers are
// lists of column indices (any order, duplicates ignored; they need not be
// covers). Invalid options or a seed column >= num_cols():
// std::invalid_argument.
ColgenResult ColgenBound(const SparseCover& problem,
                         std::span<const std::vector<uint32_t>> seed_covers = {},
                         const ColgenOptions& options = {});

}  // namespace vantage::planning
