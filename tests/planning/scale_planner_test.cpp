#include "vantage/planning/scale_planner.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "set_cover_test_scenes.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/planning/candidates.hpp"

namespace vantage::planning {
namespace {

using coverage::Bitset;
using geometry::DegToRad;
using testing::Exhaustive;

CandidateGridOptions Grid(double s_step_m, double pitch_step_deg, double yaw_step_deg) {
  CandidateGridOptions g;
  g.s_step_m = s_step_m;
  g.pitch_step_rad = DegToRad(pitch_step_deg);
  g.yaw_step_rad = DegToRad(yaw_step_deg);
  return g;
}
CandidateGridOptions TinyGrid() { return Grid(1.0, 30, 40); }
// A finer grid over the corner scene: enough candidates for several rounds.
CandidateGridOptions CornerGrid() { return Grid(0.3, 10, 10); }

struct Instance {
  geometry::Scene scene;
  coverage::CoverageEngine engine;
  std::vector<geometry::Pose> poses;
  std::vector<Bitset> sets;  // dense reference sets
  std::vector<int> need;     // min(k, #candidates seeing the point)
  size_t uncoverable = 0, short_of_k = 0;
};

Instance MakeInstance(const geometry::Scene& scene, const CandidateGridOptions& grid,
                      int k) {
  Instance in{scene, coverage::MakeEngine(scene), {}, {}, {}};
  in.poses = CandidatePoses(scene, MakeCandidates(scene, grid));
  in.sets = in.engine.VisibleMany(in.poses);
  in.need.assign(in.engine.roi().size(), 0);
  for (size_t e = 0; e < in.need.size(); ++e) {
    int c = 0;
    for (const Bitset& s : in.sets) c += s.Test(e);
    in.need[e] = std::min(k, c);
    if (c == 0)
      ++in.uncoverable;
    else if (c < k)
      ++in.short_of_k;
  }
  return in;
}

// The chosen candidates meet every point's capped demand (dense reference).
bool MeetsNeed(const Instance& in, const std::vector<uint32_t>& chosen) {
  std::vector<int> count(in.need.size(), 0);
  for (uint32_t j : chosen)
    for (size_t e : in.sets[j].Indices()) ++count[e];
  for (size_t e = 0; e < count.size(); ++e)
    if (count[e] < in.need[e]) return false;
  return true;
}

RowGenerationOptions Quick(int k) {
  RowGenerationOptions o;
  o.k = k;
  o.time_limit_s = 20.0;
  return o;
}

// Both ways a round's problem is searched: reduced (small problems), and in
// place without reductions (reduce_max_nnz 0: how a hall's is searched).
TEST(SelectByRowGeneration, MatchesExhaustiveSearchOnTinyScenes) {
  for (const size_t reduce_max_nnz : {RowGenerationOptions{}.reduce_max_nnz, size_t{0}}) {
    int checked = 0;
    for (uint64_t seed = 40; seed < 56; ++seed) {
      const Instance in = MakeInstance(testing::RandomTinyScene(seed), TinyGrid(), 1);
      ASSERT_LE(in.poses.size(), 60u);
      const int optimum = Exhaustive(in.sets, in.need, 4);
      if (optimum > 4) continue;
      layout::StopToken stop;
      RowGenerationOptions o = Quick(1);
      o.reduce_max_nnz = reduce_max_nnz;
      const RowGenerationResult r = SelectByRowGeneration(in.engine, in.poses, o, stop);
      SCOPED_TRACE("seed " + std::to_string(seed) + ", reduce_max_nnz " +
                   std::to_string(reduce_max_nnz));
      ASSERT_TRUE(r.full);
      EXPECT_TRUE(MeetsNeed(in, r.chosen));
      EXPECT_EQ(static_cast<int>(r.chosen.size()), optimum);
      EXPECT_LE(r.lower_bound, optimum);
      EXPECT_EQ(r.uncoverable, in.uncoverable);
      EXPECT_TRUE(std::is_sorted(r.chosen.begin(), r.chosen.end()));
      if (reduce_max_nnz == 0) {
        EXPECT_EQ(r.rows_reduced, 0u);
      }
      ++checked;
    }
    EXPECT_GE(checked, 8);
  }
}

TEST(SelectByRowGeneration, KCoverMeetsCappedDemandAndBoundHolds) {
  int checked = 0;
  for (uint64_t seed = 60; seed < 72; ++seed) {
    const Instance in = MakeInstance(testing::RandomTinyScene(seed), TinyGrid(), 2);
    const int optimum = Exhaustive(in.sets, in.need, 5);
    if (optimum > 5) continue;
    layout::StopToken stop;
    const RowGenerationResult r =
        SelectByRowGeneration(in.engine, in.poses, Quick(2), stop);
    ASSERT_TRUE(r.full);
    EXPECT_TRUE(MeetsNeed(in, r.chosen)) << "seed " << seed;
    EXPECT_EQ(static_cast<int>(r.chosen.size()), optimum) << "seed " << seed;
    EXPECT_LE(r.lower_bound, optimum);
    EXPECT_EQ(r.uncoverable, in.uncoverable);
    EXPECT_EQ(r.short_of_k, in.short_of_k);
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

// A finer grid on the corner scene: more candidates than exhaustive search
// handles, so the reference is the cover's validity and the bound's order.
TEST(SelectByRowGeneration, CornerSceneFullCoverAndDeterministic) {
  const Instance in = MakeInstance(testing::CornerScene(), CornerGrid(), 1);
  layout::StopToken stop;
  std::vector<std::vector<uint32_t>> covers;
  const RowGenerationResult a =
      SelectByRowGeneration(in.engine, in.poses, Quick(1), stop, {},
                            [&](const std::vector<uint32_t>& c) { covers.push_back(c); });
  ASSERT_TRUE(a.full);
  EXPECT_TRUE(MeetsNeed(in, a.chosen));
  EXPECT_LE(a.lower_bound, static_cast<int>(a.chosen.size()));
  EXPECT_GE(a.lower_bound, 1);
  // Every checkpointed cover is full and smaller than the one before; the
  // last is the result.
  ASSERT_FALSE(covers.empty());
  for (size_t i = 0; i < covers.size(); ++i) {
    EXPECT_TRUE(MeetsNeed(in, covers[i]));
    if (i > 0) {
      EXPECT_LT(covers[i].size(), covers[i - 1].size());
    }
  }
  EXPECT_EQ(covers.back(), a.chosen);
  const RowGenerationResult b =
      SelectByRowGeneration(in.engine, in.poses, Quick(1), stop);
  EXPECT_EQ(a.chosen, b.chosen);
  EXPECT_EQ(a.rows, b.rows);
}

// The final bound handed to the caller (defer_final_bound) is the one the
// selection would have computed itself: same cover, same rows, same bound,
// and never above the exhaustive optimum. The exact ILP is off so that the
// final bound is needed.
TEST(SelectByRowGeneration, DeferredFinalBoundEqualsTheInlineOne) {
  int deferred = 0;
  for (uint64_t seed = 40; seed < 90; ++seed) {
    const Instance in = MakeInstance(testing::RandomTinyScene(seed), TinyGrid(), 1);
    const int optimum = Exhaustive(in.sets, in.need, 4);
    if (optimum > 4) continue;
    layout::StopToken stop;
    RowGenerationOptions o = Quick(1);
    o.exact_max_nnz = 0;
    o.early_bound_max_nnz = 0;  // no bound during the rounds either
    const RowGenerationResult inline_bound =
        SelectByRowGeneration(in.engine, in.poses, o, stop);
    o.defer_final_bound = true;
    const RowGenerationResult r = SelectByRowGeneration(in.engine, in.poses, o, stop);
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_FALSE(inline_bound.final_bound);  // computed inside
    ASSERT_TRUE(r.full);
    EXPECT_EQ(r.chosen, inline_bound.chosen);
    EXPECT_EQ(r.rows, inline_bound.rows);
    EXPECT_LE(r.lower_bound, inline_bound.lower_bound);
    if (!r.final_bound) {
      EXPECT_EQ(r.lower_bound, inline_bound.lower_bound);
      continue;
    }
    const FinalBoundResult b = r.final_bound([] { return false; });
    EXPECT_EQ(b.lower_bound, inline_bound.lower_bound);
    EXPECT_GE(b.lower_bound, r.lower_bound);
    EXPECT_LE(b.lower_bound, optimum);
    ++deferred;
  }
  EXPECT_GE(deferred, 4);
}

TEST(SelectByRowGeneration, StopsAtOnceWhenStopped) {
  const Instance in = MakeInstance(testing::CornerScene(), TinyGrid(), 1);
  layout::StopToken stop;
  stop.RequestStop();
  const RowGenerationResult r =
      SelectByRowGeneration(in.engine, in.poses, Quick(1), stop);
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.full);
  EXPECT_TRUE(r.chosen.empty());
}

// Anytime: a budget spent before the first round ends still gives a full
// cover (completed greedily on the points the sampled rows missed), marked
// time-limited; and the same cover on a rerun (nothing timing-dependent
// happens once the budget is gone at the first check).
TEST(SelectByRowGeneration, OutOfTimeStillGivesAFullCover) {
  const Instance in = MakeInstance(testing::CornerScene(), CornerGrid(), 1);
  layout::StopToken stop;
  RowGenerationOptions o = Quick(1);
  o.time_limit_s = 1e-9;
  const RowGenerationResult a = SelectByRowGeneration(in.engine, in.poses, o, stop);
  ASSERT_TRUE(a.full);
  EXPECT_TRUE(a.time_limited);
  EXPECT_FALSE(a.stopped);
  EXPECT_TRUE(MeetsNeed(in, a.chosen));
  // No cover is smaller than the exhaustive optimum; the greedy one may be larger.
  const RowGenerationResult best =
      SelectByRowGeneration(in.engine, in.poses, Quick(1), stop);
  ASSERT_TRUE(best.full);
  EXPECT_GE(a.chosen.size(), static_cast<size_t>(best.lower_bound));
  const RowGenerationResult b = SelectByRowGeneration(in.engine, in.poses, o, stop);
  EXPECT_EQ(a.chosen, b.chosen);
}

TEST(SelectByRowGeneration, MemoryLimitRefusesWithAMessage) {
  const Instance in = MakeInstance(testing::CornerScene(), TinyGrid(), 1);
  layout::StopToken stop;
  RowGenerationOptions o = Quick(1);
  o.memory_limit_bytes = 1024;
  try {
    SelectByRowGeneration(in.engine, in.poses, o, stop);
    FAIL() << "expected a memory refusal";
  } catch (const MemoryLimitError& e) {
    EXPECT_NE(std::string(e.what()).find("--memory-limit"), std::string::npos)
        << e.what();
  }
}

TEST(SelectByRowGeneration, ValidateListsBadOptions) {
  RowGenerationOptions o;
  EXPECT_EQ(o.validate(), "");
  o.k = 0;
  EXPECT_NE(o.validate(), "");
  o = {};
  o.time_limit_s = -1;
  EXPECT_NE(o.validate(), "");
  o = {};
  o.new_row_share = 0.0;
  EXPECT_NE(o.validate(), "");
  o = {};
  o.window_m = -1.0;
  EXPECT_NE(o.validate(), "");
  o = {};
  o.window_passes = 0;
  EXPECT_NE(o.validate(), "");
  o = {};
  o.early_bound_regrowth = -0.5;
  EXPECT_NE(o.validate(), "");
}

// The checkerboard initial rows (every other column, both parities of
// rows) still give the exhaustive optimum on tiny scenes, the same for the
// same seed.
TEST(SelectByRowGeneration, CheckerboardRowsKeepTheOptimum) {
  int checked = 0;
  for (uint64_t seed = 40; seed < 56; ++seed) {
    const Instance in = MakeInstance(testing::RandomTinyScene(seed), TinyGrid(), 1);
    const int optimum = Exhaustive(in.sets, in.need, 4);
    if (optimum > 4) continue;
    RowGenerationOptions o = Quick(1);
    o.checkerboard_min_candidates = 0;
    layout::StopToken stop;
    const RowGenerationResult r = SelectByRowGeneration(in.engine, in.poses, o, stop);
    const RowGenerationResult again = SelectByRowGeneration(in.engine, in.poses, o, stop);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ASSERT_TRUE(r.full);
    EXPECT_TRUE(MeetsNeed(in, r.chosen));
    EXPECT_EQ(static_cast<int>(r.chosen.size()), optimum);
    EXPECT_LE(r.lower_bound, optimum);
    EXPECT_EQ(r.chosen, again.chosen);
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

// The corner scene with windows of a few cameras each, on a cover the
// windows can improve (one search only, then the windows): every cover handed
// out is full, each smaller than the one before, and a window improved one.
TEST(SelectByRowGeneration, WindowCoversAreFullAndShrink) {
  const Instance in = MakeInstance(testing::CornerScene(), CornerGrid(), 1);
  RowGenerationOptions o = Quick(1);
  o.window_m = 1.5;
  o.window_min_cover = 1;
  o.window_after_stale_rounds = 0;
  o.max_rounds = 1;  // one search, then the windows
  std::vector<std::vector<uint32_t>> covers;
  layout::StopToken stop;
  const RowGenerationResult r =
      SelectByRowGeneration(in.engine, in.poses, o, stop, {},
                            [&](const std::vector<uint32_t>& c) { covers.push_back(c); });
  ASSERT_TRUE(r.full);
  ASSERT_FALSE(covers.empty());
  for (size_t i = 0; i < covers.size(); ++i) {
    EXPECT_TRUE(MeetsNeed(in, covers[i])) << "cover " << i;
    if (i > 0) {
      EXPECT_LT(covers[i].size(), covers[i - 1].size());
    }
  }
  EXPECT_EQ(covers.back(), r.chosen);
  EXPECT_GT(r.window_solves, 0);
  EXPECT_GT(r.window_improvements, 0);
}

TEST(SelectionMemory, GrowsWithNonzeros) {
  EXPECT_LT(SelectionMemory(100, 1000, 50, true), SelectionMemory(100, 100000, 50, true));
  EXPECT_LT(SelectionMemory(100, 1000, 50, true),
            SelectionMemory(100000, 1000, 50, true));
  // The reduction's copies cost extra.
  EXPECT_LT(SelectionMemory(100, 100000, 50, false),
            SelectionMemory(100, 100000, 50, true));
}

}  // namespace
}  // namespace vantage::planning
