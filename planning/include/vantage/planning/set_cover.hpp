#pragma once
// Weighted-free (unit cost) set cover / multi-cover over bitsets: which columns
// (candidate cameras) to pick so that every required element (ROI point or face
// element) is covered at least `demand` times, with as few columns as possible.
//
// Two solvers share one problem type:
//  - GreedyCover: the lazy greedy (Minoux) plus a redundancy sweep; an upper bound.
//  - SolveSetCover: greedy for a first upper bound, improved by a swap local
//    search (drop a column, repair with swaps), then the exact ILP with
//    COIN-OR CBC and lazy row generation (solve on a sample of rows, check the
//    solution on every row, add uncovered rows, re-solve). The optimum (or CBC's
//    best bound) on a subset of rows is a valid lower bound of the full problem,
//    so the result always carries a proven lower bound next to the count found.
//
// Deterministic: greedy ties go to the lowest column index; the row sample is
// drawn from `seed`; CBC runs single-threaded with its random seed set. A run
// that hits its time limit can depend on timing (documented in the result).

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "vantage/coverage/bitset.hpp"
#include "vantage/planning/planner.hpp"

namespace vantage::planning {

struct SetCoverProblem {
  size_t num_elements = 0;
  // columns[j] has size num_elements; bit e = column j covers element e.
  std::vector<coverage::Bitset> columns;
  // Every required element must be covered >= k times (k >= 1).
  int k = 1;
  // How many times one column may be picked: 1 = distinct cameras (the candidate
  // grid); k for relaxations where several cameras can fall into one cell.
  int max_uses = 1;
  // Elements that must be covered; empty = all num_elements.
  coverage::Bitset required;
  // Optional per-element demand (size num_elements) replacing k for required
  // elements (still capped by what the columns allow); empty = k everywhere.
  std::vector<int> demand;

