#pragma once
// Rectangular linear assignment (Hungarian / Kuhn-Munkres with potentials,
// O(n^2 m)) for gated global-nearest-neighbour association.

#include <Eigen/Core>
#include <vector>

namespace vantage::runtime {

// cost(r, c): cost of pairing row r with column c; +infinity forbids the pair
// (e.g. outside the gate). Finite entries must not be NaN.
// Returns, for each row, its column or -1. Among all one-to-one matchings it
// maximises the number of allowed pairs, then minimises their total cost.
// Ties are broken deterministically. Pure function => thread-safe.
std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost);

// Sum of cost(r, assignment[r]) over assigned rows.
double AssignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& assignment);

}  // namespace vantage::runtime
