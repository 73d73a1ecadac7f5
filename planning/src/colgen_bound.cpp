#include "vantage/planning/colgen_bound.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <ClpSimplex.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "coin_events.hpp"
#include "vantage/planning/cover_bound.hpp"

namespace vantage::planning {
namespace {

using namespace detail;  // coin_events.hpp: Clock, the stop handlers, timing

constexpr size_t kMinInitialRows = 256;
constexpr size_t kInitialRowsDivisor = 20;
constexpr int kCorePatience = 20;
constexpr double kMaxReserveShare = 0.2;
constexpr double kCoreStepMin = 1e-4;
// The core's step aims at most this many times the best L so far (plus 1).
constexpr double kCoreTargetCap = 2.0;

struct Candidate {
  double reduced_cost;
  uint32_t column;
};

bool Better(const Candidate& a, const Candidate& b) {
  return a.reduced_cost < b.reduced_cost ||
         (a.reduced_cost == b.reduced_cost && a.column < b.column);
}

// One pass over every column: L(u) (double per column, long double per block,
// blocks summed in order) and the columns outside the master that price out.
class Pricer {
 public:
  Pricer(const SparseCover& problem, int threads) : problem_(problem), arena_(threads) {
    const size_t n = problem.num_cols();
    // Blocks of ~1M list entries (at least one column each): fixed by the
    // input only, so the result does not depend on the thread count.
    constexpr uint64_t kBlockEntries = 1 << 20;
    block_begin_.push_back(0);
    uint64_t entries = 0;
    for (size_t j = 0; j < n; ++j) {
      entries += problem.col_start[j + 1] - problem.col_start[j];
      if (entries >= kBlockEntries) {
        block_begin_.push_back(j + 1);
        entries = 0;
      }
    }
    if (block_begin_.back() != n) block_begin_.push_back(n);
    const size_t blocks = block_begin_.size() - 1;
    block_value_.resize(blocks);
    block_candidates_.resize(blocks);
    reduced_.resize(n);
  }

  // Wall time of the last Price().
  double last_seconds() const { return last_seconds_; }

  // Every column's reduced cost at the last Price() (float).
  const std::vector<float>& reduced() const { return reduced_; }

  // Returns L(u) (u >= 0 required); `out` gets the candidates in column order.
  long double Price(const std::vector<double>& u, const std::vector<char>& in_master,
                    double tolerance, std::vector<Candidate>* out) {
    const auto start = Clock::now();
    const size_t blocks = block_value_.size();
    arena_.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<size_t>(0, blocks, 1),
          [&](const tbb::blocked_range<size_t>& range) {
            for (size_t b = range.begin(); b != range.end(); ++b)
              PriceBlock(b, u, in_master, tolerance);
          },
          tbb::simple_partitioner());
    });
    long double value = 0.0L;
    for (uint32_t r = 0; r < problem_.num_rows; ++r)
      value += static_cast<long double>(problem_.Demand(r)) * u[r];
    out->clear();
    for (size_t b = 0; b < blocks; ++b) {
      value += block_value_[b];
      out->insert(out->end(), block_candidates_[b].begin(), block_candidates_[b].end());
    }
    last_seconds_ = SecondsSince(start);
    return value;
  }

 private:
  void PriceBlock(size_t b, const std::vector<double>& u,
                  const std::vector<char>& in_master, double tolerance) {
    long double value = 0.0L;
    std::vector<Candidate>& candidates = block_candidates_[b];
    candidates.clear();
    const uint32_t* rows = problem_.col_rows.data();
    const double* ur = u.data();
    for (size_t j = block_begin_[b]; j < block_begin_[b + 1]; ++j) {
      double s0 = 0.0, s1 = 0.0;
      uint64_t k = problem_.col_start[j];
      const uint64_t end = problem_.col_start[j + 1];
      for (; k + 1 < end; k += 2) {
        s0 += ur[rows[k]];
        s1 += ur[rows[k + 1]];
      }
      if (k < end) s0 += ur[rows[k]];
      const double reduced = 1.0 - (s0 + s1);
      reduced_[j] = static_cast<float>(reduced);
      if (reduced < 0.0) value += reduced;
      if (reduced < -tolerance && !in_master[j])
        candidates.push_back({reduced, static_cast<uint32_t>(j)});
    }
    block_value_[b] = value;
  }

  const SparseCover& problem_;
  tbb::task_arena arena_;
  std::vector<size_t> block_begin_;
  std::vector<long double> block_value_;
  std::vector<std::vector<Candidate>> block_candidates_;
  std::vector<float> reduced_;
  double last_seconds_ = 0.0;
};

