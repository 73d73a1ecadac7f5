#pragma once
// Candidate selection at building scale by row generation: the exact point
// cover over a candidate grid, without ever holding candidates x points.
//
// A camera sees a few thousand of a hall's ~10^6 ROI points, and a cover is
// pinned down by a few of them per camera (the hardest: near walls, the top and
// bottom layers, pillar shadows). So the selection works on a growing subset R
// of the points (rows):
//   1. R starts as the top and bottom layer of every other grid column.
//   2. Each candidate's visible set restricted to the new rows is computed with
//      spatial culling (coverage::TiledVisibility; identical to the engine's
//      sets restricted to R), stored sparsely (SparseCover over R, with its
//      row-major copy) and merged into the problem in place: a round costs
//      what its new rows cost, not a rebuild of R.
//   3. The restricted problem is reduced (reduce.hpp) and solved: the previous
//      cover repaired greedily, then row-weighting local search (rwls.hpp),
//      and the exact ILP (sparse_ilp.hpp) when it is small.
//   4. Every improved cover of R is checked exactly on ALL points (the
//      engine's dense sets of the chosen cameras only); a cover meeting every
//      point's demand is a full cover (handed to `on_cover`); points it misses
//      join R for the next round.
//   5. Bounds: a proven bound of the restricted problem (LP/Lagrangian,
//      cover_bound.hpp, or the exact ILP's) is a bound of the full problem,
//      since R's constraints are a subset of all.
//   6. Big covers (window_min_cover cameras), once the whole-room search has
//      stopped improving: windows of the floor, one at a time, have their
//      cameras re-solved on R with every other camera fixed (a large-
//      neighbourhood search; the points a window's solution misses join R).
// Rounds continue until the count meets the bound, the work budget is spent,
// or the stop token fires; the best full cover is returned.
//
// Memory: O(nnz of the restricted problem) plus the ROI; estimated before each
// round (SelectionMemory) and capped by options.memory_limit_bytes.
//
// Determinism: the same engine, poses, demand and options give the same cover,
// provided no wall-clock limit (stop token, time_limit_s) cut a phase short
// (RowGenerationResult::time_limited says so); budgets are work counts.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/coverage/engine.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/layout/progress.hpp"

