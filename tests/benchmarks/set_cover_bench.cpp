// Unicost set cover: cover size against time for RWLS (anytime curve) next to
// greedy, on seeded random instances shaped like the OR-Library families (200-1000
// rows x 1000-10000 columns, density 2-20 %, every row covered by >= 2 columns)
// and, when given, on OR-Library files (format of scpinfo.html; costs ignored).
// Prints a table; figures go to docs/performance.md.
//
//   set_cover_bench [--seconds S] [--seed N] [--demand D] [--random-only | --cyc-only]
//                   [--work] [--iterations N] [--threads T] [--scan-threads T]
//                   [--sample K]
//                   [--dump DUMP[=BEST] ...]
//                   [FILE[=BEST] ...]
//
// --dump reads a planner dump (VANTAGE_RG_DUMP: little endian u32 rows, u64
// cols, u64 nnz, u64 col_start[cols + 1], u32 col_rows[nnz], i32 demand[rows])
// and prints its shape and the cover at 5, 15, 30 and 60 s (as far as
// --seconds reaches), with iterations, work units and CPU seconds (the machine
// may be shared); --iterations caps the run (same path for the same seed);
// --scan-threads splits each row's scan (RwlsOptions::scan_threads).
//
// Without files: generated CYC(6..10) (run to their best-known size) and the
// random shapes. FILE=BEST runs to the best-known size BEST; last_s is then the
// time to reach it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "../planning/or_library.hpp"
#include "planner_dump.hpp"
#include "vantage/planning/rwls.hpp"
#include "vantage/planning/sparse_cover.hpp"

namespace {

using namespace vantage::planning;
using Clock = std::chrono::steady_clock;

// m rows, n columns; column j covers about density * m random rows (at least
// 1); rows left with fewer than 2 columns get random extra columns.
SparseCover RandomInstance(uint32_t m, uint32_t n, double density, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::vector<char>> cover(n, std::vector<char>(m, 0));
  std::vector<int> row_degree(m, 0);
  std::binomial_distribution<int> size(static_cast<int>(m), density);
  for (uint32_t j = 0; j < n; ++j) {
    const int k = std::max(1, size(rng));
    for (int added = 0; added < k;) {
      const uint32_t r = rng() % m;
      if (!cover[j][r]) {
        cover[j][r] = 1;
        ++row_degree[r];
        ++added;
      }
    }
  }
  for (uint32_t r = 0; r < m; ++r)
    while (row_degree[r] < 2) {
      const uint32_t j = rng() % n;
      if (!cover[j][r]) {
        cover[j][r] = 1;
        ++row_degree[r];
      }
    }
  SparseCover p;
  p.num_rows = m;
  std::vector<uint32_t> col;
  for (uint32_t j = 0; j < n; ++j) {
    col.clear();
    for (uint32_t r = 0; r < m; ++r)
      if (cover[j][r]) col.push_back(r);
    p.AddColumn(col);
  }
  return p;
}

// Grossman and Wool's CYC(k): the 4-cycles of the k-cube (rows) hit by its
// edges (columns); isomorphic to OR-Library scpcyc0k (k = 6: 240 x 192).
SparseCover HypercubeCycles(int k) {
  const uint32_t vertices = 1u << k;
  // Edge (v, v ^ 2^i) for v with bit i clear.
  std::vector<uint32_t> edge(size_t{vertices} * k, 0);
  uint32_t edges = 0;
  for (int i = 0; i < k; ++i)
    for (uint32_t v = 0; v < vertices; ++v)
      if (!(v >> i & 1)) edge[size_t{v} * k + i] = edges++;
  std::vector<std::vector<uint32_t>> cols(edges);
  uint32_t row = 0;
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j)
      for (uint32_t v = 0; v < vertices; ++v) {
        if (v >> i & 1 || v >> j & 1) continue;
        for (uint32_t e :
             {edge[size_t{v} * k + i], edge[size_t{v} * k + j],
              edge[size_t{v | 1u << i} * k + j], edge[size_t{v | 1u << j} * k + i]})
          cols[e].push_back(row);
        ++row;
      }
  SparseCover p;
  p.num_rows = row;
  for (const auto& c : cols) p.AddColumn(c);
  return p;
}

using vantage::planning::testing::ReadOrLibraryFile;

