#include "vantage/planning/scale_planner.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "run_helpers.hpp"
#include "vantage/coverage/tiled_visibility.hpp"
#include "vantage/limits.hpp"
#include "vantage/planning/colgen_bound.hpp"
#include "vantage/planning/cover_bound.hpp"
#include "vantage/planning/reduce.hpp"
#include "vantage/planning/rwls.hpp"
#include "vantage/planning/sparse_cover.hpp"
#include "vantage/planning/sparse_ilp.hpp"

namespace vantage::planning {
namespace {

using detail::SecondsSince;

using Clock = std::chrono::steady_clock;

// Initial rows: the lowest and highest point of every stride-th grid column in x
// and y (the hardest layers: near the cameras' near limit and far below them),
// or of every column with i + j even (`checkerboard`), or every 8th point when
// the ROI is not a grid.
std::vector<uint32_t> InitialRows(const coverage::RoiSamples& roi, int stride,
                                  bool checkerboard) {
  std::vector<uint32_t> rows;
  if (!roi.is_grid()) {
    for (uint32_t i = 0; i < roi.size(); i += 8) rows.push_back(i);
    return rows;
  }
  struct Extremes {
    uint32_t low = 0, high = 0;
    int k_low = 0, k_high = 0;
  };
  std::map<std::pair<int, int>, Extremes> columns;
  for (uint32_t p = 0; p < roi.size(); ++p) {
    const Eigen::Vector3i& ijk = roi.ijk[p];
    if (checkerboard ? (ijk.x() + ijk.y()) % 2 != 0
                     : (ijk.x() % stride != 0 || ijk.y() % stride != 0))
      continue;
    auto [it, inserted] = columns.try_emplace({ijk.y(), ijk.x()});
    Extremes& e = it->second;
    if (inserted || ijk.z() < e.k_low) e.low = p, e.k_low = ijk.z();
    if (inserted || ijk.z() > e.k_high) e.high = p, e.k_high = ijk.z();
  }
  for (const auto& [key, e] : columns) {
    rows.push_back(e.low);
    if (e.high != e.low) rows.push_back(e.high);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

// Debug aid (VANTAGE_RG_DUMP=PREFIX): the reduced problem of each round as
// PREFIX.ROUND, binary: u32 rows, u64 cols, u64 nnz, u64 col_start[cols + 1],
// u32 col_rows[nnz], i32 demand[rows].
void DumpProblem(const SparseCover& q, const std::string& prefix, int round) {
  std::FILE* f = std::fopen((prefix + "." + std::to_string(round)).c_str(), "wb");
  if (f == nullptr) return;
  const uint64_t nc = q.num_cols(), nz = q.nnz();
  std::vector<int32_t> d(q.num_rows);
  for (uint32_t r = 0; r < q.num_rows; ++r) d[r] = q.Demand(r);
  std::fwrite(&q.num_rows, 4, 1, f);
  std::fwrite(&nc, 8, 1, f);
  std::fwrite(&nz, 8, 1, f);
  std::fwrite(q.col_start.data(), 8, nc + 1, f);
  std::fwrite(q.col_rows.data(), 4, nz, f);
  std::fwrite(d.data(), 4, d.size(), f);
  std::fclose(f);
}

// The set bits of `bits` as ascending ids.
std::vector<uint32_t> Ids(const coverage::Bitset& bits) {
  std::vector<uint32_t> ids;
  ids.reserve(bits.Count());
  for (size_t w = 0; w < bits.num_words(); ++w)
    for (uint64_t word = bits.words()[w]; word != 0; word &= word - 1)
      ids.push_back(static_cast<uint32_t>(64 * w + std::countr_zero(word)));
  return ids;
}

// The reduction of a problem too big for Reduce's dominance tests to pay:
// none (every row and column kept, nothing copied); empty columns are only
// counted.
ReduceResult Unreduced(const SparseCover& problem) {
  ReduceResult r;
  r.col_map.resize(problem.num_cols());
  for (uint32_t j = 0; j < problem.num_cols(); ++j) {
    r.col_map[j] = j;
    if (problem.col_start[j] == problem.col_start[j + 1]) ++r.counts.empty_columns;
  }
  r.row_map.resize(problem.num_rows);
  for (uint32_t i = 0; i < problem.num_rows; ++i) r.row_map[i] = i;
  return r;
}

class RowGenerator {
 public:
  RowGenerator(const coverage::CoverageEngine& engine,
               const std::vector<geometry::Pose>& poses, const RowGenerationOptions& o,
               const layout::StopToken& stop, const layout::ProgressSink& progress,
               const CandidateCoverSink& on_cover)
      : engine_(engine),
        poses_(poses),
        o_(o),
        stop_(stop),
        progress_(progress),
        on_cover_(on_cover),
        arena_(o.threads > 0 ? o.threads : tbb::task_arena::automatic),
        in_rows_(engine.roi().size(), 0) {}

  RowGenerationResult Run();

 private:
  // `points` (not yet rows) join R: FitMemory, then AddRows; counts a round.
  // False when stopped.
  bool GrowRows(std::vector<uint32_t>* points);
  // Visibility of `points` from every candidate, merged into the problem
  // (`expected_nnz`: FitMemory's estimate of its nonzeros, reserved up
  // front). False when stopped.
  bool AddRows(const std::vector<uint32_t>& points, size_t expected_nnz);
  // Estimates the next round's memory before anything is allocated (the row
  // degree from the rows so far, or from a sample of the new ones) and thins
  // the new rows to fit memory_limit_bytes; throws std::runtime_error with
  // what it needs and which option to change when not even a tenth fits.
  // Returns the estimated nonzeros of the (thinned) new rows.
  size_t FitMemory(std::vector<uint32_t>* points);
  double TileSize(const std::vector<uint32_t>& points) const;
  // Starting row weights of a round's search over `reduced` (empty on the first).
  std::vector<int64_t> CarriedWeights(const ReduceResult& reduced, uint32_t rows) const;
  // Exact check of a cover on every point; unmet points not yet in R go to
  // pending_. Returns true when the cover meets every demand.
  bool CheckFull(const std::vector<uint32_t>& chosen);
  void Offer(const std::vector<uint32_t>& chosen);
  void Report(const char* phase, double fraction = -1.0);
  // Threads of the local search and the bound's pricing: `threads`, or 2 when
  // it is 0 (all) -- a fixed number, since the search's result depends on it,
  // and the same input should plan the same way on every machine.
  int SearchThreads() const { return o_.threads > 0 ? o_.threads : 2; }
  // A proven bound of the reduced restricted problem (plus its forced
  // columns), raising lower_bound_.
  // `cover`: a cover of the reduced problem (reduced column indices) to seed
  // the LP with; may be empty.
  void Bound(const SparseCover& problem, const ReduceResult& reduced,
             const std::vector<uint32_t>& cover, double time_limit_s);
  // Sorts the points that will become rows and keeps at most
  // max_rows_per_round of them, evenly spread; the others lose their pending
  // mark (a later check finds them again if they stay unmet).
  void Thin(std::vector<uint32_t>* points);
  // Keeps at most `cap` of `points`, evenly spread (order kept).
  void ThinTo(std::vector<uint32_t>* points, size_t cap);
  // Large-neighbourhood search on the best full cover: one window of the
  // floor at a time, its cameras are re-solved on R with all others fixed
  // (RowGenerationOptions::window_m). Sweeps until one improves nothing, the
  // deadline, or the work budget.
  void ImproveByWindows(Clock::time_point deadline, int64_t* work_left);
  // One window's problem: R's rows that `fixed` leaves short, over the other
  // candidates, solved by the local search from `start_cameras`; the
  // solution's candidate ids in *solution. False when nothing is short.
  bool SolveWindow(const std::vector<uint32_t>& fixed,
                   const std::vector<uint32_t>& start_cameras, int64_t* tried,
                   Clock::time_point deadline, int64_t* work_left,
                   std::vector<uint32_t>* solution);
  // The stall rule shared by every local search here (deterministic, in
  // polls of 1024 iterations): stop when the search has gone as long without
  // improving as it took to find its best, and at least min_stall_polls.
  bool Stalled(int64_t polls, int64_t last_improvement) const {
    return o_.stall_stop &&
           polls - last_improvement > std::max(o_.min_stall_polls, last_improvement);
  }

  const coverage::CoverageEngine& engine_;
  const std::vector<geometry::Pose>& poses_;
  const RowGenerationOptions& o_;
  const layout::StopToken& stop_;
  const layout::ProgressSink& progress_;
  const CandidateCoverSink& on_cover_;
  tbb::task_arena arena_;
  Clock::time_point t0_ = Clock::now();

  std::vector<uint32_t> row_points_;  // R: row -> point id
  // Per point: kRow (in R), kPending (found unmet by a check, or chosen as
  // the next rows; joins R at the next round) or 0.
  static constexpr char kRow = 1, kPending = 2;
  std::vector<char> in_rows_;
  // The restricted problem over R (all candidates; row i = row_points_[i]),
  // grown in place each round, and its row-major copy.
  SparseCover problem_;
  SparseRows rows_;
  std::vector<uint32_t> pending_;  // unmet points found by checks, not in R
  std::vector<uint32_t> best_;     // best full cover
  // Exact visible sets (ROI point ids) of candidates in recent covers.
  static constexpr size_t kVisibleCacheBytes = size_t{256} << 20;
  std::unordered_map<uint32_t, std::vector<uint32_t>> visible_cache_;
  size_t visible_cache_bytes_ = 0;
  std::vector<uint16_t> count_;  // per point, scratch of CheckFull
  // Per row of R: the last search's final weight (0: not searched yet).
  std::vector<int64_t> row_weight_;
  bool have_full_ = false;
  int lower_bound_ = 0;
  size_t bounded_rows_ = 0;  // |R| when lower_bound_ was last computed
  RowGenerationResult result_;
};

void RowGenerator::Report(const char* phase, double fraction) {
  if (!progress_) return;
  layout::Progress p;
  p.phase = phase;
  p.cameras = have_full_ ? static_cast<int>(best_.size()) : 0;
  p.lower_bound = lower_bound_;
  p.fraction = fraction;
  p.elapsed_s = SecondsSince(t0_);
  progress_(p);
}

double RowGenerator::TileSize(const std::vector<uint32_t>& points) const {
  if (o_.tile_m > 0.0) return o_.tile_m;
  // About one 64-point kernel word per tile: fewer, fuller tiles when the rows
  // are sparse (a first round), smaller ones when they are dense.
  const coverage::RoiSamples& roi = engine_.roi();
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (uint32_t p : points) {
    x0 = std::min(x0, roi.x[p]);
    x1 = std::max(x1, roi.x[p]);
    y0 = std::min(y0, roi.y[p]);
    y1 = std::max(y1, roi.y[p]);
  }
  const double area = std::max(1.0, double{x1 - x0} * double{y1 - y0});
  const double per_m2 = static_cast<double>(points.size()) / area;
  return std::clamp(std::sqrt(64.0 / std::max(per_m2, 1e-9)), 0.5, 4.0);
}

// The LP/Lagrangian bound of a reduced problem plus its `forced` columns, at
// least `known` (a bound already proven). cover: a seed cover (reduced
// indices; may be empty); cover_size: a full cover's size (0: none yet).
FinalBoundResult ReducedBound(const SparseCover& problem, size_t forced,
                              const std::vector<uint32_t>& cover, size_t cover_size,
                              int known, double time_limit_s, int threads,
                              const std::function<bool()>& should_stop) {
  ColgenOptions co;
  co.time_limit_s = std::max(0.05, time_limit_s);
  co.upper_bound = cover_size > 0 ? static_cast<int64_t>(cover_size - forced) : 0;
  co.should_stop = should_stop;
  co.threads = threads;
  std::vector<std::vector<uint32_t>> seeds;
  if (!cover.empty()) seeds.push_back(cover);
  const ColgenResult b = ColgenBound(problem, seeds, co);
  FinalBoundResult out;
  out.lower_bound =
      std::max(known, static_cast<int>(b.bound + static_cast<int64_t>(forced)));
  if (out.lower_bound > known) out.method = b.lp_optimal ? "lp" : "lagrangian";
  out.time_limited = b.time_limited;
  return out;
}

void RowGenerator::Bound(const SparseCover& problem, const ReduceResult& reduced,
                         const std::vector<uint32_t>& cover, double time_limit_s) {
  Report("grid-bound");
  const FinalBoundResult b = ReducedBound(
      problem, reduced.forced.size(), cover, have_full_ ? best_.size() : 0, lower_bound_,
      time_limit_s, SearchThreads(), [&] { return stop_.stop_requested(); });
  if (b.lower_bound > lower_bound_) {
    lower_bound_ = b.lower_bound;
    result_.bound_method = b.method;
  }
  result_.time_limited |= b.time_limited;
  bounded_rows_ = row_points_.size();
}

std::vector<int64_t> RowGenerator::CarriedWeights(const ReduceResult& reduced,
                                                  uint32_t rows) const {
  if (row_weight_.empty()) return {};  // the first search: all 1
  // The rows the last search weighed keep their weight; the others (new
  // rows, the points its covers missed) start at the mean, level with a
  // typical row rather than far below every row the search learnt was hard.
  int64_t sum = 0, n = 0;
  for (int64_t w : row_weight_)
    if (w > 0) sum += w, ++n;
  const int64_t fresh = std::max<int64_t>(1, n > 0 ? sum / n : 1);
  std::vector<int64_t> weights(rows);
  for (uint32_t i = 0; i < rows; ++i) {
    const uint32_t r = reduced.row_map[i];
    weights[i] = r < row_weight_.size() && row_weight_[r] > 0 ? row_weight_[r] : fresh;
  }
  return weights;
}

size_t RowGenerator::FitMemory(std::vector<uint32_t>* points) {
  const size_t nnz_so_far = problem_.nnz();
  double degree = 0.0;  // candidates per row
  if (!row_points_.empty()) {
    degree = static_cast<double>(nnz_so_far) / static_cast<double>(row_points_.size());
  } else if (!points->empty()) {
    // A sample of the new rows, every n-th.
    std::vector<uint32_t> sample;
    const size_t step = std::max<size_t>(1, points->size() / 64);
    for (size_t i = 0; i < points->size(); i += step) sample.push_back((*points)[i]);
    const coverage::TiledVisibility tiled(engine_, sample, 4.0);
    std::vector<size_t> count(poses_.size(), 0);
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, poses_.size(), 256),
                        [&](const tbb::blocked_range<size_t>& r) {
                          coverage::TiledVisibility::Scratch scratch;
                          std::vector<uint32_t> out;
                          for (size_t j = r.begin(); j < r.end(); ++j) {
                            out.clear();
                            tiled.AppendVisible(poses_[j], 0, &out, &scratch);
                            count[j] = out.size();
                          }
                        });
    });
    size_t total = 0;
    for (size_t c : count) total += c;
    degree = static_cast<double>(total) / static_cast<double>(sample.size());
  }
  auto need = [&](size_t new_rows) {
    const size_t rows = row_points_.size() + new_rows;
    const size_t nnz = nnz_so_far + static_cast<size_t>(degree * new_rows);
    return SelectionMemory(rows, nnz, poses_.size(), nnz <= o_.reduce_max_nnz);
  };
  auto expected_nnz = [&] {
    return static_cast<size_t>(degree * static_cast<double>(points->size()));
  };
  const size_t want = need(points->size());
  result_.peak_bytes = std::max(result_.peak_bytes, want);
  if (o_.memory_limit_bytes == 0 || want <= o_.memory_limit_bytes) return expected_nnz();
  size_t fit = points->size();
  while (fit > 0 && need(fit) > o_.memory_limit_bytes) fit /= 2;
  if (fit < std::max<size_t>(1, points->size() / 10)) {
    std::ostringstream os;
    os << "the selection needs about " << (want >> 20) << " MiB ("
       << row_points_.size() + points->size() << " points x " << poses_.size()
       << " candidates, ~" << static_cast<size_t>(degree) << " candidates per point)"
       << ", over the memory limit of " << (o_.memory_limit_bytes >> 20)
       << " MiB: raise --memory-limit or coarsen the candidate grid (--s-step, "
          "--yaw-step, --pitch-step)";
    throw MemoryLimitError(os.str());
  }
  ThinTo(points, fit);
  result_.peak_bytes = std::max(need(points->size()), result_.peak_bytes);
  return expected_nnz();
}