namespace vantage::planning {

// The planner's memory estimate exceeds its limit: what it needs and which
// option to change are in what().
class MemoryLimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// vantage::DefaultMemoryBudgetBytes() (vantage/limits.hpp: half of the machine's
// physical memory, less under ulimit -v/-d): the default memory limit. A
// fixed share of installed RAM, not of what is free now, so that the same
// input plans the same way from run to run.
size_t DefaultMemoryLimitBytes();

struct RowGenerationOptions {
  int k = 1;          // every point must be seen by >= k cameras (capped at what
                      // the candidates allow)
  uint64_t seed = 1;  // local search and ILP seeds
  // Wall budget of the whole selection (s); the stop token may end it earlier.
  double time_limit_s = 60.0;
  // Deterministic budget of the local search, in work units per second of
  // time_limit_s (a work unit is one row or column list entry touched; ~1e8
  // per CPU second here), so that runs on a loaded machine give the same
  // result as on an idle one.
  double work_per_second = 4e8;
  // Initial rows: the top and bottom point of every initial_stride-th grid
  // column in x and y; with at least checkerboard_min_candidates candidates,
  // of every column with i + j even instead (twice as many rows as stride 2,
  // and no column more than one step from a row). A cover of sparse rows
  // leaves gaps between them that a repair fills with extra cameras, and on a
  // big room every round that finds such gaps costs a visibility pass over
  // hundreds of thousands of candidates, so rows up front pay there (the
  // hall: 164 -> 156 cameras, docs/performance.md session 8); on a 10 x 10 m
  // room they only slow the search down.
  int initial_stride = 2;
  size_t checkerboard_min_candidates = 200'000;
  double tile_m = 0.0;  // culling tile of the visibility step (m); 0 = adaptive,
                        // about 64 rows per tile
  size_t max_rows_per_round = 20000;  // unmet points added per round (evenly thinned)
  // Share of a round's unmet points that become rows (at least 64). All of
  // them: the next round's greedy repair of the search's best cover then
  // meets every point, so each round's search gives a full cover (a quarter,
  // session 6's default, left most repairs short: docs/performance.md,
  // session 8).
  double new_row_share = 1.0;
  int max_rounds = 200;  // row-generation rounds
  // Full reductions (reduce.hpp) up to this many nonzeros; above, the
  // problem is searched as it is, without a copy (the dominance tests remove
  // few columns there, and copying a hall's 10^8 nonzeros every round cost
  // more than its search).
  size_t reduce_max_nnz = 20'000'000;
  size_t exact_max_nnz = 2'000'000;  // run the exact ILP when the reduced problem
                                     // has at most this many nonzeros
  double exact_time_limit_s = 20.0;  // per ILP solve
  double bound_time_limit_s = 10.0;  // the LP/Lagrangian bound of the final R
  // ... and of a final R of more than large_bound_nnz nonzeros (a hall's
  // 2 x 10^8: its subgradient needs longer to settle; measured 88-91 in 10 s,
  // 94-95 in 25 s and 96 in 40 s with the earlier core step, 104 in 40 s
  // with today's, docs/performance.md sessions 8-10; it runs next to the
  // refinement, so the hall still plans in ~100 s).
  size_t large_bound_nnz = 100'000'000;
  double large_bound_time_limit_s = 40.0;
  // Hand the final bound of R to the caller instead of computing it before
  // returning (RowGenerationResult::final_bound): the count is settled by
  // then, so the caller can run the bound alongside other work (the planner
  // runs it next to the refinement).
  bool defer_final_bound = false;
  // Called once, from the calling thread, when R's first rows and their
  // (capped) demand exist, before the first search: a bound over a subset of
  // the points holds for all, so the caller may start one on them while the
  // selection runs (the planner's continuous bound). Also given: the
  // selection's memory estimate so far (bytes, as peak_bytes). Null = none.
  std::function<void(const std::vector<uint32_t>& rows, const std::vector<int>& demand,
                     size_t selection_bytes)>
      on_first_rows;
  // Compute the bound before the local search (so that it can stop there)
  // when the reduced problem has at most this many nonzeros: on the first
  // search, then whenever R has grown by early_bound_regrowth (>= 0) since
  // (an earlier R's bound still holds, and a round's search that reaches it
  // ends at once instead of stalling).
  size_t early_bound_max_nnz = 10'000'000;
  double early_bound_regrowth = 0.25;
  // Stop the local search when it has run as long without improving as it
  // took to reach its best (in polls of 1024 iterations, at least
  // min_stall_polls); false = use the whole work budget.
  bool stall_stop = true;
  // The search goes on while covers it finds miss points outside R, until
  // they number max(min_pending_rows, pending_share x |R|): fewer, larger
  // rounds (each round restarts the search on the grown R).
  size_t min_pending_rows = 256;
  double pending_share = 0.2;
  int64_t min_stall_polls = 4;
  // Each round's local search starts from the row weights the previous
  // round's search ended with (new rows at their mean) instead of all 1:
  // the weights say which points are hard to cover, and a restart on the
  // grown R would have to learn that again. Measured in docs/performance.md
  // (session 7); false = the paper's fresh start every round.
  bool carry_weights = true;
  // Big covers (a round starting from >= sample_above_cover cameras): each
  // camera the local search adds is the best of sample_columns random
  // candidates of the point it repairs, not of all (thousands): many more,
  // cheaper moves, which is what a cover of tens or hundreds of cameras needs
  // (measured on the hall, session 7, and on the 10 x 10 m room, session 8:
  // 26 -> 24 cameras in less time, docs/performance.md); small covers (the
  // 6 x 6 m room's 8) keep the full scan, which finds the last camera to drop
  // sooner there.
  size_t sample_above_cover = 20;
  uint32_t sample_columns = 64;
  // Windows (large-neighbourhood search) on big covers (>= window_min_cover
  // cameras): once window_after_stale_rounds searches in a row have left the
  // best full cover as it was, the cameras standing in one window_m x
  // window_m square of the floor (stepped by half a window) are re-solved by
  // the local search on R with every other camera fixed, window after window,
  // until a sweep improves nothing (at most window_max_work work units per
  // window). A hall's cover has hundreds of cameras: one search over all of
  // them moves too slowly, while a window's problem is as small as a room's.
  // 0 = off.
  double window_m = 8.0;
  size_t window_min_cover = 60;
  int window_after_stale_rounds = 4;
  int64_t window_max_work = 400'000'000;
  // Solves of a window whose solution, fewer cameras on R, missed points
  // outside R: those join R and the window is solved again (>= 1).
  int window_passes = 4;
  size_t memory_limit_bytes = 0;  // 0 = no limit
  int threads = 0;                // TBB threads, 0 = all
  std::string validate() const;   // empty = OK
};

// What the final bound found: a proven lower bound of the grid (at least the
// selection's own) and how ("lp", "lagrangian"; empty if it did not raise it).
struct FinalBoundResult {
  int lower_bound = 0;
  std::string method;
  bool time_limited = false;
};
// The final bound as a job (RowGenerationOptions::defer_final_bound): call it
// once, from any thread; it owns the restricted problem it bounds and uses at
// most the pricing threads of the search and its own time limit.
// should_stop: polled between its rounds (true: stop with the bound so far).
using FinalBoundJob =
    std::function<FinalBoundResult(const std::function<bool()>& should_stop)>;

struct RowGenerationResult {
  // Candidate indices (ascending) of the best full cover: every point covered
  // min(k, #candidates seeing it) times. Empty only when stopped before a first
  // full cover or when nothing is coverable.
  std::vector<uint32_t> chosen;
  bool full = false;            // `chosen` meets every point's demand
  int lower_bound = 0;          // proven: no cover of the grid with fewer cameras
  int greedy_count = 0;         // the first full cover's size
  size_t uncoverable = 0;       // points no candidate sees
  size_t short_of_k = 0;        // points seen by some but fewer than k candidates
  std::vector<uint32_t> rows;   // the final R (point ids, in row order)
  std::vector<int> row_demand;  // their capped demand
  int rounds = 0;
  // Window solves (large-neighbourhood moves) and how many improved the cover.
  int window_solves = 0, window_improvements = 0;
  size_t nnz = 0;  // of the final restricted problem
  // Reductions of the last round.
  size_t rows_reduced = 0, columns_reduced = 0, columns_forced = 0;
  std::string bound_method;   // "ilp", "lp", "lagrangian", "trivial"
  bool optimal = false;       // chosen.size() == lower_bound
  bool time_limited = false;  // a wall-clock limit cut a phase short
  bool stopped = false;       // the stop token fired
  size_t peak_bytes = 0;      // largest memory estimate of a round
  double seconds = 0.0;
  // With defer_final_bound: the final bound still to run; null when none is
  // needed (the ILP solved R, the cover meets the bound, stopped, nothing
  // searched). lower_bound above is then the bound before it.
  FinalBoundJob final_bound;
};

// Memory the selection needs for `rows` rows at `nnz` restricted nonzeros over
// `columns` candidates (bytes): the sparse columns, their transposes, the
// local search's per-row and per-column state, and the reduction's copies when
// `reduced` (the restricted problem is small enough to be reduced).
size_t SelectionMemory(size_t rows, size_t nnz, size_t columns, bool reduced);

// Receives each new best full cover (ascending candidate indices).
using CandidateCoverSink = std::function<void(const std::vector<uint32_t>& chosen)>;

// `engine` is the exact model (its ROI are the points); `poses` the candidate
// poses (candidate j = poses[j]). Progress phases "rows" (visibility of new
// rows), "selection" (with cameras and bound). Throws std::invalid_argument on
// bad options; MemoryLimitError (message says what it needs and which option to
// change) when the memory estimate exceeds memory_limit_bytes.
RowGenerationResult SelectByRowGeneration(const coverage::CoverageEngine& engine,
                                          const std::vector<geometry::Pose>& poses,
                                          const RowGenerationOptions& options,
                                          const layout::StopToken& stop,
                                          const layout::ProgressSink& progress = {},
                                          const CandidateCoverSink& on_cover = {});

}  // namespace vantage::planning
