#include "vantage/planning/set_cover.hpp"

#include <malloc.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <CbcEventHandler.hpp>
#include <CbcModel.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <queue>
#include <random>
#include <tuple>

#include "run_helpers.hpp"

namespace vantage::planning {

using detail::SecondsSince;

namespace {

using Clock = std::chrono::steady_clock;
using coverage::Bitset;

bool StopRequested(const StopToken* stop) { return stop && stop->stop_requested(); }

// Tells CBC to stop at the next node when the caller asked to stop.
class StopEventHandler : public CbcEventHandler {
 public:
  explicit StopEventHandler(const StopToken* stop) : stop_(stop) {}
  CbcAction event(CbcEvent) override { return StopRequested(stop_) ? stop : noAction; }
  CbcEventHandler* clone() const override { return new StopEventHandler(*this); }

 private:
  const StopToken* stop_;
};

// Calls f(e) for every element e of `column`, ascending (no index vector).
template <typename F>
void ForEachElement(const Bitset& column, F&& f) {
  const auto& words = column.words();
  for (size_t w = 0; w < words.size(); ++w) {
    uint64_t bits = words[w];
    while (bits) {
      f(w * 64 + static_cast<size_t>(std::countr_zero(bits)));
      bits &= bits - 1;
    }
  }
}

// Elements of `problem` whose demand `chosen` leaves unmet (ascending).
std::vector<size_t> UnmetElements(const SetCoverProblem& problem,
                                  const std::vector<int>& demand,
                                  const std::vector<int>& chosen) {
  std::vector<int> residual = demand;
  for (int j : chosen)
    ForEachElement(problem.columns[j], [&](size_t e) {
      if (residual[e] > 0) --residual[e];
    });
  std::vector<size_t> unmet;
  for (size_t e = 0; e < residual.size(); ++e)
    if (residual[e] > 0) unmet.push_back(e);
  return unmet;
}

// Greedy completion of `chosen` (a partial multi-cover) plus the redundancy sweep.
// Deterministic: largest outstanding demand covered first, ties by lowest index.
// Not interruptible (it takes milliseconds): every caller gets a full cover.
std::vector<int> GreedyComplete(const SetCoverProblem& problem,
                                const std::vector<int>& demand, std::vector<int> chosen) {
  const size_t n = problem.columns.size();
  std::vector<int> residual = demand;
  std::vector<int> uses(n, 0);
  Bitset needy(problem.num_elements);
  auto take = [&](int j) {
    ++uses[j];
    ForEachElement(problem.columns[j], [&](size_t e) {
      if (residual[e] > 0 && --residual[e] == 0) needy.Reset(e);
    });
  };
  for (size_t e = 0; e < residual.size(); ++e)
    if (residual[e] > 0) needy.Set(e);
  for (int j : chosen) take(j);

  // Max-heap of (stale gain, -index): stale gains only over-estimate (coverage
  // is submodular), so a popped column whose fresh gain still beats the top is
  // the true best, and the lowest index among equal gains.
  using Entry = std::pair<size_t, int>;  // gain, -index
  std::priority_queue<Entry> heap;
  for (size_t j = 0; j < n; ++j) {
    if (uses[j] >= problem.max_uses) continue;
    const size_t g = problem.columns[j].CountAnd(needy);
    if (g > 0) heap.push({g, -static_cast<int>(j)});
  }
  while (needy.any() && !heap.empty()) {
    const auto [stale, neg_j] = heap.top();
    heap.pop();
    const int j = -neg_j;
    const size_t g = problem.columns[j].CountAnd(needy);
    if (g == 0) continue;
    if (!heap.empty() && Entry{g, neg_j} < heap.top()) {
      heap.push({g, neg_j});
      continue;
    }
    chosen.push_back(j);
    take(j);
    if (uses[j] < problem.max_uses) {
      const size_t g2 = problem.columns[j].CountAnd(needy);
      if (g2 > 0) heap.push({g2, neg_j});
    }
  }
  if (needy.any()) return {};  // demand not reachable (inconsistent demand)

  // Redundancy sweep, last taken first: drop a column when every element it
  // covers stays at or above its demand without it.
  std::vector<int> count(problem.num_elements, 0);
  for (int j : chosen)
    for (size_t e : problem.columns[j].Indices()) ++count[e];
  std::vector<bool> keep(chosen.size(), true);
  for (size_t i = chosen.size(); i-- > 0;) {
    const auto idx = problem.columns[chosen[i]].Indices();
    bool redundant = true;
    for (size_t e : idx)
      if (count[e] - 1 < demand[e]) {
        redundant = false;
        break;
      }
    if (redundant) {
      keep[i] = false;
      for (size_t e : idx) --count[e];
    }
  }
  std::vector<int> out;
  for (size_t i = 0; i < chosen.size(); ++i)
    if (keep[i]) out.push_back(chosen[i]);
  std::sort(out.begin(), out.end());
  return out;
}

// Per-demand-level masks of the active elements: level[t - 1] = elements whose
// demand is t.
std::vector<Bitset> DemandLevels(size_t m, const std::vector<int>& demand) {
  int top = 0;
  for (int d : demand) top = std::max(top, d);
  std::vector<Bitset> level(top, Bitset(m));
  for (size_t e = 0; e < m; ++e)
    if (demand[e] > 0) level[demand[e] - 1].Set(e);
  return level;
}

// M = elements that are short by exactly one if `skip` (a position of chosen, or
// -1) is removed, i.e. that one more column would satisfy; returns the number of
// elements short (by any amount) without `skip`.
size_t ShortMask(const SetCoverProblem& problem, const std::vector<Bitset>& level,
                 const std::vector<int>& chosen, int skip, Bitset* m_out,
                 std::vector<Bitset>* g) {
  const size_t m = problem.num_elements;
  const int top = static_cast<int>(level.size());
  // g[t] = elements covered >= t times by the chosen columns except `skip`;
  // g[0] = everything.
  g->assign(top + 1, Bitset(m));
  (*g)[0].SetAll();
  for (size_t i = 0; i < chosen.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    const Bitset& col = problem.columns[chosen[i]];
    for (int t = top; t >= 1; --t) {
      Bitset add = (*g)[t - 1];
      add.And(col);
      (*g)[t].Or(add);
    }
  }
  Bitset& out = *m_out;
  out = Bitset(m);
  size_t short_count = 0;
  for (int t = 1; t <= top; ++t) {
    Bitset n_t = level[t - 1];
    n_t.AndNot((*g)[t]);  // demand t, covered < t times
    short_count += n_t.Count();
    n_t.And((*g)[t - 1]);  // ... and exactly t - 1 times
    out.Or(n_t);
  }
  return short_count;
}

}  // namespace

namespace detail {

// Row-weighting swap search at a fixed number of columns (after Gao, Weise and
// Li's RWLS for unicost set cover): every iteration removes the column whose
// loss (weights of the elements it would leave short) is smallest, then adds,
// among the columns covering a random short element, the one whose gain
// (weights of short elements it covers) is largest; the weights of the elements
// still short then grow by one, which steers the search out of local minima.
// The column just added is not removed next, the one just removed is not
// re-added at once; ties go to the column touched longest ago, then the lowest
// index. Returns the state with the fewest short elements (sorted).
LocalSearchResult WeightedSwapSearch(const SetCoverProblem& problem,
                                     const std::vector<int>& demand,
                                     std::vector<int> chosen,
                                     const LocalSearchOptions& options,
                                     double time_limit_s, const StopToken* stop) {
  const auto t0 = Clock::now();
  const size_t m = problem.num_elements;
  const size_t n = problem.columns.size();
  std::vector<int> count(m, 0), weight(m, 1), uses(n, 0);
  std::vector<int64_t> stamp(n, -1);
  // Short elements: a list with positions for O(1) insert/erase.
  std::vector<uint32_t> short_list;
  std::vector<int32_t> short_pos(m, -1);
  auto mark = [&](size_t e) {
    const bool is_short = count[e] < demand[e];
    if (is_short && short_pos[e] < 0) {
      short_pos[e] = static_cast<int32_t>(short_list.size());
      short_list.push_back(static_cast<uint32_t>(e));
    } else if (!is_short && short_pos[e] >= 0) {
      const uint32_t last = short_list.back();
      short_list[short_pos[e]] = last;
      short_pos[last] = short_pos[e];
      short_list.pop_back();
      short_pos[e] = -1;
    }
  };
  auto for_bits = [&](int j, auto&& f) { ForEachElement(problem.columns[j], f); };
  for (int j : chosen) {
    ++uses[j];
    for_bits(j, [&](size_t e) { ++count[e]; });
  }
  for (size_t e = 0; e < m; ++e) mark(e);
  LocalSearchResult best;
  best.chosen = chosen;
  best.unmet = short_list.size();
  std::mt19937_64 rng(options.seed ^ 0x5DEECE66Dull);
  int last_added = -1, last_removed = -1;
  std::vector<int> candidates;
  std::vector<uint64_t> short_bits(coverage::Bitset::WordsFor(m), 0);
  std::vector<uint32_t> short_words;
  const int64_t column_words = static_cast<int64_t>(coverage::Bitset::WordsFor(m));
  int64_t work = 0;
  for (int64_t it = 0; it < options.max_iterations && !short_list.empty(); ++it) {
    if (options.max_work > 0 && work > options.max_work) break;
    if ((it & 63) == 0 && (StopRequested(stop) || SecondsSince(t0) > time_limit_s)) break;
    // Work of this iteration: the chosen columns' words (loss), a scan of the
    // candidate list, the short words of each candidate (gain).
    work +=
        static_cast<int64_t>(chosen.size() + 2) * column_words + static_cast<int64_t>(n);
    // Remove: smallest weighted loss.
    int out = -1;
    int64_t out_loss = 0;
    for (size_t i = 0; i < chosen.size(); ++i) {
      const int j = chosen[i];
      if (j == last_added && chosen.size() > 1) continue;
      int64_t loss = 0;
      for_bits(j, [&](size_t e) {
        if (demand[e] > 0 && count[e] <= demand[e]) loss += weight[e];
      });
      if (out < 0 || loss < out_loss ||
          (loss == out_loss && stamp[j] < stamp[chosen[out]])) {
        out = static_cast<int>(i);
        out_loss = loss;
      }
    }
    const int removed = chosen[out];
    --uses[removed];
    for_bits(removed, [&](size_t e) {
      --count[e];
      mark(e);
    });
    stamp[removed] = it;
    // Add: among the columns covering a random short element, largest gain.
    const size_t e0 = short_list[rng() % short_list.size()];
    candidates.clear();
    for (size_t j = 0; j < n; ++j)
      if (problem.columns[j].Test(e0) && uses[j] < problem.max_uses &&
          static_cast<int>(j) != removed)
        candidates.push_back(static_cast<int>(j));
    if (candidates.empty()) candidates.push_back(removed);  // nothing else covers e0
    // Gains over the words that hold short elements only (they cluster where
    // the removed column was the only one looking).
    short_words.clear();
    std::fill(short_bits.begin(), short_bits.end(), 0);
    for (uint32_t e : short_list) short_bits[e >> 6] |= uint64_t{1} << (e & 63);
    for (size_t w = 0; w < short_bits.size(); ++w)
      if (short_bits[w]) short_words.push_back(static_cast<uint32_t>(w));
    work += static_cast<int64_t>(candidates.size() * short_words.size());
    int in = -1;
    int64_t in_gain = -1;
    for (int j : candidates) {
      int64_t gain = 0;
      const uint64_t* cw = problem.columns[j].words().data();
      for (uint32_t w : short_words) {
        uint64_t bits = cw[w] & short_bits[w];
        while (bits) {
          gain += weight[w * 64 + static_cast<size_t>(std::countr_zero(bits))];
          bits &= bits - 1;
        }
      }
      if (gain > in_gain || (gain == in_gain && stamp[j] < stamp[in])) {
        in = j;
        in_gain = gain;
      }
    }
    chosen[out] = in;
    ++uses[in];
    for_bits(in, [&](size_t e) {
      ++count[e];
      mark(e);
    });
    stamp[in] = it;
    last_added = in;
    last_removed = removed;
    ++best.swaps;
    for (uint32_t e : short_list) ++weight[e];
    if (short_list.size() < best.unmet) {
      best.unmet = short_list.size();
      best.chosen = chosen;
    }
  }
  (void)last_removed;
  best.kicks = static_cast<int>(best.swaps);
  std::sort(best.chosen.begin(), best.chosen.end());
  return best;
}

LocalSearchResult SwapLocalSearch(const SetCoverProblem& problem,
                                  const std::vector<int>& demand, std::vector<int> chosen,
                                  const LocalSearchOptions& options,
                                  const StopToken* stop) {
  const auto t0 = Clock::now();
  const size_t n = problem.columns.size();
  const std::vector<Bitset> level = DemandLevels(problem.num_elements, demand);
  std::vector<Bitset> g;
  Bitset mask;
  std::vector<int> uses(n, 0);
  for (int j : chosen) ++uses[j];
  LocalSearchResult best;
  best.chosen = chosen;
  best.unmet = ShortMask(problem, level, chosen, -1, &mask, &g);
  size_t current = best.unmet;
  std::vector<size_t> gain, base;
  std::vector<Bitset> masks;
  std::vector<int> scan;
  int kicks = 0;
  auto out_of_time = [&] {
    return StopRequested(stop) || SecondsSince(t0) > options.time_limit_s;
  };
  for (;;) {
    if (current == 0 || chosen.empty() || out_of_time()) break;
    // Best swap over every position and every column (ties: lowest position,
    // then lowest column). One pass over the columns evaluates all positions'
    // masks (a column is read from memory once per step; the masks stay in
    // cache), in parallel over columns (pure: the split does not matter).
    const size_t v = chosen.size();
    masks.resize(v);
    base.resize(v);
    for (size_t i = 0; i < v; ++i)
      base[i] = ShortMask(problem, level, chosen, static_cast<int>(i), &masks[i], &g);
    // A swap can only lower the short count if the new column covers an
    // element that is short now; when those are few, only such columns are
    // scanned (found by reading just the short elements' words).
    ShortMask(problem, level, chosen, -1, &mask, &g);
    Bitset short_now(problem.num_elements);
    for (size_t t = 1; t < g.size(); ++t) {
      Bitset s_t = level[t - 1];
      s_t.AndNot(g[t]);
      short_now.Or(s_t);
    }
    std::vector<uint32_t> short_words;
    for (size_t w = 0; w < short_now.num_words(); ++w)
      if (short_now.words()[w]) short_words.push_back(static_cast<uint32_t>(w));
    scan.clear();
    if (short_words.size() <= 64) {
      for (size_t j = 0; j < n; ++j) {
        const uint64_t* cw = problem.columns[j].words().data();
        for (uint32_t w : short_words)
          if (cw[w] & short_now.words()[w]) {
            scan.push_back(static_cast<int>(j));
            break;
          }
      }
    } else {
      scan.resize(n);
      std::iota(scan.begin(), scan.end(), 0);
    }
    const size_t ns = scan.size();
    gain.assign(ns * v, 0);
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, ns, 256),
        [&](const tbb::blocked_range<size_t>& range) {
          for (size_t q = range.begin(); q < range.end(); ++q) {
            const int j = scan[q];
            for (size_t i = 0; i < v; ++i) {
              const int free_uses = problem.max_uses - uses[j] + (j == chosen[i]);
              gain[q * v + i] = free_uses > 0 ? problem.columns[j].CountAnd(masks[i]) : 0;
            }
          }
        });
    size_t best_unmet = current;
    int best_pos = -1, best_col = -1;
    for (size_t i = 0; i < v; ++i)
      for (size_t q = 0; q < ns; ++q) {
        const int j = scan[q];
        if (j == chosen[i]) continue;
        const size_t after = base[i] - std::min(base[i], gain[q * v + i]);
        if (after < best_unmet) {
          best_unmet = after;
          best_pos = static_cast<int>(i);
          best_col = j;
        }
      }
    if (best_pos >= 0) {
      --uses[chosen[best_pos]];
      ++uses[best_col];
      chosen[best_pos] = best_col;
      current = best_unmet;
      ++best.swaps;
      if (current < best.unmet) {
        best.unmet = current;
        best.chosen = chosen;
      }
      continue;
    }
    break;  // a local minimum of the plain swap descent
  }
  // From the local minimum: the row-weighting search.
  if (current > 0 && !chosen.empty() && options.max_iterations > 0 && !out_of_time()) {
    LocalSearchResult w =
        WeightedSwapSearch(problem, demand, best.chosen, options,
                           options.time_limit_s - SecondsSince(t0), stop);
    best.swaps += w.swaps;
    kicks = w.kicks;
    if (w.unmet < best.unmet) {
      best.unmet = w.unmet;
      best.chosen = std::move(w.chosen);
    }
  }
  best.kicks = kicks;
  std::sort(best.chosen.begin(), best.chosen.end());
  return best;
}

}  // namespace detail