// The restricted master: min sum x_j s.t. sum_{j ∋ r} x_j >= d_r over the rows
// added so far (all of positive demand), 0 <= x <= 1, over the columns added so
// far.
class Master {
 public:
  Master(const SparseCover& problem, const std::function<bool()>* should_stop)
      : problem_(problem), lp_row_(problem.num_rows, -1), stop_(should_stop) {
    const std::vector<CoinBigIndex> starts(1, 0);
    model_.setLogLevel(0);
    model_.messageHandler()->setLogLevel(0);
    model_.loadProblem(0, 0, starts.data(), nullptr, nullptr, nullptr, nullptr, nullptr,
                       nullptr, nullptr);
    model_.passInEventHandler(&stop_);
  }

  size_t num_rows() const { return rows_.size(); }
  size_t num_cols() const { return columns_.size(); }
  bool HasRow(uint32_t r) const { return lp_row_[r] >= 0; }

  // Rows not yet in the master, ascending; their entries over the master's
  // columns come along.
  void AddRows(std::span<const uint32_t> rows) {
    if (rows.empty()) return;
    const int first = static_cast<int>(rows_.size());
    for (uint32_t r : rows) {
      lp_row_[r] = static_cast<int>(rows_.size());
      rows_.push_back(r);
    }
    std::vector<std::vector<int>> entries(rows.size());
    for (size_t k = 0; k < columns_.size(); ++k)
      for (uint32_t r : problem_.Column(columns_[k]))
        if (lp_row_[r] >= first)
          entries[lp_row_[r] - first].push_back(static_cast<int>(k));
    std::vector<CoinBigIndex> starts{0};
    std::vector<int> index;
    std::vector<double> lb, ub(rows.size(), COIN_DBL_MAX);
    for (size_t i = 0; i < rows.size(); ++i) {
      index.insert(index.end(), entries[i].begin(), entries[i].end());
      starts.push_back(static_cast<CoinBigIndex>(index.size()));
      lb.push_back(problem_.Demand(rows[i]));
    }
    const std::vector<double> element(index.size(), 1.0);
    model_.addRows(static_cast<int>(rows.size()), lb.data(), ub.data(), starts.data(),
                   index.data(), element.data());
    added_rows_ = true;
  }

  // Columns added with `keep` are never purged (the initial ones: they make
  // every row set feasible).
  void AddColumns(std::span<const uint32_t> columns, bool keep = false) {
    if (columns.empty()) return;
    kept_.resize(kept_.size() + columns.size(), keep);
    std::vector<CoinBigIndex> starts{0};
    std::vector<int> index;
    for (uint32_t j : columns) {
      for (uint32_t r : problem_.Column(j))
        if (lp_row_[r] >= 0) index.push_back(lp_row_[r]);
      starts.push_back(static_cast<CoinBigIndex>(index.size()));
      columns_.push_back(j);
    }
    const std::vector<double> element(index.size(), 1.0);
    const std::vector<double> lb(columns.size(), 0.0), ub(columns.size(), 1.0),
        obj(columns.size(), 1.0);
    model_.addColumns(static_cast<int>(columns.size()), lb.data(), ub.data(), obj.data(),
                      starts.data(), index.data(), element.data());
    added_columns_ = true;
  }

  // Re-optimises: dual simplex the first time and after rows only (the basis
  // stays dual feasible), else primal from the last basis (new columns keep
  // it primal feasible). Returns Clp's status.
  int Solve(double seconds) {
    const double left = std::max(0.01, seconds);
    model_.setMaximumSeconds(left);
    model_.setMaximumWallSeconds(left);
    if (first_ || !added_columns_) {
      model_.dual();
      first_ = false;
    } else {
      model_.primal(1);
    }
    added_rows_ = added_columns_ = false;
    iterations_ += model_.numberIterations();
    return model_.status();
  }

