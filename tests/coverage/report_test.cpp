#include "vantage/coverage/report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace vantage::coverage {
namespace {

std::vector<Bitset> RandomSets(size_t cameras, size_t points, double p,
                               std::mt19937& rng) {
  std::bernoulli_distribution bit(p);
  std::vector<Bitset> sets(cameras, Bitset(points));
  for (auto& s : sets)
    for (size_t i = 0; i < points; ++i) s.Set(i, bit(rng));
  return sets;
}

std::vector<int> NaiveCounts(const std::vector<Bitset>& sets, size_t points) {
  std::vector<int> n(points, 0);
  for (const auto& s : sets)
    for (size_t i = 0; i < points; ++i) n[i] += s.Test(i);
  return n;
}

TEST(Summarize, MatchesNaiveCounts) {
  std::mt19937 rng(2);
  for (size_t points : {1, 64, 130, 1000}) {
    for (size_t cameras : {0, 1, 3, 9}) {
      const auto sets = RandomSets(cameras, points, 0.3, rng);
      const std::vector<int> n = NaiveCounts(sets, points);
      for (int k : {1, 2, 3}) {
        const CoverageReport r = Summarize(sets, points, k);
        EXPECT_EQ(r.points, points);
        EXPECT_EQ(r.k, k);
        ASSERT_EQ(r.n.size(), points);
        uint64_t sum = 0;
        size_t uncovered = 0, kcov = 0;
        for (size_t i = 0; i < points; ++i) {
          ASSERT_EQ(r.n[i], n[i]);
          sum += static_cast<uint64_t>(n[i]);
          uncovered += n[i] == 0;
          kcov += n[i] >= k;
        }
        EXPECT_EQ(r.sum_n, sum);
        EXPECT_EQ(r.uncovered, uncovered);
        EXPECT_EQ(r.k_covered, kcov);
        EXPECT_EQ(r.min_n, *std::min_element(n.begin(), n.end()));
        EXPECT_DOUBLE_EQ(r.mean_n,
                         static_cast<double>(sum) / static_cast<double>(points));
        ASSERT_EQ(r.per_camera_visible.size(), cameras);
        for (size_t c = 0; c < cameras; ++c) {
          EXPECT_EQ(r.per_camera_visible[c], sets[c].Count());
          EXPECT_DOUBLE_EQ(r.per_camera_share[c], static_cast<double>(sets[c].Count()) /
                                                      static_cast<double>(points));
        }
      }
    }
  }
}

TEST(Summarize, EmptyRoi) {
  const CoverageReport r = Summarize({}, 0, 1);
  EXPECT_EQ(r.points, 0u);
  EXPECT_EQ(r.min_n, 0);
  EXPECT_EQ(r.mean_n, 0.0);
}

TEST(AtLeastK, MatchesNaiveCountsIncludingSaturation) {
  std::mt19937 rng(4);
  for (size_t points : {1, 63, 64, 65, 777}) {
    for (size_t cameras : {0, 1, 2, 5, 13, 20}) {
      const auto sets = RandomSets(cameras, points, 0.4, rng);
      const std::vector<int> n = NaiveCounts(sets, points);
      for (int k : {-1, 0, 1, 2, 3, 4, 5, 7, 8, 12}) {
        const Bitset got = AtLeastK(sets, points, k);
        ASSERT_EQ(got.size(), points);
        for (size_t i = 0; i < points; ++i)
          ASSERT_EQ(got.Test(i), n[i] >= k) << "k " << k << " n " << n[i];
        EXPECT_EQ(got.Count(), Summarize(sets, points, k).k_covered);
      }
    }
  }
}

TEST(AtLeastK, PointerOverloadSkipsNulls) {
  std::mt19937 rng(6);
  const auto sets = RandomSets(4, 300, 0.5, rng);
  const std::vector<const Bitset*> ptrs = {&sets[0], nullptr, &sets[1], &sets[2],
                                           &sets[3]};
  for (int k : {1, 2, 3, 4}) EXPECT_EQ(AtLeastK(ptrs, 300, k), AtLeastK(sets, 300, k));
}

}  // namespace
}  // namespace vantage::coverage