namespace {

// Adds columns to `chosen` (largest outstanding demand covered first, ties to
// the lowest index) until it has `size` columns or meets every demand.
std::vector<int> PadGreedy(const SetCoverProblem& problem, const std::vector<int>& demand,
                           std::vector<int> chosen, size_t size) {
  std::vector<int> residual = demand;
  std::vector<int> uses(problem.columns.size(), 0);
  Bitset needy(problem.num_elements);
  auto take = [&](int j) {
    ++uses[j];
    for (size_t e : problem.columns[j].Indices())
      if (residual[e] > 0 && --residual[e] == 0) needy.Reset(e);
  };
  for (size_t e = 0; e < residual.size(); ++e)
    if (residual[e] > 0) needy.Set(e);
  for (int j : chosen) take(j);
  while (chosen.size() < size && needy.any()) {
    int best = -1;
    size_t best_gain = 0;
    for (size_t j = 0; j < problem.columns.size(); ++j) {
      if (uses[j] >= problem.max_uses) continue;
      const size_t g = problem.columns[j].CountAnd(needy);
      if (g > best_gain) {
        best_gain = g;
        best = static_cast<int>(j);
      }
    }
    if (best < 0) break;
    chosen.push_back(best);
    take(best);
  }
  return chosen;
}

int CeilBound(double bound) {
  if (!std::isfinite(bound) || bound <= 0.0) return 0;
  return static_cast<int>(std::ceil(bound - 1e-6));
}

// CBC keeps some global state (message tables, statics in heuristics); one
// solve at a time keeps it safe if planners ever run concurrently.
std::mutex& CbcMutex() {
  static std::mutex m;
  return m;
}

// CBC's strong branching copies its LU factorisation for every probe; with
// glibc's default trim threshold each copy returns its memory to the OS and
// takes it back (sbrk), which made small ILPs several times slower
// (docs/performance.md). Keeping up to 64 MB of freed heap is harmless for this
// program.
void TuneAllocatorOnce() {
#ifdef __GLIBC__
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    mallopt(M_TOP_PAD, 16 << 20);
  });