  // Drops the master's nonbasic columns at 0 whose reduced cost exceeds
  // `threshold` (they may price back in later); returns them.
  std::vector<uint32_t> Purge(double threshold) {
    std::vector<uint32_t> dropped;
    std::vector<int> which;
    const double* rc = model_.getReducedCost();
    std::vector<uint32_t> columns;
    std::vector<char> kept;
    for (size_t k = 0; k < columns_.size(); ++k) {
      if (!kept_[k] &&
          model_.getColumnStatus(static_cast<int>(k)) == ClpSimplex::atLowerBound &&
          rc[k] > threshold) {
        which.push_back(static_cast<int>(k));
        dropped.push_back(columns_[k]);
      } else {
        columns.push_back(columns_[k]);
        kept.push_back(kept_[k]);
      }
    }
    if (!which.empty())
      model_.deleteColumns(static_cast<int>(which.size()), which.data());
    columns_ = std::move(columns);
    kept_ = std::move(kept);
    return dropped;
  }

  bool optimal() const { return model_.isProvenOptimal(); }
  double objective() const { return model_.objectiveValue(); }
  int iterations() const { return iterations_; }

  // Duals per problem row, clipped at 0 (0 off the master).
  void Duals(std::vector<double>* u) const {
    u->assign(problem_.num_rows, 0.0);
    const double* y = model_.getRowPrice();
    if (y == nullptr) return;
    for (size_t i = 0; i < rows_.size(); ++i)
      (*u)[rows_[i]] = std::isfinite(y[i]) ? std::max(0.0, y[i]) : 0.0;
  }

  // Rows of positive demand off the master that the master's primal solution
  // leaves short by more than 1e-6, most short first (ties: lowest index), at
  // most `max_rows` and one per coverage pattern (the set of master columns
  // with x > 0 covering the row: neighbouring rows share it, and the columns
  // that fix one tend to fix the others).
  std::vector<uint32_t> ShortRows(size_t max_rows) {
    cover_.assign(problem_.num_rows, 0.0);
    pattern_.assign(problem_.num_rows, 0);
    const double* x = model_.getColSolution();
    for (size_t k = 0; k < columns_.size(); ++k)
      if (x[k] > 1e-9) {
        const uint64_t h = Mix(columns_[k]);
        for (uint32_t r : problem_.Column(columns_[k])) {
          cover_[r] += x[k];
          pattern_[r] += h;
        }
      }
    std::vector<std::pair<double, uint32_t>> rows;
    for (uint32_t r = 0; r < problem_.num_rows; ++r) {
      const double shortfall = problem_.Demand(r) - cover_[r];
      if (lp_row_[r] < 0 && problem_.Demand(r) > 0 && shortfall > 1e-6)
        rows.emplace_back(-shortfall, r);
    }
    std::sort(rows.begin(), rows.end());
    return OnePerPattern(rows, max_rows);
  }

  // The rows of positive demand that `cover` (distinct columns) meets exactly
  // (or leaves short), one per coverage pattern, fewest columns first.
  std::vector<uint32_t> TightRows(std::span<const uint32_t> cover, size_t max_rows) {
    cover_.assign(problem_.num_rows, 0.0);
    pattern_.assign(problem_.num_rows, 0);
    for (uint32_t j : cover) {
      const uint64_t h = Mix(j);
      for (uint32_t r : problem_.Column(j)) {
        cover_[r] += 1.0;
        pattern_[r] += h;
      }
    }
    std::vector<std::pair<double, uint32_t>> rows;
    for (uint32_t r = 0; r < problem_.num_rows; ++r)
      if (lp_row_[r] < 0 && problem_.Demand(r) > 0 && cover_[r] <= problem_.Demand(r))
        rows.emplace_back(cover_[r], r);
    std::sort(rows.begin(), rows.end());
    return OnePerPattern(rows, max_rows);
  }