bool RowGenerator::GrowRows(std::vector<uint32_t>* points) {
  const size_t expected_nnz = FitMemory(points);  // throws when nothing fits
  if (!AddRows(*points, expected_nnz)) return false;
  ++result_.rounds;
  return true;
}

void RowGenerator::Thin(std::vector<uint32_t>* points) {
  std::sort(points->begin(), points->end());
  // A cover's gaps are regions of unmet points; a share of each (evenly
  // spread, so every gap keeps some) usually pins them down, and the rest are
  // found again if not.
  const size_t share = std::max<size_t>(
      64, static_cast<size_t>(
              std::ceil(o_.new_row_share * static_cast<double>(points->size()))));
  ThinTo(points, std::min(o_.max_rows_per_round, share));
}

void RowGenerator::ThinTo(std::vector<uint32_t>* points, size_t cap) {
  if (points->size() <= cap) return;
  std::vector<uint32_t> kept;
  kept.reserve(cap);
  const double stride = static_cast<double>(points->size()) / static_cast<double>(cap);
  size_t next_keep = 0;
  for (size_t i = 0; i < points->size(); ++i) {
    if (kept.size() < cap && i == static_cast<size_t>(std::floor(next_keep * stride))) {
      kept.push_back((*points)[i]);
      ++next_keep;
    } else {
      in_rows_[(*points)[i]] = 0;
    }
  }
  *points = std::move(kept);
}

