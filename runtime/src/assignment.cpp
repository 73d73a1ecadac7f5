#include "vantage/runtime/assignment.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace vantage::runtime {
namespace {

// Classic potentials formulation for n <= m (every row gets a column).
// a is 1-based internally; returns row -> column (0-based).
std::vector<int> HungarianRowsLeColumns(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  assert(n <= m);
  const double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);  // p[j]: row matched to column j
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, kInf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j)
    if (p[j] != 0) row_to_col[p[j] - 1] = j - 1;
  return row_to_col;
}

}  // namespace

std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost) {
  const int rows = static_cast<int>(cost.rows());
  const int cols = static_cast<int>(cost.cols());
  std::vector<int> result(rows, -1);
  if (rows == 0 || cols == 0) return result;

  // Forbidden pairs get a penalty larger than any full set of allowed pairs, so
  // the optimum first uses as few of them as possible (= most allowed pairs).
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = cost(r, c);
      assert(!std::isnan(x));
      if (std::isfinite(x)) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
  if (!std::isfinite(lo)) return result;  // nothing allowed
  const int k = std::min(rows, cols);
  const double penalty = (hi - lo + 1.0) * (k + 1);

  const bool transpose = rows > cols;
  Eigen::MatrixXd shifted(transpose ? cols : rows, transpose ? rows : cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = cost(r, c);
      const double s = std::isfinite(x) ? x - lo : penalty;
      if (transpose)
        shifted(c, r) = s;
      else
        shifted(r, c) = s;
    }
  const std::vector<int> matched = HungarianRowsLeColumns(shifted);
  for (int i = 0; i < static_cast<int>(matched.size()); ++i) {
    const int j = matched[i];
    if (j < 0) continue;
    const int r = transpose ? j : i;
    const int c = transpose ? i : j;
    if (std::isfinite(cost(r, c))) result[r] = c;
  }
  return result;
}

double AssignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& assignment) {
  double total = 0.0;
  for (int r = 0; r < static_cast<int>(assignment.size()); ++r)
    if (assignment[r] >= 0) total += cost(r, assignment[r]);
  return total;
}

}  // namespace vantage::runtime