#endif
}

}  // namespace

std::string SetCoverProblem::validate() const {
  if (k < 1) return "k must be >= 1 (got " + std::to_string(k) + ")";
  if (max_uses < 1) return "max_uses must be >= 1 (got " + std::to_string(max_uses) + ")";
  for (size_t j = 0; j < columns.size(); ++j)
    if (columns[j].size() != num_elements)
      return "column " + std::to_string(j) + " has " + std::to_string(columns[j].size()) +
             " bits, expected " + std::to_string(num_elements);
  if (!demand.empty() && demand.size() != num_elements)
    return "demand has " + std::to_string(demand.size()) + " entries, expected " +
           std::to_string(num_elements);
  for (int v : demand)
    if (v < 0) return "demand must be >= 0";
  if (required.size() != 0 && required.size() != num_elements)
    return "required mask has " + std::to_string(required.size()) + " bits, expected " +
           std::to_string(num_elements);
  if (columns.size() > static_cast<size_t>(std::numeric_limits<int>::max() / 2))
    return "too many columns";
  return {};
}

std::string SetCoverOptions::validate() const {
  if (!(time_limit_s > 0.0) || !std::isfinite(time_limit_s))
    return "time limit must be a positive number of seconds";
  if (initial_rows == 0) return "initial_rows must be positive";
  if (rows_per_round == 0) return "rows_per_round must be positive";
  if (max_rounds < 1) return "max_rounds must be >= 1";
  return {};
}