bool RowGenerator::AddRows(const std::vector<uint32_t>& points, size_t expected_nnz) {
  const coverage::TiledVisibility tiled(engine_, points, TileSize(points));
  const uint32_t offset = static_cast<uint32_t>(row_points_.size());
  const size_t n = poses_.size();
  // Per-candidate lists only for a chunk of candidates at a time, appended
  // to the block as each chunk ends: the round never holds its nonzeros twice.
  const size_t chunk = 4096;
  std::vector<std::vector<uint32_t>> lists(std::min(n, chunk));
  RowBlock block;
  block.start.resize(n + 1, 0);
  block.rows.reserve(expected_nnz + expected_nnz / 16);
  for (size_t b = 0; b < n; b += chunk) {
    if (stop_.stop_requested()) return false;
    const size_t e = std::min(n, b + chunk);
    arena_.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<size_t>(b, e, 64), [&](const tbb::blocked_range<size_t>& r) {
            coverage::TiledVisibility::Scratch scratch;
            for (size_t j = r.begin(); j < r.end(); ++j)
              tiled.AppendVisible(poses_[j], offset, &lists[j - b], &scratch);
          });
    });
    for (size_t j = b; j < e; ++j) {
      block.rows.insert(block.rows.end(), lists[j - b].begin(), lists[j - b].end());
      block.start[j + 1] = block.rows.size();
      lists[j - b].clear();
    }
    Report("rows", static_cast<double>(e) / static_cast<double>(n));
  }
  lists = {};
  // Capped demand of the new rows.
  std::vector<int> degree(tiled.size(), 0);
  for (uint32_t r : block.rows) ++degree[r - offset];
  for (size_t l = 0; l < tiled.size(); ++l) {
    const uint32_t p = tiled.local_to_point()[l];
    row_points_.push_back(p);
    in_rows_[p] = kRow;
    block.demand.push_back(std::min(o_.k, degree[l]));
    if (degree[l] == 0)
      ++result_.uncoverable;
    else if (degree[l] < o_.k)
      ++result_.short_of_k;
  }
  block.num_rows = static_cast<uint32_t>(tiled.size());
  AppendRows(block, &problem_, &rows_);
  return true;
}