 private:
  const SparseCover& problem_;
  std::vector<int> lp_row_;
  std::vector<uint32_t> rows_;
  std::vector<uint32_t> columns_;
  std::vector<char> kept_;  // per master column: never purged
  ClpSimplex model_;
  ClpStop stop_;
  static uint64_t Mix(uint64_t z) {  // splitmix64's finaliser
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // The first row of each pattern in `rows` (sorted), at most `max_rows`;
  // ascending.
  std::vector<uint32_t> OnePerPattern(
      const std::vector<std::pair<double, uint32_t>>& rows, size_t max_rows) const {
    std::unordered_set<uint64_t> seen;
    std::vector<uint32_t> out;
    for (const auto& [key, r] : rows) {
      if (out.size() >= max_rows) break;
      if (seen.insert(pattern_[r]).second) out.push_back(r);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  std::vector<double> cover_;
  std::vector<uint64_t> pattern_;
  bool first_ = true, added_rows_ = false, added_columns_ = false;
  int iterations_ = 0;
};

// The initial rows: those of positive demand covered by the fewest columns
// (ties: lowest index), at most `count`.
std::vector<uint32_t> ScarceRows(const SparseCover& problem, size_t count) {
  std::vector<uint64_t> columns(problem.num_rows, 0);
  for (uint32_t r : problem.col_rows) ++columns[r];
  std::vector<std::pair<uint64_t, uint32_t>> rows;
  for (uint32_t r = 0; r < problem.num_rows; ++r)
    if (problem.Demand(r) > 0) rows.emplace_back(columns[r], r);
  const size_t keep = std::min(rows.size(), count);
  std::partial_sort(rows.begin(), rows.begin() + static_cast<ptrdiff_t>(keep),
                    rows.end());
  std::vector<uint32_t> out;
  for (size_t i = 0; i < keep; ++i) out.push_back(rows[i].second);
  std::sort(out.begin(), out.end());
  return out;
}

// Per row, its max(per_row, demand) largest columns (ties: lowest index), so
// the master is feasible from the start.
std::vector<uint32_t> LargestPerRow(const SparseCover& problem, int per_row) {
  const size_t n = problem.num_cols();
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return problem.Column(a).size() > problem.Column(b).size();
  });
  std::vector<int32_t> seen(problem.num_rows, 0), want(problem.num_rows);
  for (uint32_t r = 0; r < problem.num_rows; ++r)
    want[r] = problem.Demand(r) > 0 ? std::max(per_row, problem.Demand(r)) : 0;
  std::vector<uint32_t> chosen;
  for (uint32_t j : order) {
    bool take = false;
    for (uint32_t r : problem.Column(j)) take |= seen[r]++ < want[r];
    if (take) chosen.push_back(j);
  }
  return chosen;
}

// The entering columns: most negative first, each while one of its rows has
// had fewer than `per_row` entering columns this round.
std::vector<uint32_t> SelectColumns(const SparseCover& problem,
                                    std::vector<Candidate>& candidates,
                                    size_t max_columns, int per_row,
                                    std::vector<int32_t>& entered) {
  const size_t keep =
      std::min(candidates.size(), std::max<size_t>(8 * max_columns, 1024));
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<ptrdiff_t>(keep),
                    candidates.end(), Better);
  std::vector<uint32_t> chosen;
  for (size_t i = 0; i < keep && chosen.size() < max_columns; ++i) {
    const auto col = problem.Column(candidates[i].column);
    bool take = false;
    for (uint32_t r : col) take |= entered[r] < per_row;
    if (!take) continue;
    for (uint32_t r : col) ++entered[r];
    chosen.push_back(candidates[i].column);
  }
  for (size_t i = 0; i < keep; ++i)
    for (uint32_t r : problem.Column(candidates[i].column)) entered[r] = 0;
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

// Caprara-Fischetti-Toth style core: per row its `per_row` + demand - 1
// columns of least reduced cost (ties: lowest index), plus the columns of
// reduced cost below kCoreReducedCost, the least first, up to kCoreLowMax.
constexpr double kCoreReducedCost = 0.1;
constexpr size_t kCoreLowMax = 20000;

std::vector<uint32_t> BuildCore(const SparseCover& problem, const std::vector<float>& rc,
                                int per_row) {
  const size_t n = problem.num_cols();
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return rc[a] < rc[b]; });
  std::vector<int32_t> need(problem.num_rows);
  size_t unmet = 0;
  for (uint32_t r = 0; r < problem.num_rows; ++r) {
    need[r] = problem.Demand(r) > 0 ? problem.Demand(r) + per_row - 1 : 0;
    unmet += need[r] > 0;
  }
  std::vector<uint32_t> core;
  size_t low = 0;
  for (uint32_t j : order) {
    const bool cheap = rc[j] < kCoreReducedCost && low < kCoreLowMax;
    if (!cheap && unmet == 0) break;
    bool take = cheap;
    for (uint32_t r : problem.Column(j))
      if (need[r] > 0) {
        take = true;
        if (--need[r] == 0) --unmet;
      }
    low += cheap;
    if (take) core.push_back(j);
  }
  std::sort(core.begin(), core.end());
  return core;
}