const char* ToString(SetCoverResult::Status status) {
  switch (status) {
    case SetCoverResult::Status::kOptimal:
      return "optimal";
    case SetCoverResult::Status::kFeasible:
      return "feasible";
    case SetCoverResult::Status::kStopped:
      return "stopped";
    case SetCoverResult::Status::kNoColumns:
      return "no-columns";
  }
  return "unknown";
}

CoverDemand ComputeDemand(const SetCoverProblem& problem) {
  CoverDemand d;
  const size_t m = problem.num_elements;
  d.cover_count.assign(m, 0);
  for (const Bitset& col : problem.columns)
    ForEachElement(col, [&](size_t e) {
      if (d.cover_count[e] < std::numeric_limits<int>::max()) ++d.cover_count[e];
    });
  d.demand.assign(m, 0);
  d.active = Bitset(m);
  const bool all = problem.required.size() == 0;
  for (size_t e = 0; e < m; ++e) {
    if (!all && !problem.required.Test(e)) continue;
    const int want = problem.demand.empty() ? problem.k : problem.demand[e];
    if (want <= 0) continue;
    ++d.required;
    const int64_t possible =
        static_cast<int64_t>(d.cover_count[e]) * static_cast<int64_t>(problem.max_uses);
    if (possible == 0) {
      ++d.uncoverable;
      continue;
    }
    if (possible < want) ++d.short_of_k;
    d.demand[e] = static_cast<int>(std::min<int64_t>(want, possible));
    d.active.Set(e);
  }
  return d;
}

bool MeetsDemand(const SetCoverProblem& problem, const CoverDemand& demand,
                 const std::vector<int>& chosen) {
  for (int j : chosen)
    if (j < 0 || static_cast<size_t>(j) >= problem.columns.size()) return false;
  std::vector<int> uses(problem.columns.size(), 0);
  for (int j : chosen)
    if (++uses[j] > problem.max_uses) return false;
  return UnmetElements(problem, demand.demand, chosen).empty();
}

namespace {

int TrivialBound(const SetCoverProblem& problem, const CoverDemand& d) {
  uint64_t total = 0;
  for (int v : d.demand) total += static_cast<uint64_t>(v);
  if (total == 0) return 0;
  size_t largest = 0;
  for (const Bitset& col : problem.columns)
    largest = std::max(largest, col.CountAnd(d.active));
  if (largest == 0) return 0;
  return static_cast<int>((total + largest - 1) / largest);
}

}  // namespace

SetCoverResult GreedyCover(const SetCoverProblem& problem) {
  const auto t0 = Clock::now();
  SetCoverResult r;
  const CoverDemand d = ComputeDemand(problem);
  r.uncoverable = d.uncoverable;
  r.short_of_k = d.short_of_k;
  r.trivial_lower_bound = TrivialBound(problem, d);
  r.lower_bound = r.trivial_lower_bound;
  r.chosen = GreedyComplete(problem, d.demand, {});
  if (r.chosen.empty() && d.active.any()) {
    r.status = SetCoverResult::Status::kNoColumns;
  } else {
    r.status = r.lower_bound >= static_cast<int>(r.chosen.size())
                   ? SetCoverResult::Status::kOptimal
                   : SetCoverResult::Status::kFeasible;
  }
  r.count = static_cast<int>(r.chosen.size());
  r.greedy_count = r.count;
  r.seconds = SecondsSince(t0);
  return r;
}