bool RowGenerator::CheckFull(const std::vector<uint32_t>& chosen) {
  // The exact sets of the chosen cameras, cached: consecutive covers share
  // most of their cameras. The cache is emptied (between checks, never during
  // one) when it outgrows its budget; missing sets are computed together.
  if (visible_cache_bytes_ > kVisibleCacheBytes) {
    visible_cache_.clear();
    visible_cache_bytes_ = 0;
  }
  std::vector<uint32_t> missing;
  std::vector<geometry::Pose> poses;
  for (uint32_t j : chosen)
    if (!visible_cache_.count(j)) {
      missing.push_back(j);
      poses.push_back(poses_[j]);
    }
  std::vector<coverage::Bitset> visible;
  arena_.execute([&] { visible = engine_.VisibleMany(poses); });
  for (size_t m = 0; m < missing.size(); ++m) {
    std::vector<uint32_t> ids = Ids(visible[m]);
    visible_cache_bytes_ += ids.size() * sizeof(uint32_t) + 64;
    visible_cache_.emplace(missing[m], std::move(ids));
  }
  const size_t n = engine_.roi().size();
  count_.assign(n, 0);
  for (uint32_t j : chosen)
    for (uint32_t i : visible_cache_.at(j))
      if (count_[i] < 65535) ++count_[i];
  // Rows carry their capped demand; points outside R want k.
  bool full = true;
  for (size_t r = 0; r < row_points_.size(); ++r)
    if (count_[row_points_[r]] < problem_.Demand(static_cast<uint32_t>(r))) full = false;
  for (uint32_t p = 0; p < n; ++p) {
    if (in_rows_[p] == kRow || count_[p] >= o_.k) continue;
    full = false;  // a pending point is not a row yet, but must be covered too
    if (in_rows_[p] == kPending) continue;
    in_rows_[p] = kPending;
    pending_.push_back(p);
  }
  return full;
}