// Subgradient optimisation of the core's Lagrangian
//   L_C(u) = sum_r d_r u_r + sum_{j in core} min(0, 1 - sum_{r in j} u_r)
// (>= L(u): only a guide), with the full pricing every `period` iterations at
// the best core duals of the period (a valid L, and a new core).
struct CorePhase {
  const SparseCover& problem;
  Pricer& pricer;
  const ColgenOptions& options;
  Clock::time_point t0;
  double target;  // the step's target (an upper bound, or a guess above L)
  bool guess_target;

  template <typename Consider, typename Best, typename Stop>
  void Run(std::vector<double> u, std::vector<uint32_t> core, Consider&& consider,
           Best&& best, Stop&& stop_now, ColgenResult* out) {
    const uint32_t m = problem.num_rows;
    std::vector<double> g(m), period_best_u = u;
    std::vector<Candidate> unused;
    const std::vector<char> none(problem.num_cols(), 0);
    double lambda = options.core_step;
    double period_best = -std::numeric_limits<double>::infinity();
    double core_best = -std::numeric_limits<double>::infinity();
    int since_better = 0;
    for (int it = 1;; ++it) {
      if (stop_now()) return;
      // L_C(u) and its subgradient.
      double value = 0.0;
      for (uint32_t r = 0; r < m; ++r) {
        const double d = problem.Demand(r);
        value += d * u[r];
        g[r] = d;
      }
      for (uint32_t j : core) {
        const auto col = problem.Column(j);
        double sum = 0.0;
        for (uint32_t r : col) sum += u[r];
        if (sum > 1.0) {
          value += 1.0 - sum;
          for (uint32_t r : col) g[r] -= 1.0;
        }
      }
      ++out->core_iterations;
      if (value > period_best) {
        period_best = value;
        period_best_u = u;
      }
      if (value > core_best + 1e-9) {
        core_best = value;
        since_better = 0;
      } else if (++since_better >= kCorePatience) {  // Beasley's step control
        lambda *= 0.5;
        since_better = 0;
      }
      if (it % options.core_pricing_period == 0) {
        const long double full =
            pricer.Price(period_best_u, none, options.pricing_tolerance, &unused);
        ++out->pricing_passes;
        consider(period_best_u, full);
        if (options.on_round)
          options.on_round(out->rounds, SecondsSince(t0), best(), period_best, 0,
                           core.size());
        if (guess_target)
          target = std::max(target, static_cast<double>(full) * 1.05 + 1.0);
        core = BuildCore(problem, pricer.reduced(), options.core_columns_per_row);
        period_best = core_best = -std::numeric_limits<double>::infinity();
        if (lambda < kCoreStepMin) lambda = options.core_step;  // restart
      }
      double norm = 0.0;
      for (uint32_t r = 0; r < m; ++r) {
        if (u[r] <= 0.0 && g[r] < 0.0) g[r] = 0.0;
        norm += g[r] * g[r];
      }
      if (norm == 0.0) {
        // u maximises L_C: price it (the core's LP optimum if the core suffices).
        consider(u, pricer.Price(u, none, options.pricing_tolerance, &unused));
        ++out->pricing_passes;
        core = BuildCore(problem, pricer.reduced(), options.core_columns_per_row);
        continue;
      }
      // The target is capped at kCoreTargetCap x the best L: a cover far
      // above the LP (a greedy one) would make every step too long.
      const double aim =
          std::min(target, kCoreTargetCap * static_cast<double>(best()) + 1.0);
      const double step = lambda * std::max(1e-3, aim - value) / norm;
      for (uint32_t r = 0; r < m; ++r) u[r] = std::max(0.0, u[r] + step * g[r]);
    }
  }
};