namespace {

// ---- SolveRowIlp's steps -------------------------------------------------------------

// Every column projected onto `rows`: column j's bits in proj[j * rw, (j + 1) * rw).
std::vector<uint64_t> ProjectColumns(const SetCoverProblem& problem,
                                     const std::vector<size_t>& rows, size_t rw) {
  const size_t n = problem.columns.size();
  const size_t nr = rows.size();
  std::vector<uint64_t> proj(n * rw, 0);
  for (size_t j = 0; j < n; ++j) {
    const auto& words = problem.columns[j].words();
    uint64_t* p = &proj[j * rw];
    for (size_t i = 0; i < nr; ++i) {
      const size_t e = rows[i];
      if ((words[e >> 6] >> (e & 63)) & 1u) p[i >> 6] |= uint64_t{1} << (i & 63);
    }
  }
  return proj;
}

// Row dominance: row b is implied by row a when every column covering a also
// covers b and demand(a) >= demand(b); implied rows are cleared from the
// projection and get no constraint (the ILP optimum on the rest is the same).
// Returns the cleared rows' bit mask; *rows_kept counts the others.
std::vector<uint64_t> ClearImpliedRows(const std::vector<int>& demand,
                                       const std::vector<size_t>& rows, size_t n,
                                       size_t rw, std::vector<uint64_t>* proj_io,
                                       size_t* rows_kept) {
  std::vector<uint64_t>& proj = *proj_io;
  const size_t nr = rows.size();
  std::vector<uint64_t> clear(rw, 0);
  const size_t cw = (n + 63) / 64;
  std::vector<uint64_t> cols(nr * cw, 0);
  for (size_t j = 0; j < n; ++j) {
    const uint64_t* p = &proj[j * rw];
    for (size_t w = 0; w < rw; ++w) {
      uint64_t bits = p[w];
      while (bits) {
        const size_t i = w * 64 + static_cast<size_t>(std::countr_zero(bits));
        bits &= bits - 1;
        cols[i * cw + (j >> 6)] |= uint64_t{1} << (j & 63);
      }
    }
  }
  std::vector<size_t> pop(nr, 0);
  for (size_t i = 0; i < nr; ++i)
    for (size_t w = 0; w < cw; ++w)
      pop[i] += static_cast<size_t>(std::popcount(cols[i * cw + w]));
  std::vector<size_t> order(nr);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return pop[a] < pop[b]; });
  std::vector<size_t> kept;
  for (size_t b : order) {
    const uint64_t* cb = &cols[b * cw];
    bool implied = false;
    for (size_t a : kept) {
      if (demand[rows[a]] < demand[rows[b]]) continue;
      const uint64_t* ca = &cols[a * cw];
      bool subset = true;
      for (size_t w = 0; w < cw && subset; ++w) subset = (ca[w] & ~cb[w]) == 0;
      if (subset) {
        implied = true;
        break;
      }
    }
    if (implied)
      clear[b >> 6] |= uint64_t{1} << (b & 63);
    else
      kept.push_back(b);
  }
  *rows_kept = kept.size();
  for (size_t j = 0; j < n; ++j)
    for (size_t w = 0; w < rw; ++w) proj[j * rw + w] &= ~clear[w];
  return clear;
}

// Columns identical on the rows, merged into classes.
struct ColumnClasses {
  std::vector<std::vector<int>> members;  // class -> original columns, ascending
  std::vector<int> class_of;              // column -> class (-1: covers no row)
};

// Sorts the non-empty projected columns by content, then index; classes are
// ordered by their smallest member (deterministic).
ColumnClasses MergeIdenticalColumns(const std::vector<uint64_t>& proj, size_t n,
                                    size_t rw) {
  auto row_of = [&](size_t j) { return &proj[j * rw]; };
  auto empty = [&](size_t j) {
    const uint64_t* p = row_of(j);
    for (size_t w = 0; w < rw; ++w)
      if (p[w]) return false;
    return true;
  };
  std::vector<int> order;
  for (size_t j = 0; j < n; ++j)
    if (!empty(j)) order.push_back(static_cast<int>(j));
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const int c = std::memcmp(row_of(a), row_of(b), rw * sizeof(uint64_t));
    return c != 0 ? c < 0 : a < b;
  });
  ColumnClasses k;
  std::vector<std::vector<int>>& members = k.members;
  k.class_of.assign(n, -1);
  for (size_t i = 0; i < order.size(); ++i) {
    if (i == 0 ||
        std::memcmp(row_of(order[i]), row_of(order[i - 1]), rw * sizeof(uint64_t)) != 0)
      members.emplace_back();
    members.back().push_back(order[i]);
    k.class_of[order[i]] = static_cast<int>(members.size()) - 1;
  }
  std::vector<int> perm(members.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::sort(perm.begin(), perm.end(),
            [&](int a, int b) { return members[a].front() < members[b].front(); });
  std::vector<std::vector<int>> sorted(members.size());
  for (size_t c = 0; c < perm.size(); ++c) sorted[c] = std::move(members[perm[c]]);
  members = std::move(sorted);
  for (size_t c = 0; c < members.size(); ++c)
    for (int j : members[c]) k.class_of[j] = static_cast<int>(c);
  return k;
}

// Demand 1 everywhere: a class whose rows are a subset of another's is never
// needed (with higher demands both may be). dominator[c] = the class that
// covers c's rows, -1 for kept classes.
std::vector<int> DominatedClasses(const ColumnClasses& k,
                                  const std::vector<uint64_t>& proj, size_t rw,
                                  int max_demand) {
  const size_t nc = k.members.size();
  auto cls_row = [&](size_t c) { return &proj[k.members[c].front() * rw]; };
  std::vector<int> dominator(nc, -1);  // -1: kept
  if (max_demand > 1) return dominator;
  std::vector<int> by_size(nc);
  std::vector<int> pop(nc, 0);
  std::vector<uint64_t> sig(nc, 0);
  for (size_t c = 0; c < nc; ++c) {
    const uint64_t* p = cls_row(c);
    for (size_t w = 0; w < rw; ++w) {
      pop[c] += std::popcount(p[w]);
      sig[c] |= p[w];
    }
  }
  std::iota(by_size.begin(), by_size.end(), 0);
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](int a, int b) { return pop[a] > pop[b]; });
  std::vector<int> kept;
  for (int c : by_size) {
    const uint64_t* p = cls_row(c);
    for (int d : kept) {
      if ((sig[c] & ~sig[d]) != 0 || pop[d] < pop[c]) continue;
      const uint64_t* q = cls_row(d);
      bool subset = true;
      for (size_t w = 0; w < rw && subset; ++w) subset = (p[w] & ~q[w]) == 0;
      if (subset) {
        dominator[c] = d;
        break;
      }
    }
    if (dominator[c] < 0) kept.push_back(c);
  }
  return dominator;
}

