#include "vantage/coverage/report.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <limits>

namespace vantage::coverage {

CoverageReport Summarize(const std::vector<Bitset>& visible, size_t points, int k) {
  CoverageReport r;
  r.points = points;
  r.k = k;
  r.n.assign(points, 0);
  constexpr uint16_t kMax = std::numeric_limits<uint16_t>::max();
  for (const Bitset& b : visible) {
    assert(b.size() == points);
    const size_t count = b.Count();
    r.per_camera_visible.push_back(count);
    r.per_camera_share.push_back(points ? static_cast<double>(count) / points : 0.0);
    const auto& words = b.words();
    for (size_t wi = 0; wi < words.size(); ++wi) {
      uint64_t w = words[wi];
      while (w) {
        uint16_t& n = r.n[wi * 64 + static_cast<size_t>(std::countr_zero(w))];
        if (n < kMax) ++n;
        w &= w - 1;
      }
    }
  }
  int min_n = std::numeric_limits<int>::max();
  for (uint16_t n : r.n) {
    r.sum_n += n;
    if (n == 0) ++r.uncovered;
    if (static_cast<int>(n) >= k) ++r.k_covered;
    min_n = std::min(min_n, static_cast<int>(n));
  }
  r.min_n = points ? min_n : 0;
  r.mean_n = points ? static_cast<double>(r.sum_n) / static_cast<double>(points) : 0.0;
  return r;
}

Bitset AtLeastK(const std::vector<const Bitset*>& visible, size_t points, int k) {
  Bitset out(points);
  if (k <= 0) {
    out.SetAll();
    return out;
  }
  // Counter planes c[0..b) hold the count of each element in binary; `sat`
  // marks elements whose count overflowed 2^b - 1 >= k.
  int planes = 0;
  while ((1 << planes) <= k) ++planes;  // 2^planes > k
  const size_t words = out.num_words();
  uint64_t* dst = out.data();
  std::vector<uint64_t> c(static_cast<size_t>(planes));
  for (size_t w = 0; w < words; ++w) {
    std::fill(c.begin(), c.end(), 0);
    uint64_t sat = 0;
    for (const Bitset* b : visible) {
      if (!b) continue;
      assert(b->size() == points);
      uint64_t carry = b->words()[w];
      for (int p = 0; p < planes && carry; ++p) {
        const uint64_t t = c[p] & carry;
        c[p] ^= carry;
        carry = t;
      }
      sat |= carry;
    }
    // count >= k, comparing bit planes from the top.
    uint64_t gt = 0, eq = ~uint64_t{0};
    for (int p = planes - 1; p >= 0; --p) {
      if ((k >> p) & 1) {
        eq &= c[p];
      } else {
        gt |= eq & c[p];
        eq &= ~c[p];
      }
    }
    dst[w] = sat | gt | eq;
  }
  out.ClearPadding();
  return out;
}

Bitset AtLeastK(const std::vector<Bitset>& visible, size_t points, int k) {
  std::vector<const Bitset*> ptrs;
  ptrs.reserve(visible.size());
  for (const Bitset& b : visible) ptrs.push_back(&b);
  return AtLeastK(ptrs, points, k);
}

}  // namespace vantage::coverage