// The first seed cover that meets every demand (sorted, duplicates removed),
// else empty.
std::vector<uint32_t> FirstFullCover(const SparseCover& problem,
                                     std::span<const std::vector<uint32_t>> seed_covers) {
  for (const auto& c : seed_covers) {
    std::vector<uint32_t> cover = c;
    std::sort(cover.begin(), cover.end());
    cover.erase(std::unique(cover.begin(), cover.end()), cover.end());
    if (MeetsDemand(problem, cover)) return cover;
  }
  return {};
}

// The initial master (see ColgenOptions): its rows, then its columns, a cover
// among them kept for good.
void SetUpMaster(const SparseCover& problem,
                 std::span<const std::vector<uint32_t>> seed_covers,
                 const ColgenOptions& options, size_t active_rows, Master* master,
                 std::vector<char>* in_master) {
  const size_t initial_rows =
      !options.row_generation ? active_rows
      : options.initial_rows > 0
          ? options.initial_rows
          : std::max<size_t>(kMinInitialRows, active_rows / kInitialRowsDivisor);
  master->AddRows(ScarceRows(problem, options.row_generation
                                          ? std::min(initial_rows, kMinInitialRows)
                                          : active_rows));
  if (!seed_covers.empty() && initial_rows > master->num_rows()) {
    std::vector<uint32_t> seed = seed_covers.front();
    std::sort(seed.begin(), seed.end());
    seed.erase(std::unique(seed.begin(), seed.end()), seed.end());
    master->AddRows(master->TightRows(seed, initial_rows - master->num_rows()));
  }
  std::vector<uint32_t> initial = LargestPerRow(problem, options.initial_columns_per_row);
  for (const auto& cover : seed_covers)
    initial.insert(initial.end(), cover.begin(), cover.end());
  std::sort(initial.begin(), initial.end());
  initial.erase(std::unique(initial.begin(), initial.end()), initial.end());
  std::vector<uint32_t> keep = FirstFullCover(problem, seed_covers);
  if (keep.empty()) keep = LargestPerRow(problem, 0);
  std::sort(keep.begin(), keep.end());
  std::vector<uint32_t> rest;
  std::set_difference(initial.begin(), initial.end(), keep.begin(), keep.end(),
                      std::back_inserter(rest));
  for (uint32_t j : keep) (*in_master)[j] = 1;
  for (uint32_t j : rest) (*in_master)[j] = 1;
  master->AddColumns(keep, /*keep=*/true);
  master->AddColumns(rest);
}

}  // namespace

std::string ColgenOptions::validate() const {
  std::string e;
  detail::CheckTimeLimit(time_limit_s, e);
  if (initial_columns_per_row < 0)
    e += "initial_columns_per_row must be >= 0 (got " +
         std::to_string(initial_columns_per_row) + ")\n";
  if (max_columns_per_round == 0) e += "max_columns_per_round must be > 0 (got 0)\n";
  if (columns_per_row_round < 1)
    e += "columns_per_row_round must be >= 1 (got " +
         std::to_string(columns_per_row_round) + ")\n";
  if (!(smoothing >= 0.0 && smoothing < 1.0))
    e += "smoothing must be in [0, 1) (got " + std::to_string(smoothing) + ")\n";
  if (!(pricing_tolerance > 0.0) || !std::isfinite(pricing_tolerance))
    e +=
        "pricing_tolerance must be > 0 (got " + std::to_string(pricing_tolerance) + ")\n";
  if (max_rows_per_round == 0) e += "max_rows_per_round must be > 0 (got 0)\n";
  if (threads < 1) e += "threads must be >= 1 (got " + std::to_string(threads) + ")\n";
  if (!(simplex_time_share >= 0.0 && simplex_time_share <= 1.0))
    e += "simplex_time_share must be in [0, 1] (got " +
         std::to_string(simplex_time_share) + ")\n";
  if (!(core_step > 0.0 && core_step <= 2.0))
    e += "core_step must be in (0, 2] (got " + std::to_string(core_step) + ")\n";
  if (core_pricing_period < 1)
    e += "core_pricing_period must be >= 1 (got " + std::to_string(core_pricing_period) +
         ")\n";
  if (core_columns_per_row < 1)
    e += "core_columns_per_row must be >= 1 (got " +
         std::to_string(core_columns_per_row) + ")\n";
  if (max_rounds < 1)
    e += "max_rounds must be >= 1 (got " + std::to_string(max_rounds) + ")\n";
  return detail::FinishErrors(std::move(e));
}