// A planner dump (planner_dump.hpp). Empty problem when unreadable (RunDump
// reports it).
SparseCover ReadDump(const std::string& path) {
  try {
    return bench::LoadPlannerDump(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return {};
  }
}

struct Curve {
  std::vector<std::pair<double, size_t>> points;  // (s, size) at each improvement
  size_t At(double s, size_t start) const {
    size_t best = start;
    for (auto [t, size] : points)
      if (t <= s) best = size;
    return best;
  }
};

void Run(const std::string& name, const SparseCover& p, double seconds, uint64_t seed,
         size_t best_known) {
  if (std::string e = p.validate(); !e.empty() || p.num_cols() == 0) {
    std::printf("%-26s invalid: %s\n", name.c_str(), e.c_str());
    return;
  }
  const SparseRows rows = Transpose(p);
  SparseCover feasible = p;
  feasible.demand = FeasibleDemand(p);
  const auto g0 = Clock::now();
  const size_t greedy = GreedyCover(feasible).size();
  const double greedy_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - g0).count();

  RwlsOptions o;
  o.seed = seed;
  o.time_limit_s = seconds;
  o.target = best_known;
  Curve curve;
  const auto t0 = Clock::now();
  const RwlsResult r = SolveRwls(p, rows, {}, o, {}, [&](const std::vector<uint32_t>& c) {
    curve.points.push_back(
        {std::chrono::duration<double>(Clock::now() - t0).count(), c.size()});
  });
  if (!MeetsDemand(feasible, r.best))
    std::printf("!! %s: result is not a cover\n", name.c_str());
  const double last = curve.points.empty() ? 0.0 : curve.points.back().first;
  std::printf("%-26s %7zu %6.1f | %5zu %5zu %5zu %5zu | %7.3f %9.0f %6.0f", name.c_str(),
              greedy, greedy_ms, curve.At(0.1, r.initial), curve.At(1.0, r.initial),
              curve.At(5.0, r.initial), r.best.size(), last,
              static_cast<double>(r.iterations) / r.seconds, r.work / r.seconds / 1e6);
  if (best_known > 0)
    std::printf("  bks %zu %s", best_known,
                r.best.size() <= best_known ? "reached" : "not reached");
  std::printf("\n");
}

