#include "vantage/runtime/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

namespace vantage::runtime {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Exhaustive reference: best (most allowed pairs, then least cost) matching.
std::pair<int, double> BruteForce(const Eigen::MatrixXd& cost) {
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  int best_pairs = -1;
  double best_cost = kInf;
  std::vector<char> used(cols, 0);
  std::function<void(int, int, double)> rec = [&](int r, int pairs, double total) {
    if (r == rows) {
      if (pairs > best_pairs || (pairs == best_pairs && total < best_cost - 1e-12)) {
        best_pairs = pairs;
        best_cost = total;
      }
      return;
    }
    rec(r + 1, pairs, total);  // row unassigned
    for (int c = 0; c < cols; ++c)
      if (!used[c] && std::isfinite(cost(r, c))) {
        used[c] = 1;
        rec(r + 1, pairs + 1, total + cost(r, c));
        used[c] = 0;
      }
  };
  rec(0, 0, 0.0);
  return {best_pairs, best_cost};
}

void ExpectValid(const Eigen::MatrixXd& cost, const std::vector<int>& a) {
  ASSERT_EQ(static_cast<int>(a.size()), cost.rows());
  std::vector<int> seen;
  for (int r = 0; r < static_cast<int>(a.size()); ++r) {
    if (a[r] < 0) continue;
    ASSERT_LT(a[r], cost.cols());
    EXPECT_TRUE(std::isfinite(cost(r, a[r]))) << "forbidden pair used";
    seen.push_back(a[r]);
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_TRUE(std::adjacent_find(seen.begin(), seen.end()) == seen.end())
      << "column reused";
}

TEST(Assignment, KnownSquareCase) {
  Eigen::MatrixXd c(3, 3);
  c << 4, 1, 3,  //
      2, 0, 5,   //
      3, 2, 2;
  const std::vector<int> a = SolveAssignment(c);
  // Optimum 1 + 2 + 2 = 5: rows -> (1, 0, 2).
  EXPECT_EQ(a, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(AssignmentCost(c, a), 5.0);
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> size(1, 6);
  std::uniform_real_distribution<double> value(-3.0, 10.0);
  std::bernoulli_distribution forbid(0.25);
  for (int trial = 0; trial < 400; ++trial) {
    const int rows = size(rng), cols = size(rng);
    Eigen::MatrixXd c(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int k = 0; k < cols; ++k) c(r, k) = forbid(rng) ? kInf : value(rng);
    const std::vector<int> a = SolveAssignment(c);
    ExpectValid(c, a);
    const auto [pairs, best] = BruteForce(c);
    const int got_pairs =
        static_cast<int>(std::count_if(a.begin(), a.end(), [](int x) { return x >= 0; }));
    EXPECT_EQ(got_pairs, pairs) << "trial " << trial;
    EXPECT_NEAR(AssignmentCost(c, a), best, 1e-9) << "trial " << trial;
  }
}

TEST(Assignment, EmptyAndAllForbidden) {
  EXPECT_TRUE(SolveAssignment(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd(2, 0)), (std::vector<int>{-1, -1}));
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(2, 2, kInf);
  EXPECT_EQ(SolveAssignment(c), (std::vector<int>{-1, -1}));
}

TEST(Assignment, PrefersMoreAllowedPairsOverLowerCost) {
  // Row 0 alone could take column 0 for 0; giving both rows a column costs more
  // but matches two objects, which GNN gating wants.
  Eigen::MatrixXd c(2, 2);
  c << 0, 100,  //
      1, kInf;
  EXPECT_EQ(SolveAssignment(c), (std::vector<int>{1, 0}));
}

}  // namespace
}  // namespace vantage::runtime