void RowGenerator::Offer(const std::vector<uint32_t>& chosen) {
  if (have_full_ && chosen.size() >= best_.size()) return;
  if (!CheckFull(chosen)) return;
  if (!have_full_) result_.greedy_count = static_cast<int>(chosen.size());
  have_full_ = true;
  best_ = chosen;
  std::sort(best_.begin(), best_.end());
  if (on_cover_) on_cover_(best_);
  Report("selection");
}

void RowGenerator::ImproveByWindows(Clock::time_point deadline, int64_t* work_left) {
  if (!have_full_ || !(o_.window_m > 0.0) || best_.size() < o_.window_min_cover ||
      lower_bound_ >= static_cast<int>(best_.size()))
    return;
  auto out_of_time = [&] { return stop_.stop_requested() || Clock::now() >= deadline; };
  // Windows: window_m squares over the footprint of the ROI and the
  // candidates (cameras stand on walls, outside the ROI), stepped by half.
  const coverage::RoiSamples& roi = engine_.roi();
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto extend = [&](double x, double y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  for (size_t i = 0; i < roi.size(); ++i) extend(roi.x[i], roi.y[i]);
  for (const geometry::Pose& pose : poses_)
    extend(pose.translation().x(), pose.translation().y());
  const double w = o_.window_m, step = w / 2.0;
  auto starts = [&](double lo, double hi) {
    std::vector<double> v{lo};
    while (v.back() + w < hi) v.push_back(std::min(v.back() + step, hi - w));
    return v;
  };
  struct Window {
    double x0, y0;
  };
  std::vector<Window> windows;
  for (double wy : starts(y0, y1))
    for (double wx : starts(x0, x1)) windows.push_back({wx, wy});
  int64_t tried = 0;
  for (int sweep = 0; !out_of_time() && *work_left > 0; ++sweep) {
    bool improved = false;
    for (size_t wi = 0; wi < windows.size(); ++wi) {
      if (out_of_time() || *work_left <= 0) return;
      Report("windows", static_cast<double>(wi) / static_cast<double>(windows.size()));
      const Window& win = windows[wi];
      // The cameras standing in the window go; the others stay.
      std::vector<uint32_t> removed, fixed;
      for (uint32_t j : best_) {
        const Eigen::Vector3d t = poses_[j].translation();
        const bool inside = t.x() >= win.x0 - 1e-9 && t.x() <= win.x0 + w + 1e-9 &&
                            t.y() >= win.y0 - 1e-9 && t.y() <= win.y0 + w + 1e-9;
        (inside ? removed : fixed).push_back(j);
      }
      if (removed.size() < 2) continue;
      // Passes: the window's problem on R is solved; a solution with fewer
      // cameras that misses points outside R gets those points as rows (of R,
      // for good) and the window is solved again, from that solution.
      const size_t before = best_.size();
      std::vector<uint32_t> start_cameras = removed;
      for (int pass = 0; pass < o_.window_passes && best_.size() >= before; ++pass) {
        if (out_of_time() || *work_left <= 0) return;
        std::vector<uint32_t> solution;
        if (!SolveWindow(fixed, start_cameras, &tried, deadline, work_left, &solution))
          break;
        if (solution.size() >= removed.size()) break;  // nothing gained on R
        std::vector<uint32_t> candidate = fixed;
        candidate.insert(candidate.end(), solution.begin(), solution.end());
        Offer(candidate);
        if (best_.size() < before || pending_.empty()) break;
        std::vector<uint32_t> missing;
        std::swap(missing, pending_);
        ThinTo(&missing, o_.max_rows_per_round);
        if (!GrowRows(&missing)) return;
        start_cameras = std::move(solution);
      }
      if (best_.size() < before) ++result_.window_improvements;
      improved |= best_.size() < before;
    }
    if (!improved) break;
  }
}

bool RowGenerator::SolveWindow(const std::vector<uint32_t>& fixed,
                               const std::vector<uint32_t>& start_cameras, int64_t* tried,
                               Clock::time_point deadline, int64_t* work_left,
                               std::vector<uint32_t>* solution) {
  constexpr uint32_t kNone = ~uint32_t{0};
  // Rows the fixed cameras leave short, with what they still need.
  std::vector<int32_t> count(problem_.num_rows, 0);
  for (uint32_t j : fixed)
    for (uint32_t r : problem_.Column(j)) ++count[r];
  std::vector<uint32_t> sub_row(problem_.num_rows, kNone), rows_of_sub;
  SparseCover sub;
  for (uint32_t r = 0; r < problem_.num_rows; ++r) {
    const int32_t need = problem_.Demand(r) - count[r];
    if (need <= 0) continue;
    sub_row[r] = static_cast<uint32_t>(rows_of_sub.size());
    rows_of_sub.push_back(r);
    sub.demand.push_back(need);
  }
  sub.num_rows = static_cast<uint32_t>(rows_of_sub.size());
  if (sub.num_rows == 0) return false;
  // Their candidates (ascending), the fixed cameras left out.
  std::vector<uint32_t> sub_col(poses_.size(), kNone);
  for (uint32_t j : fixed) sub_col[j] = kNone - 1;
  std::vector<uint32_t> cols;
  for (uint32_t r : rows_of_sub)
    for (uint32_t j : rows_.Row(r))
      if (sub_col[j] == kNone) {
        sub_col[j] = 0;
        cols.push_back(j);
      }
  std::sort(cols.begin(), cols.end());
  std::vector<uint32_t> column;
  for (size_t c = 0; c < cols.size(); ++c) {
    sub_col[cols[c]] = static_cast<uint32_t>(c);
    column.clear();
    for (uint32_t r : problem_.Column(cols[c]))
      if (sub_row[r] != kNone) column.push_back(sub_row[r]);
    sub.AddColumn(column);
  }
  std::vector<uint32_t> start;
  for (uint32_t j : start_cameras)
    if (sub_col[j] < kNone - 1) start.push_back(sub_col[j]);
  const SparseRows sub_rows = Transpose(sub);
  RwlsOptions ro;
  ro.threads = 1;
  ro.scan_threads = std::min(8, SearchThreads());
  ro.seed = o_.seed + 7919 * static_cast<uint64_t>(++*tried);
  ++result_.window_solves;
  ro.max_work = std::max<int64_t>(1, std::min(*work_left, o_.window_max_work));
  ro.time_limit_s =
      std::max(1e-3, std::chrono::duration<double>(deadline - Clock::now()).count());
  if (!row_weight_.empty())
    for (uint32_t r : rows_of_sub)
      ro.initial_weights.push_back(
          r < row_weight_.size() && row_weight_[r] > 0 ? row_weight_[r] : 1);
  int64_t polls = 0, last_improvement = 0;
  const RwlsResult rw = SolveRwls(
      sub, sub_rows, start, ro,
      [&] { return stop_.stop_requested() || Stalled(++polls, last_improvement); },
      [&](const std::vector<uint32_t>&) { last_improvement = polls; });
  *work_left -= rw.work;
  result_.time_limited |= rw.time_limited;
  solution->clear();
  for (uint32_t c : rw.best) solution->push_back(cols[c]);
  return true;
}

RowGenerationResult RowGenerator::Run() {
  if (std::string e = o_.validate(); !e.empty())
    throw std::invalid_argument("row generation: " + e);
  const coverage::RoiSamples& roi = engine_.roi();
  const auto deadline = t0_ + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(o_.time_limit_s));
  auto out_of_time = [&] { return stop_.stop_requested() || Clock::now() >= deadline; };
  const int64_t total_work = static_cast<int64_t>(o_.time_limit_s * o_.work_per_second);
  int64_t work_left = total_work;
  std::vector<uint32_t> next = InitialRows(
      roi, o_.initial_stride, poses_.size() >= o_.checkerboard_min_candidates);
  for (uint32_t p : next) in_rows_[p] = kPending;
  std::vector<uint32_t> cover;  // best cover of R so far (candidate ids)
  ReduceResult reduced;
  // The problem the search works on: reduced.reduced with its transpose
  // reduced_rows, or (too big to reduce) problem_ and rows_ themselves.
  const SparseCover* searched = &reduced.reduced;
  const SparseRows* searched_rows = &rows_;
  SparseRows reduced_rows;
  bool exact_done = false;  // the ILP proved the optimum of the current R
  int stale_rounds = 0;     // searches in a row that left best_ as it was
  std::vector<uint32_t> last_reduced_cover;  // the search's best, reduced indices
  for (int round = 0; round < o_.max_rounds; ++round) {
    if (out_of_time()) break;
    if (!next.empty()) {
      if (!GrowRows(&next)) break;
      next.clear();
    }
    if (round == 0 && o_.on_first_rows)  // (rows always carry their demand)
      o_.on_first_rows(row_points_,
                       std::vector<int>(problem_.demand.begin(), problem_.demand.end()),
                       result_.peak_bytes);
    const size_t num_cols = poses_.size();
    {
      const SparseCover& problem = problem_;
      result_.nnz = problem.nnz();
      // Repair the previous cover on the grown R: a full cover within seconds.
      cover = GreedyCover(problem, cover);
      Offer(cover);
      if (!pending_.empty()) {
        std::swap(next, pending_);
        Thin(&next);
        continue;
      }
      // R is consistent with every cover seen: reduce and search it.
      Report("reduce");
      ReduceOptions reduce_options;
      // Dominance tests cost up to nnz x row degree; on big problems they remove
      // few columns for their time, so they get a budget of a few passes.
      reduce_options.max_work = static_cast<int64_t>(4 * problem.nnz() + 1000000);
      if (problem.nnz() <= o_.reduce_max_nnz) {
        reduced = Reduce(problem, reduce_options);
        reduced_rows = Transpose(reduced.reduced);
        searched = &reduced.reduced;
        searched_rows = &reduced_rows;
        result_.rows_reduced = problem.num_rows - reduced.reduced.num_rows;
        result_.columns_reduced = problem.num_cols() - reduced.reduced.num_cols();
      } else {
        reduced = Unreduced(problem);
        searched = &problem_;
        searched_rows = &rows_;
        result_.rows_reduced = 0;
        result_.columns_reduced = reduced.counts.empty_columns;
      }
      result_.columns_forced = reduced.forced.size();
    }
    Report("search");
    const SparseCover& search_problem = *searched;
    const SparseRows& rows = *searched_rows;
    if (const char* dump = std::getenv("VANTAGE_RG_DUMP"))
      DumpProblem(search_problem, dump, round);
    // Cover of R in reduced column indices (forced columns left out).
    std::vector<uint32_t> start;
    {
      std::vector<char> is_forced(num_cols, 0);
      for (uint32_t j : reduced.forced) is_forced[j] = 1;
      std::vector<int64_t> to_reduced(num_cols, -1);
      for (size_t c = 0; c < reduced.col_map.size(); ++c)
        to_reduced[reduced.col_map[c]] = c;
      for (uint32_t j : cover)
        if (!is_forced[j] && to_reduced[j] >= 0)
          start.push_back(static_cast<uint32_t>(to_reduced[j]));
    }
    // Small problems: the bound first, so that the search can stop at it.
    // A bound of an earlier R still holds (R only grows), so after the first
    // it is recomputed only when R has grown by early_bound_regrowth.
    if (search_problem.nnz() <= o_.early_bound_max_nnz &&
        (bounded_rows_ == 0 ||
         static_cast<double>(row_points_.size()) >=
             (1.0 + o_.early_bound_regrowth) * static_cast<double>(bounded_rows_)))
      Bound(search_problem, reduced, start, o_.bound_time_limit_s / 2);
    RwlsOptions ro;
    // One search thread: with two, the second seed's covers arrive only at
    // epoch ends, and rounds here are short (measured: no better covers).
    ro.threads = 1;
    // Its scan of candidates split over the cores instead: the same search.
    ro.scan_threads = std::min(8, SearchThreads());
    if (start.size() >= o_.sample_above_cover) ro.sample_columns = o_.sample_columns;
    ro.seed = o_.seed + static_cast<uint64_t>(round);
    ro.max_work = std::max<int64_t>(1, work_left);
    ro.time_limit_s =
        std::max(1e-3, std::chrono::duration<double>(deadline - Clock::now()).count());
    ro.target = static_cast<size_t>(
        std::max<int64_t>(0, lower_bound_ - static_cast<int64_t>(reduced.forced.size())));
    // Stall rule (deterministic, in polls of 1024 iterations): stop when the
    // search has gone as long without improving as it took to find its best,
    // and at least min_stall_polls; or at once when a cover it found missed
    // points outside R (they join R first).
    int64_t polls = 0, last_improvement = 0;
    auto should_stop = [&] {
      ++polls;
      if (stop_.stop_requested()) return true;
      // Covers it found missed points outside R: once there are enough of
      // them (a share of R), they join R first.
      if (pending_.size() >=
          std::max<size_t>(o_.min_pending_rows,
                           static_cast<size_t>(o_.pending_share * row_points_.size())))
        return true;
      return Stalled(polls, last_improvement);
    };
    const size_t best_before = best_.size();
    auto on_improve = [&](const std::vector<uint32_t>& c) {
      last_improvement = polls;
      cover = Expand(reduced, c);
      Offer(cover);
    };
    if (o_.carry_weights)
      ro.initial_weights = CarriedWeights(reduced, search_problem.num_rows);
    const RwlsResult rw =
        SolveRwls(search_problem, rows, start, ro, should_stop, on_improve);
    row_weight_.assign(row_points_.size(), 0);
    for (uint32_t i = 0; i < search_problem.num_rows; ++i)
      row_weight_[reduced.row_map[i]] = rw.weights[i];
    last_reduced_cover = rw.best;
    work_left -= rw.work;
    result_.time_limited |= rw.time_limited;
    cover = Expand(reduced, rw.best);
    Offer(cover);
    // Big covers: once the whole-room search has stopped improving the full
    // cover, windows improve it faster (each re-solves a few cameras).
    stale_rounds = best_.size() < best_before ? 0 : stale_rounds + 1;
    if (o_.window_m > 0.0 && best_.size() >= o_.window_min_cover &&
        stale_rounds >= o_.window_after_stale_rounds)
      break;
    if (!pending_.empty()) {
      std::swap(next, pending_);
      Thin(&next);
      continue;
    }
    // Exact on small reduced problems: the optimum of R, and with it a bound.
    if (search_problem.nnz() <= o_.exact_max_nnz && !out_of_time()) {
      IlpOptions io;
      io.seed = o_.seed;
      io.time_limit_s = std::max(
          1e-3, std::min(o_.exact_time_limit_s,
                         std::chrono::duration<double>(deadline - Clock::now()).count()));
      io.should_stop = [&] { return stop_.stop_requested(); };
      Report("ilp");
      const IlpResult ilp = SolveCoverIlp(search_problem, rw.best, io);
      result_.time_limited |= ilp.time_limited;
      const int bound_r =
          static_cast<int>(ilp.bound) + static_cast<int>(reduced.forced.size());
      if (bound_r > lower_bound_) {
        lower_bound_ = bound_r;
        result_.bound_method = "ilp";
      }
      if (ilp.improved) {
        cover = Expand(reduced, ilp.chosen);
        Offer(cover);
      }
      exact_done = ilp.status == IlpStatus::kOptimal;
      if (!pending_.empty()) {
        std::swap(next, pending_);
        Thin(&next);
        continue;
      }
    }
    break;  // R settled: its best cover is full (or time is up)
  }
  // Anytime: out of time before any full cover (on huge rooms the first rows
  // alone can take the budget). The best cover of R is completed greedily on
  // the points it misses, whose rows join R, until it is full: a layout late
  // rather than none. A stop request (Ctrl-C) ends this too.
  for (int pass = 0; !have_full_ && !stop_.stop_requested() && pass < 32; ++pass) {
    Report("complete");
    std::vector<uint32_t> missing;
    std::swap(missing, next);
    missing.insert(missing.end(), pending_.begin(), pending_.end());
    pending_.clear();
    if (missing.empty()) {
      if (cover.empty() || CheckFull(cover)) break;  // nothing to add: no cover exists
      std::swap(missing, pending_);
    }
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    if (!GrowRows(&missing)) break;
    result_.time_limited = true;
    const SparseCover& problem = problem_;
    result_.nnz = problem.nnz();
    cover = GreedyCover(problem, cover);
    Offer(cover);
  }
  if (!out_of_time()) ImproveByWindows(deadline, &work_left);
  // The search's problem is R itself (not reduced): the best cover seeds the
  // bound's LP.
  if (searched == &problem_) last_reduced_cover = best_;
  // A proven bound of the final R when the ILP did not give one.
  const bool final_bound =
      !exact_done && result_.rounds > 0 && searched->num_rows > 0 &&
      !stop_.stop_requested() && bounded_rows_ != row_points_.size() &&
      !(have_full_ && lower_bound_ >= static_cast<int>(best_.size()));
  const double bound_limit_s = searched->nnz() > o_.large_bound_nnz
                                   ? o_.large_bound_time_limit_s
                                   : o_.bound_time_limit_s;
  if (final_bound && !o_.defer_final_bound)
    Bound(*searched, reduced, last_reduced_cover, bound_limit_s);
  result_.stopped = stop_.stop_requested();
  result_.chosen = best_;
  result_.full = have_full_;
  result_.lower_bound = lower_bound_;
  result_.rows = row_points_;
  result_.row_demand.assign(problem_.demand.begin(), problem_.demand.end());
  result_.optimal = have_full_ && lower_bound_ >= static_cast<int>(best_.size());
  if (final_bound && o_.defer_final_bound) {
    // The job owns what it bounds; the generator (and R's row-major copy) is
    // gone when it runs.
    auto owned = std::make_shared<SparseCover>(
        searched == &problem_ ? std::move(problem_) : std::move(reduced.reduced));
    const size_t forced = reduced.forced.size();
    const size_t cover_size = have_full_ ? best_.size() : 0;
    const int known = lower_bound_;
    const int threads = SearchThreads();
    result_.final_bound = [owned, forced, cover = std::move(last_reduced_cover),
                           cover_size, known, bound_limit_s,
                           threads](const std::function<bool()>& should_stop) {
      return ReducedBound(*owned, forced, cover, cover_size, known, bound_limit_s,
                          threads, should_stop);
    };
  }
  result_.seconds = SecondsSince(t0_);
  return std::move(result_);
}

}  // namespace