  std::string validate() const;  // empty = OK
};

// Per-element demand after removing what cannot be met: demand[e] =
// min(want, max_uses * #columns covering e) for required e (want = k, or
// problem.demand[e] when given), 0 otherwise.
struct CoverDemand {
  std::vector<int> demand;       // per element
  coverage::Bitset active;       // demand > 0
  size_t uncoverable = 0;        // required elements that no column covers
  size_t short_of_k = 0;         // required, covered by some column but < k possible
  size_t required = 0;           // required elements
  std::vector<int> cover_count;  // #columns covering each element (saturates at 2^31)
};
CoverDemand ComputeDemand(const SetCoverProblem& problem);

struct SetCoverOptions {
  bool exact = true;            // run the ILP after greedy (else greedy only)
  double time_limit_s = 60.0;   // wall budget of the whole solve (greedy + ILP)
  uint64_t seed = 1;            // row sample and CBC's random seed
  size_t initial_rows = 200;    // rows of the first ILP (hardest + sampled)
  size_t rows_per_round = 100;  // uncovered rows added per round (at most)
  // Rows to start from (e.g. those another ILP on the same elements ended
  // with); filled up to initial_rows with hard and sampled ones.
  std::vector<size_t> row_hint;
  int max_rounds = 200;  // lazy row-generation rounds
  bool lp_only = false;  // solve LP relaxations only (bound, no ILP)
  // Swap local search (detail::SwapLocalSearch): shrinks greedy's cover
  // ("reduce and repair") and turns each ILP solution into a full cover.
  bool local_search = true;
  int64_t local_search_iterations = 20000;  // row-weighting moves per search
  // Deterministic budget per search in 64-bit word operations (their rate is in
  // docs/performance.md): unlike a time limit it gives the same result on a
  // loaded machine, so the same seed gives the same layout. 0 = unlimited.
  int64_t local_search_work = 60'000'000;
  double local_search_time_s = 30.0;  // per search; a safety cap only
  // Stop as soon as the lower bound reaches this value (0 = never): for callers
  // that only need the bound and know it cannot exceed this.
  int stop_at_lower_bound = 0;
  std::string validate() const;  // empty = OK
};

struct SetCoverResult {
  enum class Status {
    kOptimal,    // count == lower bound
    kFeasible,   // a full cover found, bound below it (time limit / round limit)
    kStopped,    // stop requested; best full cover so far (at worst greedy's)
    kNoColumns,  // no column at all while some demand is positive (not reachable:
                 // demand only counts coverable elements; kept for safety)
  };
  Status status = Status::kFeasible;
  // Chosen column indices, ascending; a column appears up to max_uses times.
  // Covers every element its demand (CoverDemand) asks for.
  std::vector<int> chosen;
  int count = 0;                   // chosen.size()
  int greedy_count = 0;            // greedy's count (the first upper bound)
  int lower_bound = 0;             // proven: no cover with fewer columns exists
  int trivial_lower_bound = 0;     // ceil(sum demand / largest column), included above
  size_t uncoverable = 0;          // required elements no column covers
  size_t short_of_k = 0;           // required elements that cannot reach k
  size_t rows_used = 0;            // rows of the last ILP
  std::vector<size_t> final_rows;  // the row set the ILP ended with (ascending)
  int rounds = 0;                  // ILP rounds solved
  bool time_limited = false;       // a limit cut a solve short (timing-dependent)
  double seconds = 0.0;
};

const char* ToString(SetCoverResult::Status status);

// Lazy greedy: repeatedly takes the column covering the most outstanding demand
// (ties: lowest index), then drops columns that became redundant (last taken
// first). Returns the cover in `chosen` (status kFeasible, lower_bound = the
// trivial bound). Not interruptible: it is fast (one pass of popcounts per
// taken column) and every planner needs its full cover as a fallback.
SetCoverResult GreedyCover(const SetCoverProblem& problem);

// Receives each new best full cover (sorted column indices), from the calling
// thread, as soon as it is found: for checkpoints of long solves.
using CoverSink = std::function<void(const std::vector<int>& chosen)>;

// Greedy, then exact ILP with lazy rows (see the file comment). Progress events
// (phase "greedy", "ilp") go to `progress` from the calling thread; `stop` may be
// null. Never returns a partial cover: if the ILP does not finish, the best full
// cover found (at worst greedy's) is returned with the best proven bound. Every
// cover handed to `on_cover` is full and smaller than the one before; the last
// one is the result's.
SetCoverResult SolveSetCover(const SetCoverProblem& problem,
                             const SetCoverOptions& options,
                             const StopToken* stop = nullptr,
                             const ProgressSink& progress = nullptr,
                             const CoverSink& on_cover = nullptr);

// True when `chosen` meets every element's demand (brute-force check).
bool MeetsDemand(const SetCoverProblem& problem, const CoverDemand& demand,
                 const std::vector<int>& chosen);

namespace detail {

// One ILP over a subset of rows, all columns (after merging columns identical on
// those rows and, for k = 1, dropping dominated ones). Exposed for tests.
struct RowIlpResult {
  bool solved = false;      // CBC returned a solution
  bool optimal = false;     // proven optimal on these rows
  double bound = 0.0;       // CBC's best possible objective (valid lower bound)
  std::vector<int> chosen;  // original column indices (with repeats)
  // lp_only: the LP solution as (representative original column, value).
  std::vector<std::pair<int, double>> fractional;
  size_t distinct_columns = 0;  // ILP variables after merging
  size_t rows_kept = 0;         // rows left after removing implied (dominated) ones
};
RowIlpResult SolveRowIlp(const SetCoverProblem& problem, const std::vector<int>& demand,
                         const std::vector<size_t>& rows, const std::vector<int>& start,
                         double time_limit_s, uint64_t seed, bool lp_only,
                         const StopToken* stop);

// Fixed-size local search: swaps one chosen column for any other while that
// lowers the number of elements whose demand is unmet (best improvement, ties
// to the lowest position and column); from the local minimum, up to
// max_iterations of a row-weighting swap search (elements that stay short gain
// weight; seeded random choice of the short element to fix). Returns the best
// state seen, sorted.
struct LocalSearchOptions {
  int64_t max_iterations = 20000;  // row-weighting iterations
  int64_t max_work = 0;            // word operations of the weighted phase, 0 = no cap
  uint64_t seed = 1;
  double time_limit_s = 10.0;
};
struct LocalSearchResult {
  std::vector<int> chosen;
  size_t unmet = 0;  // elements short of their demand
  int swaps = 0;     // moves made (descent + weighted)
  int kicks = 0;     // moves of the weighted phase
};
LocalSearchResult SwapLocalSearch(const SetCoverProblem& problem,
                                  const std::vector<int>& demand, std::vector<int> chosen,
                                  const LocalSearchOptions& options,
                                  const StopToken* stop);

}  // namespace detail

}  // namespace vantage::planning