ColgenResult ColgenBound(const SparseCover& problem,
                         std::span<const std::vector<uint32_t>> seed_covers,
                         const ColgenOptions& options) {
  detail::RequireValid(options);
  const size_t n = problem.num_cols();
  for (const auto& cover : seed_covers)
    for (uint32_t j : cover)
      if (j >= n)
        throw std::invalid_argument("seed cover column " + std::to_string(j) + " of " +
                                    std::to_string(n) + " columns");
  const auto t0 = Clock::now();
  const auto hard_deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(
               std::chrono::duration<double>(options.time_limit_s));
  // Work stops early enough for the last pass and the final certificate
  // (set once the first pricing pass has been timed).
  auto deadline = hard_deadline;
  ColgenResult out;
  out.duals.assign(problem.num_rows, 0.0);
  auto finish = [&] {
    out.seconds = SecondsSince(t0);
    return out;
  };
  auto stop_requested = [&] { return options.should_stop && options.should_stop(); };
  if (detail::DemandCapped(problem)) {
    out.infeasible = true;
    out.bound = static_cast<int64_t>(n) + 1;
    return finish();
  }
  const uint32_t m = problem.num_rows;
  size_t active_rows = 0;
  for (uint32_t r = 0; r < m; ++r) active_rows += problem.Demand(r) > 0;
  if (active_rows == 0) {
    out.lp_optimal = true;
    return finish();
  }
  if (stop_requested()) {
    out.stopped = true;
    return finish();
  }

  std::vector<char> in_master(n, 0);
  Master master(problem, &options.should_stop);
  SetUpMaster(problem, seed_covers, options, active_rows, &master, &in_master);

  Pricer pricer(problem, options.threads);
  std::vector<double> u_master, u_price(m, 0.0), best_u(m, 0.0);
  long double best = 0.0L;  // L(0) = 0
  std::vector<Candidate> candidates;
  std::vector<int32_t> entered(m, 0);
  const int64_t target =
      options.upper_bound > 0 ? options.upper_bound : std::numeric_limits<int64_t>::max();
  auto consider = [&](const std::vector<double>& u, long double value) {
    if (value > best) {
      best = value;
      best_u = u;
    }
  };

  const double simplex_share = options.simplex_time_share > 0.0
                                   ? options.simplex_time_share
                               : problem.nnz() > kColgenLargeNnz ? 0.2
                                                                 : 0.6;
  auto simplex_deadline =
      options.core_subgradient
          ? t0 + std::chrono::duration_cast<Clock::duration>(
                     std::chrono::duration<double>(options.time_limit_s * simplex_share))
          : deadline;
  bool simplex_done = false;  // the master's phase ended with a verdict
  while (true) {
    if (stop_requested()) {
      out.stopped = true;
      break;
    }
    if (SecondsUntil(deadline) <= 0.0) {
      out.time_limited = true;
      break;
    }
    if (SecondsUntil(simplex_deadline) <= 0.0) break;
    if (out.rounds >= options.max_rounds) break;
    const int status = master.Solve(SecondsUntil(simplex_deadline));
    ++out.rounds;
    out.master_objective = master.objective();
    master.Duals(&u_master);
    if (status == 5) out.stopped = true;
    const bool master_optimal = master.optimal();
    // 0 optimal, 3 time limit, 5 stopped; anything else (the master is always
    // feasible, so numerical trouble): keep the bound so far.
    if (status != 0 && status != 3 && status != 5) {
      out.master_failed = true;
      break;
    }

    // Smoothed prices first (from the second round on), the master's own
    // duals when those find nothing.
    bool priced_master = false;
    if (options.smoothing > 0.0 && out.rounds > 1) {
      for (uint32_t r = 0; r < m; ++r)
        u_price[r] =
            options.smoothing * best_u[r] + (1.0 - options.smoothing) * u_master[r];
      consider(u_price,
               pricer.Price(u_price, in_master, options.pricing_tolerance, &candidates));
      ++out.pricing_passes;
    } else {
      candidates.clear();
    }
    if (candidates.empty()) {
      consider(u_master,
               pricer.Price(u_master, in_master, options.pricing_tolerance, &candidates));
      ++out.pricing_passes;
      priced_master = true;
    }
    if (out.rounds == 1) {
      // One more pass (and a core rebuild) may start before the deadline, and
      // LagrangianValue is one thread with compensated sums.
      const double reserve =
          std::min(kMaxReserveShare * options.time_limit_s,
                   pricer.last_seconds() * (2.0 * options.threads + 3.0));
      deadline = hard_deadline - std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(reserve));
      simplex_deadline = std::min(simplex_deadline, deadline);
    }
    if (options.on_round)
      options.on_round(out.rounds, SecondsSince(t0), best, out.master_objective,
                       master.num_rows(), master.num_cols());
    if (ProvenBound(best) >= target) {
      out.reached_upper_bound = true;
      simplex_done = true;
      break;
    }
    const std::vector<uint32_t> short_rows =
        master.num_rows() < active_rows ? master.ShortRows(options.max_rows_per_round)
                                        : std::vector<uint32_t>{};
    if (candidates.empty() && short_rows.empty()) {
      out.lp_optimal = priced_master && master_optimal;
      simplex_done = out.lp_optimal;
      break;
    }
    if (out.stopped) break;
    const std::vector<uint32_t> entering =
        SelectColumns(problem, candidates, options.max_columns_per_round,
                      options.columns_per_row_round, entered);
    for (uint32_t j : entering) in_master[j] = 1;
    if (options.purge_reduced_cost > 0.0 && master_optimal)
      for (uint32_t j : master.Purge(options.purge_reduced_cost)) in_master[j] = 0;
    master.AddRows(short_rows);
    master.AddColumns(entering);
  }
  out.master_rows = master.num_rows();
  out.master_columns = master.num_cols();
  out.master_seconds = SecondsSince(t0);

  // The core subgradient for the rest of the time.
  if (options.core_subgradient && !simplex_done && !out.stopped && !out.time_limited) {
    double step_target = static_cast<double>(options.upper_bound);
    bool guess = options.upper_bound <= 0;
    if (const auto cover = FirstFullCover(problem, seed_covers);
        !cover.empty() && (guess || static_cast<double>(cover.size()) < step_target)) {
      step_target = static_cast<double>(cover.size());
      guess = false;
    }
    if (guess) step_target = static_cast<double>(best) * 1.05 + 1.0;
    std::vector<uint32_t> core =
        BuildCore(problem, pricer.reduced(), options.core_columns_per_row);
    for (size_t j = 0; j < n; ++j)
      if (in_master[j]) core.push_back(static_cast<uint32_t>(j));
    std::sort(core.begin(), core.end());
    core.erase(std::unique(core.begin(), core.end()), core.end());
    auto stop_now = [&] {
      if (stop_requested()) return out.stopped = true;
      if (SecondsUntil(deadline) <= 0.0) return out.time_limited = true;
      if (ProvenBound(best) >= target) return out.reached_upper_bound = true;
      return false;
    };
    CorePhase phase{problem, pricer, options, t0, step_target, guess};
    phase.Run(
        best > 0.0L ? best_u : u_master, std::move(core), consider, [&] { return best; },
        stop_now, &out);
  }
  out.simplex_iterations = master.iterations();
  out.duals = std::move(best_u);
  out.value = LagrangianValue(problem, out.duals);
  out.bound = ProvenBound(out.value);
  if (options.upper_bound > 0 && out.bound >= options.upper_bound)
    out.reached_upper_bound = true;
  return finish();
}

}  // namespace vantage::planning