std::string RowGenerationOptions::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (k < 1) return "k must be >= 1 (got " + std::to_string(k) + ")";
  if (initial_stride < 1) return "initial stride must be >= 1";
  if (!positive(time_limit_s)) return "time limit must be positive";
  if (!positive(work_per_second)) return "work per second must be positive";
  if (!(tile_m >= 0.0) || !std::isfinite(tile_m)) return "tile size must be >= 0 m";
  if (max_rows_per_round < 1) return "max rows per round must be >= 1";
  if (!(new_row_share > 0.0 && new_row_share <= 1.0))
    return "new row share must be in (0, 1]";
  if (max_rounds < 1) return "max rounds must be >= 1";
  if (!positive(exact_time_limit_s)) return "exact time limit must be positive";
  if (!positive(bound_time_limit_s) || !positive(large_bound_time_limit_s))
    return "bound time limits must be positive";
  if (!(window_m >= 0.0) || !std::isfinite(window_m)) return "window size must be >= 0 m";
  if (window_passes < 1) return "window passes must be >= 1";
  if (window_max_work < 1) return "window work must be >= 1";
  if (!(early_bound_regrowth >= 0.0) || !std::isfinite(early_bound_regrowth))
    return "early bound regrowth must be >= 0";
  if (threads < 0) return "threads must be >= 0";
  return {};
}