// Back to original columns: for each copy of a used class (x[v] copies of class
// var_class[v]), the member that covers the most outstanding demand on all rows
// (bounded effort per class). Ascending.
std::vector<int> ChooseMembers(const SetCoverProblem& problem,
                               const std::vector<int>& demand, const ColumnClasses& k,
                               const std::vector<int>& var_class,
                               const std::vector<double>& x) {
  std::vector<int> chosen;
  std::vector<int> residual = demand;
  Bitset needy(problem.num_elements);
  for (size_t e = 0; e < residual.size(); ++e)
    if (residual[e] > 0) needy.Set(e);
  std::vector<int> uses(problem.columns.size(), 0);
  constexpr size_t kMaxScored = 128;
  for (size_t v = 0; v < var_class.size(); ++v) {
    const int copies = static_cast<int>(std::lround(x[v]));
    const auto& mem = k.members[var_class[v]];
    for (int copy = 0; copy < copies; ++copy) {
      int best = -1;
      size_t best_gain = 0;
      for (size_t i = 0; i < mem.size() && i < kMaxScored; ++i) {
        const int j = mem[i];
        if (uses[j] >= problem.max_uses) continue;
        const size_t g = problem.columns[j].CountAnd(needy);
        if (best < 0 || g > best_gain) {
          best = j;
          best_gain = g;
        }
      }
      if (best < 0)
        for (int j : mem)
          if (uses[j] < problem.max_uses) {
            best = j;
            break;
          }
      if (best < 0) continue;  // cannot happen: col_ub <= members * max_uses
      ++uses[best];
      chosen.push_back(best);
      for (size_t e : problem.columns[best].Indices())
        if (residual[e] > 0 && --residual[e] == 0) needy.Reset(e);
    }
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

}  // namespace

namespace detail {

RowIlpResult SolveRowIlp(const SetCoverProblem& problem, const std::vector<int>& demand,
                         const std::vector<size_t>& rows, const std::vector<int>& start,
                         double time_limit_s, uint64_t seed, bool lp_only,
                         const StopToken* stop) {
  RowIlpResult out;
  const size_t n = problem.columns.size();
  const size_t nr = rows.size();
  const size_t rw = std::max<size_t>(1, (nr + 63) / 64);
  if (nr == 0) {
    out.solved = out.optimal = true;
    return out;
  }

  std::vector<uint64_t> proj = ProjectColumns(problem, rows, rw);
  const std::vector<uint64_t> clear =
      ClearImpliedRows(demand, rows, n, rw, &proj, &out.rows_kept);
  const ColumnClasses classes = MergeIdenticalColumns(proj, n, rw);
  const std::vector<std::vector<int>>& members = classes.members;
  const std::vector<int>& class_of = classes.class_of;
  const size_t nc = members.size();
  auto cls_row = [&](size_t c) { return &proj[members[c].front() * rw]; };

  int max_demand = 0;
  for (size_t e : rows) max_demand = std::max(max_demand, demand[e]);
  const std::vector<int> dominator = DominatedClasses(classes, proj, rw, max_demand);
  std::vector<int> var_class;  // ILP variable -> class
  std::vector<int> var_of(nc, -1);
  for (size_t c = 0; c < nc; ++c)
    if (dominator[c] < 0) {
      var_of[c] = static_cast<int>(var_class.size());
      var_class.push_back(static_cast<int>(c));
    }
  const int nv = static_cast<int>(var_class.size());
  out.distinct_columns = static_cast<size_t>(nv);

  // Column-ordered matrix.
  std::vector<CoinBigIndex> starts{0};
  std::vector<int> index;
  std::vector<double> value;
  std::vector<double> col_lb(nv, 0.0), col_ub(nv), obj(nv, 1.0);
  for (int v = 0; v < nv; ++v) {
    const int c = var_class[v];
    const uint64_t* p = cls_row(c);
    for (size_t w = 0; w < rw; ++w) {
      uint64_t bits = p[w];
      while (bits) {
        index.push_back(static_cast<int>(w * 64 + std::countr_zero(bits)));
        value.push_back(1.0);
        bits &= bits - 1;
      }
    }
    starts.push_back(static_cast<CoinBigIndex>(index.size()));
    const int64_t cap =
        static_cast<int64_t>(members[c].size()) * static_cast<int64_t>(problem.max_uses);
    col_ub[v] = static_cast<double>(std::min<int64_t>(std::max(1, max_demand), cap));
  }
  std::vector<double> row_lb(nr), row_ub(nr, COIN_DBL_MAX);
  for (size_t i = 0; i < nr; ++i)
    row_lb[i] = ((clear[i >> 6] >> (i & 63)) & 1u) ? 0.0 : demand[rows[i]];
  std::vector<int> lengths(nv);
  for (int v = 0; v < nv; ++v) lengths[v] = static_cast<int>(starts[v + 1] - starts[v]);
  CoinPackedMatrix matrix(true, static_cast<int>(nr), nv,
                          static_cast<CoinBigIndex>(index.size()), value.data(),
                          index.data(), starts.data(), lengths.data());

  // MIP start: the caller's full cover, mapped to classes (dominated classes to
  // their dominator, which covers a superset of these rows).
  std::vector<double> start_x(nv, 0.0);
  bool have_start = !start.empty();
  for (int j : start) {
    int c = class_of[j];
    if (c < 0) continue;  // covers none of these rows
    while (dominator[c] >= 0) c = dominator[c];
    start_x[var_of[c]] = std::min(start_x[var_of[c]] + 1.0, col_ub[var_of[c]]);
  }

  std::lock_guard<std::mutex> lock(CbcMutex());
  TuneAllocatorOnce();
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  solver.setHintParam(OsiDoReducePrint, true, OsiHintTry);
  solver.loadProblem(matrix, col_lb.data(), col_ub.data(), obj.data(), row_lb.data(),
                     row_ub.data());
  if (!lp_only)
    for (int v = 0; v < nv; ++v) solver.setInteger(v);

  std::vector<double> x;
  if (lp_only) {
    solver.initialSolve();
    if (!solver.isProvenOptimal()) return out;
    out.bound = solver.getObjValue();
    out.solved = true;
    out.optimal = true;
    const double* sol = solver.getColSolution();
    for (int v = 0; v < nv; ++v)
      if (sol[v] > 1e-9)
        out.fractional.emplace_back(members[var_class[v]].front(), sol[v]);
    return out;
  } else {
    CbcModel model(solver);
    model.setLogLevel(0);
    model.messageHandler()->setLogLevel(0);
    model.solver()->messageHandler()->setLogLevel(0);
    model.setRandomSeed(static_cast<int>(seed % 2147483647u) + 1);
    model.setUseElapsedTime(true);
    model.setMaximumSeconds(std::max(0.01, time_limit_s));
    model.setCutoffIncrement(1.0 - 1e-6);  // unit costs: objectives are integers
    model.setNumberThreads(0);
    // Lean branch and bound: on these set-cover ILPs (a few hundred rows, a few
    // thousand columns, integral unit objective) cut generators, heuristics and
    // strong branching cost more than they save (measured on the seed lab's
    // row subsets: docs/performance.md). The MIP start gives the cutoff.
    model.setNumberStrong(0);
    model.setNumberBeforeTrust(0);
    StopEventHandler handler(stop);
    model.passInEventHandler(&handler);
    if (have_start) {
      double start_obj = 0.0;
      for (double v : start_x) start_obj += v;
      model.setBestSolution(start_x.data(), nv, start_obj, true);
    }
    model.branchAndBound();
    out.bound = model.getBestPossibleObjValue();
    if (model.bestSolution() == nullptr) return out;
    out.solved = true;
    out.optimal =
        model.isProvenOptimal() && !model.isSecondsLimitReached() && !StopRequested(stop);
    if (out.optimal) out.bound = std::max(out.bound, model.getObjValue());
    x.assign(model.bestSolution(), model.bestSolution() + nv);
  }

  out.chosen = ChooseMembers(problem, demand, classes, var_class, x);
  return out;
}

}  // namespace detail

namespace {

// One SolveSetCover call: its clock, the demand, the result so far (best cover,
// bound) and the row set of the lazy ILP.
class CoverSolver {
 public:
  CoverSolver(const SetCoverProblem& problem, const SetCoverOptions& options,
              const StopToken* stop, const ProgressSink& progress,
              const CoverSink& on_cover)
      : problem_(problem),
        options_(options),
        stop_(stop),
        progress_(progress),
        on_cover_(on_cover),
        t0_(Clock::now()),
        deadline_(t0_ + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(options.time_limit_s))),
        d_(ComputeDemand(problem)),
        in_rows_(problem.num_elements, 0) {
    r_.uncoverable = d_.uncoverable;
    r_.short_of_k = d_.short_of_k;
    r_.trivial_lower_bound = TrivialBound(problem, d_);
    r_.lower_bound = r_.trivial_lower_bound;
  }

  SetCoverResult Solve() {
    r_.chosen = GreedyComplete(problem_, d_.demand, {});
    if (r_.chosen.empty() && d_.active.any())
      return Finish(SetCoverResult::Status::kNoColumns);
    r_.count = r_.greedy_count = static_cast<int>(r_.chosen.size());
    if (on_cover_ && !r_.chosen.empty()) on_cover_(r_.chosen);
    Report("greedy");
    if (BoundMet()) return Finish(SetCoverResult::Status::kOptimal);
    const std::vector<size_t> hard_seed =
        options_.local_search ? ReduceAndRepair() : std::vector<size_t>{};
    if (BoundMet()) return Finish(SetCoverResult::Status::kOptimal);
    if (!options_.exact)
      return Finish(StopRequested(stop_) ? SetCoverResult::Status::kStopped
                                         : SetCoverResult::Status::kFeasible);
    SeedRows(hard_seed);
    return Finish(GenerateRows() ? SetCoverResult::Status::kStopped
                                 : SetCoverResult::Status::kFeasible);
  }

 private:
  double Remaining() const {
    return std::chrono::duration<double>(deadline_ - Clock::now()).count();
  }
  bool BoundMet() const { return r_.lower_bound >= static_cast<int>(r_.chosen.size()); }

  void Report(const char* phase) const {
    if (!progress_) return;
    Progress p;
    p.phase = phase;
    p.cameras = static_cast<int>(r_.chosen.size());
    p.lower_bound = r_.lower_bound;
    p.elapsed_s = SecondsSince(t0_);
    progress_(p);
  }

  SetCoverResult Finish(SetCoverResult::Status status) {
    r_.final_rows = rows_;
    r_.count = static_cast<int>(r_.chosen.size());
    if (r_.lower_bound >= r_.count && status != SetCoverResult::Status::kNoColumns)
      status = SetCoverResult::Status::kOptimal;
    r_.status = status;
    r_.seconds = SecondsSince(t0_);
    return r_;
  }

  // Keeps `cover` (a full cover) when it is smaller than the best so far.
  void Accept(std::vector<int> cover) {
    if (cover.size() < r_.chosen.size()) {
      std::sort(cover.begin(), cover.end());
      r_.chosen = std::move(cover);
      if (on_cover_) on_cover_(r_.chosen);
    }
  }

  detail::LocalSearchResult LocalSearch(std::vector<int> start, uint64_t salt) const {
    detail::LocalSearchOptions lo;
    lo.seed = options_.seed * 0x9E3779B97F4A7C15ull + salt;
    lo.max_iterations = options_.local_search_iterations;
    lo.max_work = options_.local_search_work;
    lo.time_limit_s = std::max(0.0, std::min(options_.local_search_time_s, Remaining()));
    return detail::SwapLocalSearch(problem_, d_.demand, std::move(start), lo, stop_);
  }

  // Reduce and repair: drop the column whose loss leaves the fewest elements
  // short, then let the swap search make the smaller set a cover again. When it
  // fails, the elements its best attempt misses are hard rows for the ILP
  // (returned).
  std::vector<size_t> ReduceAndRepair() {
    const std::vector<Bitset> level = DemandLevels(problem_.num_elements, d_.demand);
    std::vector<Bitset> g;
    Bitset mask;
    while (static_cast<int>(r_.chosen.size()) > std::max(1, r_.lower_bound) &&
           !StopRequested(stop_) && Remaining() > 0.0) {
      size_t best_short = std::numeric_limits<size_t>::max();
      int drop = 0;
      for (size_t i = 0; i < r_.chosen.size(); ++i) {
        const size_t c =
            ShortMask(problem_, level, r_.chosen, static_cast<int>(i), &mask, &g);
        if (c < best_short) {
          best_short = c;
          drop = static_cast<int>(i);
        }
      }
      std::vector<int> start = r_.chosen;
      start.erase(start.begin() + drop);
      const detail::LocalSearchResult ls = LocalSearch(start, r_.chosen.size());
      if (ls.unmet != 0) return UnmetElements(problem_, d_.demand, ls.chosen);
      Accept(ls.chosen);
      Report("greedy");
    }
    return {};
  }

  bool AddRow(size_t e) {
    if (in_rows_[e]) return false;
    in_rows_[e] = 1;
    rows_.push_back(e);
    return true;
  }

  // Hardest (fewest covering columns) first, stable.
  void ByHardness(std::vector<size_t>* v) const {
    std::stable_sort(v->begin(), v->end(), [&](size_t a, size_t b) {
      return d_.cover_count[a] < d_.cover_count[b];
    });
  }

  // Rows of the first ILP: the hint, the hardest elements (the repair's misses
  // first, fewest covering columns) and a seeded sample of the rest.
  void SeedRows(std::vector<size_t> hard_seed) {
    active_ = d_.active.Indices();
    std::vector<size_t> by_hardness = active_;
    ByHardness(&by_hardness);
    for (size_t e : options_.row_hint)
      if (e < problem_.num_elements && d_.active.Test(e)) AddRow(e);
    ByHardness(&hard_seed);
    for (size_t i = 0; i < hard_seed.size() && rows_.size() < options_.initial_rows / 2;
         ++i)
      AddRow(hard_seed[i]);
    for (size_t i = 0;
         i < by_hardness.size() && rows_.size() < (options_.initial_rows + 1) / 2; ++i)
      AddRow(by_hardness[i]);
    std::mt19937_64 rng(options_.seed);
    std::vector<size_t> rest;
    for (size_t e : active_)
      if (!in_rows_[e]) rest.push_back(e);
    const size_t want =
        std::min(rest.size(),
                 options_.initial_rows - std::min(options_.initial_rows, rows_.size()));
    for (size_t i = 0; i < want; ++i) {  // partial Fisher-Yates, deterministic
      const size_t pick = i + static_cast<size_t>(rng() % (rest.size() - i));
      std::swap(rest[i], rest[pick]);
      AddRow(rest[i]);
    }
    std::sort(rows_.begin(), rows_.end());
  }

  // The LP solution (class representatives) checked on every row: rows it
  // leaves short go into the next LP; none short = the full LP optimum.
  // Returns the rows added.
  size_t AddShortLpRows(const detail::RowIlpResult& ilp) {
    std::vector<double> cover(problem_.num_elements, 0.0);
    for (const auto& [j, value] : ilp.fractional)
      for (size_t e : problem_.columns[j].Indices()) cover[e] += value;
    std::vector<size_t> short_rows;
    for (size_t e : active_)
      if (cover[e] < d_.demand[e] - 1e-7 && !in_rows_[e]) short_rows.push_back(e);
    ByHardness(&short_rows);
    size_t added = 0;
    for (size_t i = 0; i < short_rows.size() && added < options_.rows_per_round; ++i)
      added += AddRow(short_rows[i]);
    return added;
  }

  // After an ILP round: keeps its solution when it covers every row (nullopt:
  // done); else runs the swap search from it, padded to one column less than
  // the best cover (a cover of that size improves the upper bound, and proves
  // the bound tight when it meets it); otherwise the elements the search still
  // misses and the ILP's misses are the rows the next ILP needs most. Returns
  // the rows added, or nullopt when row generation is over.
  std::optional<size_t> AddUnmetIlpRows(const detail::RowIlpResult& ilp, int round,
                                        bool stopped) {
    std::vector<size_t> unmet = UnmetElements(problem_, d_.demand, ilp.chosen);
    if (unmet.empty()) {
      Accept(ilp.chosen);
      Report("ilp");
      return std::nullopt;  // covers every row: optimal if the ILP was (else
                            // time-limited)
    }
    std::vector<size_t> hard_rows;
    if (options_.local_search && !stopped && r_.chosen.size() >= 2) {
      const std::vector<int> start =
          ilp.chosen.size() + 1 < r_.chosen.size()
              ? PadGreedy(problem_, d_.demand, ilp.chosen, r_.chosen.size() - 1)
              : ilp.chosen;
      const detail::LocalSearchResult ls = LocalSearch(start, 1000 + round);
      if (ls.unmet == 0) {
        Accept(ls.chosen);
        Report("ilp");
        if (BoundMet()) return std::nullopt;
      } else {
        hard_rows = UnmetElements(problem_, d_.demand, ls.chosen);
      }
    }
    if (!ilp.optimal || stopped) return std::nullopt;
    ByHardness(&hard_rows);
    ByHardness(&unmet);
    const size_t half = (options_.rows_per_round + 1) / 2;
    size_t added = 0;
    for (size_t i = 0; i < hard_rows.size() && added < half; ++i)
      added += AddRow(hard_rows[i]);
    for (size_t i = 0; i < unmet.size() && added < options_.rows_per_round; ++i)
      added += AddRow(unmet[i]);
    return added;
  }

  // The lazy-row ILP (or LP) rounds; true when a stop request ended them.
  bool GenerateRows() {
    bool stopped = false;
    for (int round = 0; round < options_.max_rounds; ++round) {
      if (StopRequested(stop_)) {
        stopped = true;
        break;
      }
      const double budget = Remaining();
      if (budget <= 0.0) {
        r_.time_limited = true;
        break;
      }
      const detail::RowIlpResult ilp = detail::SolveRowIlp(
          problem_, d_.demand, rows_, r_.chosen, budget,
          options_.seed + static_cast<uint64_t>(round), options_.lp_only, stop_);
      ++r_.rounds;
      r_.rows_used = rows_.size();
      r_.lower_bound = std::max(r_.lower_bound, CeilBound(ilp.bound));
      if (!ilp.optimal) r_.time_limited = !StopRequested(stop_);
      if (StopRequested(stop_)) stopped = true;
      Report(options_.lp_only ? "lp" : "ilp");
      if (BoundMet() || !ilp.solved) break;
      if (options_.stop_at_lower_bound > 0 &&
          r_.lower_bound >= options_.stop_at_lower_bound)
        break;
      const std::optional<size_t> added =
          options_.lp_only ? AddShortLpRows(ilp) : AddUnmetIlpRows(ilp, round, stopped);
      // None added: nothing new to learn (cannot happen for a full ILP).
      if (!added || *added == 0) break;
      std::sort(rows_.begin(), rows_.end());
    }
    return stopped;
  }

  const SetCoverProblem& problem_;
  const SetCoverOptions& options_;
  const StopToken* stop_;
  const ProgressSink& progress_;
  const CoverSink& on_cover_;
  const Clock::time_point t0_;
  const Clock::time_point deadline_;
  const CoverDemand d_;
  SetCoverResult r_;
  std::vector<size_t> active_;  // elements with demand (SeedRows)
  std::vector<size_t> rows_;    // the ILP's rows
  std::vector<char> in_rows_;   // per element: in rows_
};

}  // namespace

SetCoverResult SolveSetCover(const SetCoverProblem& problem,
                             const SetCoverOptions& options, const StopToken* stop,
                             const ProgressSink& progress, const CoverSink& on_cover) {
  return CoverSolver(problem, options, stop, progress, on_cover).Solve();
}

}  // namespace vantage::planning
