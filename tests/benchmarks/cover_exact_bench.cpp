// How far the LP bound is from the optimum of a dumped planner instance (a
// restricted problem R; planner_dump.hpp): RWLS gives a cover of R, then CBC
// with its default cuts (and no primal heuristics: the cover is the cutoff)
// looks for a smaller one. Prints the cover, CBC's log (root LP, the root
// bound after cuts, the bound against nodes) and its final best and bound.
// A bound of R holds for every point (R is a subset of them); a cover of R may
// miss points outside R, so its size is not the plan's.
//
// Usage: cover_exact_bench DUMP [CBC time limit s (600)] [RWLS time s (10)]
// Figures go to docs/performance.md (issue 11, session 10).
#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "planner_dump.hpp"
#include "vantage/planning/rwls.hpp"
#include "vantage/planning/sparse_cover.hpp"

int main(int argc, char** argv) {
  using namespace vantage::planning;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DUMP [CBC seconds (600)] [RWLS seconds (10)]\n",
                 argv[0]);
    return 2;
  }
  try {
    const SparseCover p = bench::LoadPlannerDump(argv[1]);
    const double cbc_s = argc > 2 ? std::atof(argv[2]) : 600.0;
    RwlsOptions ro;
    ro.time_limit_s = argc > 3 ? std::atof(argv[3]) : 10.0;
    ro.threads = 1;
    std::printf("%s: %u rows x %zu cols, %zu nnz\n", argv[1], p.num_rows, p.num_cols(),
                p.nnz());
    const RwlsResult cover = SolveRwls(p, Transpose(p), {}, ro);
    std::printf("RWLS cover of R: %zu columns in %.1f s\n", cover.best.size(),
                cover.seconds);
    std::fflush(stdout);

    const int cols = static_cast<int>(p.num_cols());
    std::vector<CoinBigIndex> starts(p.col_start.begin(), p.col_start.end());
    std::vector<int> rows(p.col_rows.begin(), p.col_rows.end());
    std::vector<int> lengths(cols);
    for (int j = 0; j < cols; ++j)
      lengths[j] = static_cast<int>(starts[j + 1] - starts[j]);
    const std::vector<double> ones(p.nnz(), 1.0);
    const CoinPackedMatrix matrix(true, static_cast<int>(p.num_rows), cols,
                                  static_cast<CoinBigIndex>(p.nnz()), ones.data(),
                                  rows.data(), starts.data(), lengths.data());
    const std::vector<double> col_lo(cols, 0.0), col_hi(cols, 1.0), cost(cols, 1.0);
    std::vector<double> row_lo(p.num_rows), row_hi(p.num_rows, COIN_DBL_MAX);
    for (uint32_t r = 0; r < p.num_rows; ++r) row_lo[r] = p.Demand(r);
    OsiClpSolverInterface solver;
    solver.loadProblem(matrix, col_lo.data(), col_hi.data(), cost.data(), row_lo.data(),
                       row_hi.data());
    for (int j = 0; j < cols; ++j) solver.setInteger(j);
    CbcModel model(solver);
    std::vector<double> x(cols, 0.0);
    for (uint32_t j : cover.best) x[j] = 1.0;
    model.setBestSolution(x.data(), cols, static_cast<double>(cover.best.size()), true);
    CbcSolverUsefulData data;
    CbcMain0(model, data);
    const std::string cutoff =
        std::to_string(static_cast<double>(cover.best.size()) - 0.5);
    const std::string seconds = std::to_string(cbc_s);
    const char* args[] = {"cover_exact_bench",
                          "-cutoff",
                          cutoff.c_str(),
                          "-heur",
                          "off",
                          "-feas",
                          "off",
                          "-sec",
                          seconds.c_str(),
                          "-solve",
                          "-quit"};
    CbcMain1(static_cast<int>(std::size(args)), args, model, nullptr, data);
    const bool smaller =
        model.getSolutionCount() > 0 &&
        model.getObjValue() < static_cast<double>(cover.best.size()) - 0.5;
    std::printf("CBC: %s, bound %.4f after %d nodes\n",
                smaller ? "found a smaller cover" : "no smaller cover",
                model.getBestPossibleObjValue(), model.getNodeCount());
    if (smaller) std::printf("CBC cover: %.0f columns\n", model.getObjValue());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cover_exact_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