size_t DefaultMemoryLimitBytes() { return vantage::DefaultMemoryBudgetBytes(); }

size_t SelectionMemory(size_t rows, size_t nnz, size_t columns, bool reduced) {
  // Per nonzero: the restricted problem and its row-major copy (4 B each,
  // grown in place with up to a quarter of slack), the search's 64-row blocks
  // and the bound's core: ~12 B (measured peaks of the hall, where a round's
  // new block, 4 B, is merged in while the others are held). The reduction's
  // working copies and the transposes of its reduced problem (the search's
  // and the bound's) add ~22 B when it runs (measured on the seed lab and
  // the 6 x 6 room). Plus the per-column and per-row state of the local
  // search.
  return nnz * (reduced ? 34 : 12) + columns * (8 * 3 + 16) + rows * (8 + 4 * 6);
}

RowGenerationResult SelectByRowGeneration(const coverage::CoverageEngine& engine,
                                          const std::vector<geometry::Pose>& poses,
                                          const RowGenerationOptions& options,
                                          const layout::StopToken& stop,
                                          const layout::ProgressSink& progress,
                                          const CandidateCoverSink& on_cover) {
  RowGenerator generator(engine, poses, options, stop, progress, on_cover);
  return generator.Run();
}

}  // namespace vantage::planning