// Deterministic figures: the cover after fixed work budgets (machine-independent;
// each budget is its own run, a prefix of the next).
void RunWork(const std::string& name, const SparseCover& p, uint64_t seed,
             size_t best_known) {
  const SparseRows rows = Transpose(p);
  SparseCover feasible = p;
  feasible.demand = FeasibleDemand(p);
  std::printf("%-26s %7zu |", name.c_str(), GreedyCover(feasible).size());
  for (int64_t budget :
       {int64_t{10'000'000}, int64_t{100'000'000}, int64_t{1'000'000'000}}) {
    RwlsOptions o;
    o.seed = seed;
    o.max_work = budget;
    o.time_limit_s = 600.0;
    o.target = best_known;
    const RwlsResult r = SolveRwls(p, rows, {}, o);
    std::printf(" %6zu%s", r.best.size(), r.time_limited ? "*" : " ");
  }
  if (best_known > 0) std::printf("  bks %zu", best_known);
  std::printf("\n");
}

// A dump: its shape, then one timed run with the cover at 5/15/30/60 s.
void RunDump(const std::string& name, const SparseCover& p, double seconds, uint64_t seed,
             size_t best_known, int64_t iterations, int threads, int scan_threads,
             uint32_t sample) {
  if (std::string e = p.validate(); !e.empty() || p.num_cols() == 0) {
    std::printf("%-12s invalid: %s\n", name.c_str(), e.c_str());
    return;
  }
  std::vector<size_t> degree(p.num_rows, 0);
  for (uint32_t r : p.col_rows) ++degree[r];
  size_t max_col = 0;
  for (size_t j = 0; j < p.num_cols(); ++j)
    max_col = std::max(max_col, p.Column(j).size());
  int32_t max_demand = 0;
  for (uint32_t r = 0; r < p.num_rows; ++r)
    max_demand = std::max(max_demand, p.Demand(r));
  std::printf(
      "%-12s %u x %zu nnz %zu: row degree %zu..%zu, column <= %zu, demand <= %d\n",
      name.c_str(), p.num_rows, p.num_cols(), p.nnz(),
      *std::min_element(degree.begin(), degree.end()),
      *std::max_element(degree.begin(), degree.end()), max_col, max_demand);
  const auto l0 = Clock::now();
  const SparseRows rows = Transpose(p);
  const double transpose_s = std::chrono::duration<double>(Clock::now() - l0).count();
  RwlsOptions o;
  o.seed = seed;
  o.time_limit_s = seconds;
  o.target = best_known;
  o.max_iterations = iterations;
  o.threads = threads;
  o.scan_threads = scan_threads;
  o.sample_columns = sample;
  Curve curve;
  const std::clock_t c0 = std::clock();
  const auto t0 = Clock::now();
  const RwlsResult r = SolveRwls(p, rows, {}, o, {}, [&](const std::vector<uint32_t>& c) {
    curve.points.push_back(
        {std::chrono::duration<double>(Clock::now() - t0).count(), c.size()});
  });
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  SparseCover feasible = p;
  feasible.demand = FeasibleDemand(p);
  if (!MeetsDemand(feasible, r.best))
    std::printf("!! %s: result is not a cover\n", name.c_str());
  std::printf("%-12s transpose %.2fs start %zu |", name.c_str(), transpose_s, r.initial);
  for (double s : {5.0, 15.0, 30.0, 60.0})
    if (s <= seconds + 1e-9) std::printf(" %.0fs %zu", s, curve.At(s, r.initial));
  std::printf(
      " | end %zu last %.2fs | %lld it %.3g work %.1fs cpu %.1fs (%.0f it/s, %.0f "
      "work/it)\n",
      r.best.size(), curve.points.empty() ? 0.0 : curve.points.back().first,
      static_cast<long long>(r.iterations), static_cast<double>(r.work), r.seconds, cpu_s,
      static_cast<double>(r.iterations) / r.seconds,
      static_cast<double>(r.work) /
          std::max<double>(1.0, static_cast<double>(r.iterations)));
  std::printf("%-12s curve:", name.c_str());
  for (auto [t, size] : curve.points) std::printf(" %zu@%.2f", size, t);
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5.0;
  uint64_t seed = 1;
  int32_t demand = 1;
  int64_t iterations = 0;
  int threads = RwlsOptions{}.threads;
  int scan_threads = RwlsOptions{}.scan_threads;
  uint32_t sample = RwlsOptions{}.sample_columns;
  bool random = true, cycles = true, by_work = false;
  std::vector<std::string> files, dumps;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--sample" && i + 1 < argc) {
      sample = static_cast<uint32_t>(std::atoi(argv[++i]));
    } else if (a == "--scan-threads" && i + 1 < argc) {
      scan_threads = std::atoi(argv[++i]);
    } else if (a == "--iterations" && i + 1 < argc) {
      iterations = std::atoll(argv[++i]);
    } else if (a == "--demand" && i + 1 < argc) {
      demand = std::atoi(argv[++i]);
    } else if (a == "--work") {
      by_work = true;
    } else if (a == "--dump" && i + 1 < argc) {
      dumps.push_back(argv[++i]);
    } else if (a == "--random-only") {
      cycles = false;
    } else if (a == "--cyc-only") {
      random = false;
    } else {
      files.push_back(a);
    }
  }
  for (const std::string& f : dumps) {
    const size_t eq = f.find('=');
    const std::string path = f.substr(0, eq);
    const size_t best = eq == std::string::npos ? 0 : std::stoul(f.substr(eq + 1));
    RunDump(path.substr(path.find_last_of('/') + 1), ReadDump(path), seconds, seed, best,
            iterations, threads, scan_threads, sample);
  }
  if (!dumps.empty() && files.empty()) return 0;
  if (by_work) {
    std::printf("RWLS cover size after a work budget, seed %llu, demand %d\n",
                static_cast<unsigned long long>(seed), demand);
    std::printf("%-26s %7s | %7s %7s %7s\n", "instance", "greedy", "1e7", "1e8", "1e9");
  } else {
    std::printf("RWLS, one run per instance, seed %llu, wall cap %.1f s, demand %d\n",
                static_cast<unsigned long long>(seed), seconds, demand);
    std::printf("%-26s %7s %6s | %5s %5s %5s %5s | %7s %9s %6s\n", "instance", "greedy",
                "ms", "0.1s", "1s", "5s", "end", "last_s", "iter/s", "Mwork/s");
  }
  auto run = [&](const std::string& name, const SparseCover& p, size_t best) {
    if (by_work) {
      RunWork(name, p, seed, best);
    } else {
      Run(name, p, seconds, seed, best);
    }
  };
  struct Shape {
    uint32_t m, n;
    double density;
  };
  const Shape shapes[] = {{200, 1000, 0.02},  {200, 2000, 0.02}, {200, 1000, 0.05},
                          {300, 3000, 0.02},  {300, 3000, 0.05}, {400, 4000, 0.02},
                          {500, 5000, 0.10},  {500, 5000, 0.20}, {1000, 10000, 0.02},
                          {1000, 10000, 0.05}};
  // Best known CYC sizes (unicost): fontanf/setcoveringsolver data/data.csv and
  // pinam45/USCP (after Kritter et al. 2019); see tests/data/scp/README.md.
  const size_t cyc_best[] = {60, 144, 342, 772, 1798};
  if (files.empty() && cycles)
    for (int k = 6; k <= 10; ++k)
      run("cyc" + std::to_string(k) + " (generated)", HypercubeCycles(k),
          cyc_best[k - 6]);
  if (files.empty() && random)
    for (const Shape& s : shapes) {
      SparseCover p = RandomInstance(s.m, s.n, s.density, seed * 7919 + s.m + s.n);
      if (demand > 1) p.demand.assign(p.num_rows, demand);
      char name[64];
      std::snprintf(name, sizeof name, "rand %ux%u %.0f%%", s.m, s.n, 100 * s.density);
      run(name, p, 0);
    }
  for (const std::string& f : files) {
    const size_t eq = f.find('=');
    const std::string path = f.substr(0, eq);
    const size_t best = eq == std::string::npos ? 0 : std::stoul(f.substr(eq + 1));
    SparseCover p = ReadOrLibraryFile(path);
    if (demand > 1) p.demand.assign(p.num_rows, demand);
    run(path.substr(path.find_last_of('/') + 1), p, best);
  }
  return 0;
}
