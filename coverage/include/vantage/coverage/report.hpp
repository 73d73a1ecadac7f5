#pragma once
// Counts from per-camera visibility bitsets: n(P), uncovered points, sum n(P),
// k-coverage. Pure functions; thread-safe.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/coverage/bitset.hpp"

namespace vantage::coverage {

struct CoverageReport {
  size_t points = 0;     // ROI size
  size_t uncovered = 0;  // points with n = 0
  uint64_t sum_n = 0;    // sum over points of n(P)
  int min_n = 0;         // min over points (0 when points = 0)
  double mean_n = 0.0;   // sum_n / points (0 when points = 0)
  int k = 1;
  size_t k_covered = 0;                    // points with n >= k
  std::vector<size_t> per_camera_visible;  // popcount of each camera's set
  std::vector<double> per_camera_share;    // per_camera_visible / points
  std::vector<uint16_t> n;                 // n(P) per point, saturating at 65535
};

// visible[c] is camera c's set over `points` elements (each of size `points`).
CoverageReport Summarize(const std::vector<Bitset>& visible, size_t points, int k = 1);

// Elements covered by >= k of the sets, by bit-sliced saturating counters
// (O(words * cameras * log k)). k <= 0 gives every element.
Bitset AtLeastK(const std::vector<Bitset>& visible, size_t points, int k);

// Same over pointers (optimisers keep their sets elsewhere); null entries skipped.
Bitset AtLeastK(const std::vector<const Bitset*>& visible, size_t points, int k);

}  // namespace vantage::coverage
