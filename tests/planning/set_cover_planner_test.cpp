#include "vantage/planning/set_cover_planner.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "bounds_check.hpp"
#include "set_cover_test_scenes.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/face.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/report/evaluate.hpp"

namespace vantage::planning {
namespace {

using namespace vantage::layout;  // the layout data every module exchanges
using namespace vantage::report;  // EvaluateLayout: the reference coverage check

using coverage::Bitset;
using geometry::DegToRad;
using testing::Exhaustive;

// ~30 candidates on the tiny scenes.
SetCoverPlanOptions TinyOptions() {
  SetCoverPlanOptions o;
  o.grid.s_step_m = 1.0;
  o.grid.pitch_step_rad = DegToRad(30);
  o.grid.yaw_step_rad = DegToRad(40);
  o.cells = {0.2, DegToRad(5), DegToRad(5), false};
  o.refine = false;
  o.ilp_time_limit_s = 20;
  o.bound_time_limit_s = 20;
  return o;
}

// The corner scene on a finer grid, with a short refinement.
SetCoverPlanOptions CornerRefineOptions() {
  SetCoverPlanOptions o = TinyOptions();
  o.grid.s_step_m = 0.3;
  o.grid.pitch_step_rad = DegToRad(10);
  o.grid.yaw_step_rad = DegToRad(10);
  o.refine = true;
  o.refine_options.max_evaluations = 100;
  o.refine_options.final.max_passes = 2;
  return o;
}

struct Reference {
  std::vector<Bitset> sets;
  std::vector<int> need;  // min(k, #candidates covering the point)
  int optimum = 99;
  size_t uncoverable = 0;
};

Reference ReferenceFor(const geometry::Scene& scene,
                       const coverage::CoverageEngine& engine,
                       const SetCoverPlanOptions& o, int k) {
  Reference r;
  r.sets = engine.VisibleMany(CandidatePoses(scene, MakeCandidates(scene, o.grid)));
  r.need.assign(engine.roi().size(), 0);
  for (size_t e = 0; e < r.need.size(); ++e) {
    int c = 0;
    for (const Bitset& s : r.sets) c += s.Test(e);
    r.need[e] = std::min(k, c);
    if (c < k) ++r.uncoverable;
  }
  r.optimum = Exhaustive(r.sets, r.need, 4);
  return r;
}

TEST(SetCoverPlanner, MatchesExhaustiveSearchOnTinyScenes) {
  int checked = 0;
  for (uint64_t seed = 40; seed < 52; ++seed) {
    const geometry::Scene scene = testing::RandomTinyScene(seed);
    const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
    const SetCoverPlanOptions o = TinyOptions();
    const Reference ref = ReferenceFor(scene, engine, o, 1);
    if (ref.optimum > 4) continue;
    ASSERT_LE(MakeCandidates(scene, o.grid).size(), 60u);
    StopToken stop;
    const PlanSummary s = PlanSetCover(scene, engine, o, stop);
    EXPECT_EQ(s.cameras, ref.optimum) << "seed " << seed;
    EXPECT_EQ(s.lower_bound, ref.optimum) << "seed " << seed;
    EXPECT_TRUE(s.optimal_for_grid);
    EXPECT_LE(s.continuous_lower_bound, ref.optimum);
    EXPECT_EQ(s.uncoverable, ref.uncoverable);
    EXPECT_EQ(s.uncovered, 0u);
    EXPECT_EQ(static_cast<int>(s.layout.cameras.size()), s.cameras);
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

TEST(SetCoverPlanner, LayoutPassesTheCheckWithZeroUncovered) {
  const geometry::Scene scene = testing::CornerScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  // Refinement on: it must keep full coverage.
  const SetCoverPlanOptions o = CornerRefineOptions();
  StopToken stop;
  const PlanSummary s = PlanSetCover(scene, engine, o, stop);
  ASSERT_EQ(s.status, PlanSummary::Status::kComplete) << s.notes.size();
  EXPECT_EQ(s.uncovered, 0u);
  EXPECT_EQ(s.uncoverable, 0u);
  EXPECT_GE(s.cameras, 2);
  EXPECT_LE(s.lower_bound, s.cameras);
  EXPECT_LE(s.continuous_lower_bound, s.lower_bound);
  // What `vantage check` computes, through the file format.
  const Layout reread = FromJson(ToJson(s.layout), "plan.json", &scene);
  const Evaluation ev = EvaluateLayout(scene, reread);
  EXPECT_TRUE(ev.all_k_covered());
  EXPECT_EQ(ev.report.uncovered, 0u);
  EXPECT_EQ(ev.report.sum_n, s.sum_n);
  EXPECT_GT(s.min_margin_m, 0.0);
}

// The seed lab with a 60 s budget for the continuous bound, which starts next
// to the selection and, left alone, keeps refining for over 10 s there: a
// plan that returns within a few seconds has stopped it.
struct SeedLabLongBound {
  geometry::Scene scene = geometry::LoadScene(std::string(VANTAGE_SOURCE_DIR) +
                                              "/examples/seed-lab/scene.yaml");
  coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  SetCoverPlanOptions options = [] {
    SetCoverPlanOptions o;
    o.bound_time_limit_s = 60;
    o.threads = 2;
    return o;
  }();
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A stop during the refinement reaches the bound threads too (the plan
// returns, stopped, with its complete layout), and the progress sink is only
// ever called from the planner's thread (its contract).
TEST(SetCoverPlanner, StopDuringTheRefinementKeepsACompleteLayout) {
  const SeedLabLongBound lab;
  StopToken stop;
  const std::thread::id planner_thread = std::this_thread::get_id();
  int calls = 0, other_thread_calls = 0;
  bool saw_refine = false;
  const auto start = std::chrono::steady_clock::now();
  const PlanSummary s =
      PlanSetCover(lab.scene, lab.engine, lab.options, stop, [&](const Progress& p) {
        ++calls;
        if (std::this_thread::get_id() != planner_thread) ++other_thread_calls;
        if (p.phase == "refine" && !saw_refine) {
          saw_refine = true;
          stop.RequestStop();
        }
      });
  EXPECT_LT(SecondsSince(start), 8.0);
  ASSERT_TRUE(saw_refine);
  EXPECT_GT(calls, 0);
  EXPECT_EQ(other_thread_calls, 0);
  EXPECT_EQ(s.status, PlanSummary::Status::kStopped);
  EXPECT_EQ(s.uncovered, 0u);
  EXPECT_LE(s.lower_bound, s.cameras);
  const Evaluation ev = EvaluateLayout(lab.scene, s.layout);
  EXPECT_TRUE(ev.all_k_covered());
}

// An exception out of the plan (here: the checkpoint sink's, on the first
// cover) abandons the bound threads instead of waiting out their budgets.
TEST(SetCoverPlanner, AnExceptionAbandonsTheBoundThreads) {
  const SeedLabLongBound lab;
  StopToken stop;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(PlanSetCover(lab.scene, lab.engine, lab.options, stop, {},
                            [](const Layout&) { throw std::runtime_error("disk full"); }),
               std::runtime_error);
  EXPECT_LT(SecondsSince(start), 8.0);
}

// One thread (the bounds after the selection and the refinement, in turn) or
// several (the bounds on threads of their own): the same layout and bounds.
TEST(SetCoverPlanner, SameResultWithOneThreadOrSeveral) {
  const geometry::Scene scene = testing::CornerScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  SetCoverPlanOptions o = CornerRefineOptions();
  StopToken stop;
  o.threads = 1;
  const PlanSummary one = PlanSetCover(scene, engine, o, stop);
  o.threads = 3;
  const PlanSummary three = PlanSetCover(scene, engine, o, stop);
  ASSERT_EQ(one.status, PlanSummary::Status::kComplete);
  ASSERT_EQ(three.status, PlanSummary::Status::kComplete);
  EXPECT_EQ(ToJson(one.layout), ToJson(three.layout));
  EXPECT_EQ(one.lower_bound, three.lower_bound);
  EXPECT_EQ(one.continuous_lower_bound, three.continuous_lower_bound);
  EXPECT_GT(one.continuous_lower_bound, 0);
  EXPECT_EQ(one.sum_n, three.sum_n);
}

TEST(SetCoverPlanner, KCoverageIsARequirement) {
  const geometry::Scene scene = testing::CornerScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  SetCoverPlanOptions o = TinyOptions();
  o.k = 2;
  const Reference ref = ReferenceFor(scene, engine, o, 2);
  StopToken stop;
  const PlanSummary s = PlanSetCover(scene, engine, o, stop);
  EXPECT_EQ(s.uncoverable, ref.uncoverable);
  EXPECT_EQ(s.uncovered, 0u);
  if (ref.optimum <= 4) {
    EXPECT_EQ(s.cameras, ref.optimum);
  }
  EXPECT_LE(s.continuous_lower_bound, s.cameras);
  // Every point that can be seen twice is seen twice.
  const auto visible = engine.VisibleMany(s.layout.Poses());
  for (size_t e = 0; e < ref.need.size(); ++e) {
    int n = 0;
    for (const Bitset& v : visible) n += v.Test(e);
    EXPECT_GE(n, ref.need[e]) << "point " << e;
  }
}

TEST(SetCoverPlanner, SameSeedSameLayoutFile) {
  const geometry::Scene scene = testing::RandomTinyScene(44);
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  SetCoverPlanOptions o = TinyOptions();
  o.grid.s_step_m = 0.25;
  o.grid.pitch_step_rad = DegToRad(10);
  o.grid.yaw_step_rad = DegToRad(10);
  o.seed = 7;
  StopToken s1, s2;
  const PlanSummary a = PlanSetCover(scene, engine, o, s1);
  const PlanSummary b = PlanSetCover(scene, engine, o, s2);
  EXPECT_EQ(ToJson(a.layout), ToJson(b.layout));
  EXPECT_EQ(a.lower_bound, b.lower_bound);
  EXPECT_EQ(a.continuous_lower_bound, b.continuous_lower_bound);
  EXPECT_EQ(a.layout.metadata.seed, 7u);
  EXPECT_EQ(a.layout.metadata.method, "setcover");
}

TEST(SetCoverPlanner, UncoverablePointsAreReportedSeparately) {
  const geometry::Scene base = testing::CornerScene();
  geometry::Scene scene = base;
  // Extend the ROI far beyond the depth range: those points are uncoverable.
  geometry::RoiBox far;
  far.min = {6.9, 6.9, 0.6};  // on the 0.3 m grid from (0, 0, 0.6)
  far.max = {7.2, 6.9, 0.6};
  scene.roi.boxes.push_back(far);
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const coverage::CoverageEngine base_engine = coverage::MakeEngine(base);
  const SetCoverPlanOptions o = TinyOptions();
  const Reference ref = ReferenceFor(scene, engine, o, 1);
  const Reference base_ref = ReferenceFor(base, base_engine, o, 1);
  ASSERT_EQ(ref.uncoverable, base_ref.uncoverable + 2);
  StopToken stop;
  const PlanSummary s = PlanSetCover(scene, engine, o, stop);
  EXPECT_EQ(s.status, PlanSummary::Status::kIncomplete);
  EXPECT_EQ(s.uncoverable, ref.uncoverable);
  EXPECT_EQ(s.uncovered, 0u);  // every coverable point is covered
  // The same selection problem as without the far points.
  const PlanSummary b = PlanSetCover(base, base_engine, o, stop);
  EXPECT_EQ(s.cameras, b.cameras);
  EXPECT_EQ(s.lower_bound, b.lower_bound);
}

TEST(SetCoverPlanner, FaceModeCoversEveryCoverablePair) {
  const geometry::Scene scene = testing::CornerScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  SetCoverPlanOptions o = TinyOptions();
  o.face = true;
  o.face_direction_step_rad = DegToRad(30);
  for (double goal_m : {0.0, 1.5})
    for (auto test :
         {coverage::FaceFovTest::kFov3d, coverage::FaceFovTest::kHorizontal}) {
      SCOPED_TRACE(goal_m);
      o.face_test = test;
      o.face_goal_distance_m = goal_m;
      StopToken stop;
      const PlanSummary s = PlanSetCover(scene, engine, o, stop);
      const coverage::FaceElements faces = coverage::MakeFaceElements(
          engine.roi(), DegToRad(30), scene.requirements.face.height_m);
      EXPECT_EQ(s.elements,
                goal_m > 0.0
                    ? coverage::TrackableFaceElements(faces, engine.roi(), goal_m).Count()
                    : faces.size());
      // Brute force: pairs seen by some candidate vs by the layout.
      CandidateGridOptions g = o.grid;
      g.single_pitch = test == coverage::FaceFovTest::kHorizontal;
      const auto poses = CandidatePoses(scene, MakeCandidates(scene, g));
      Bitset coverable(faces.size()), covered(faces.size());
      for (const auto& p : poses)
        coverable |= coverage::FaceVisible(
            faces, p, engine.fov(), scene.requirements.face.max_angle_rad, nullptr, test);
      for (const auto& p : s.layout.Poses())
        covered |= coverage::FaceVisible(
            faces, p, engine.fov(), scene.requirements.face.max_angle_rad, nullptr, test);
      // Only the directions the quadrotor can serve are required (all when 0).
      const Bitset required =
          coverage::TrackableFaceElements(faces, engine.roi(), goal_m);
      if (goal_m > 0.0) {
        EXPECT_GT(required.Count(), 0u);
        EXPECT_LT(required.Count(), faces.size());
      }
      coverable &= required;
      EXPECT_EQ(coverable.CountAndNot(covered), 0u);
      EXPECT_EQ(s.uncoverable, required.Count() - coverable.Count());
      EXPECT_EQ(s.uncovered, 0u);
      EXPECT_LE(s.continuous_lower_bound, s.cameras);
      EXPECT_GT(s.cameras, 0);
    }
}

TEST(SetCoverPlanner, StopBeforeCandidatesGivesNoLayout) {
  const geometry::Scene scene = testing::CornerScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  StopToken stop;
  stop.RequestStop();
  const PlanSummary s = PlanSetCover(scene, engine, TinyOptions(), stop);
  EXPECT_EQ(s.status, PlanSummary::Status::kStopped);
  EXPECT_TRUE(s.layout.cameras.empty());
}

TEST(SetCoverPlanner, ValidatesOptions) {
  SetCoverPlanOptions o;
  EXPECT_TRUE(o.validate().empty());
  o.grid.yaw_step_rad = -1;
  EXPECT_FALSE(o.validate().empty());
  o = SetCoverPlanOptions{};
  o.k = -1;
  EXPECT_FALSE(o.validate().empty());
  EXPECT_STREQ(ToString(PlanSummary::Status::kComplete), "complete");
  EXPECT_STREQ(ToString(PlanSummary::Status::kStopped), "stopped");
  EXPECT_STREQ(ToString(PlanSummary::Status::kIncomplete), "incomplete");
}

// The tiny scenes with a ceiling surface and tighter rail bounds: the planner's
// optimum is the exhaustive one over the same candidates (rails and surface),
// every camera is inside its own mount's bounds, and the continuous bound (rail
// states only) is skipped.
TEST(SetCoverPlanner, WithASurfaceMatchesExhaustiveSearch) {
  int checked = 0, used_surface = 0;
  for (uint64_t seed = 40; seed < 48; ++seed) {
    const geometry::Scene scene =
        testing::WithCeilingAndRailBounds(testing::RandomTinyScene(seed));
    const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
    const SetCoverPlanOptions o = TinyOptions();
    ASSERT_LE(MakeCandidates(scene, o.grid).size(), 60u);
    const Reference ref = ReferenceFor(scene, engine, o, 1);
    if (ref.optimum > 4) continue;
    StopToken stop;
    const PlanSummary s = PlanSetCover(scene, engine, o, stop);
    EXPECT_EQ(s.cameras, ref.optimum) << "seed " << seed;
    EXPECT_TRUE(s.optimal_for_grid);
    EXPECT_EQ(s.uncoverable, ref.uncoverable);
    EXPECT_EQ(s.continuous_lower_bound, 0);
    EXPECT_TRUE(OutOfBounds(s.layout, scene).empty());
    for (const PlacedCamera& c : s.layout.cameras) {
      EXPECT_NE(c.rail.has_value(), c.surface.has_value());
      used_surface += c.surface.has_value();
    }
    // The file keeps the surface placements and passes the scene checks.
    const Layout reread = FromJson(ToJson(s.layout), "plan.json", &scene);
    EXPECT_EQ(EvaluateLayout(scene, reread).report.k_covered + ref.uncoverable,
              engine.roi().size());
    ++checked;
  }
  EXPECT_GE(checked, 4);
  EXPECT_GT(used_surface, 0);
}

// Per-rail bounds with refinement on: the refined cameras stay inside their
// rail's bounds, not only the global ones.
TEST(SetCoverPlanner, RefinementKeepsPerRailBounds) {
  geometry::Scene scene = testing::CornerScene();
  const geometry::StateBounds rail = testing::WithAngles(scene.bounds, 28, 34, -15, 15);
  scene.rail_bounds = {rail};
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  SetCoverPlanOptions o = CornerRefineOptions();
  o.grid.pitch_step_rad = DegToRad(3);
  o.grid.yaw_step_rad = DegToRad(5);
  o.refine_options.max_evaluations = 150;
  StopToken stop;
  const PlanSummary s = PlanSetCover(scene, engine, o, stop);
  ASSERT_GT(s.cameras, 0);
  EXPECT_TRUE(OutOfBounds(s.layout, scene).empty());
  for (const PlacedCamera& c : s.layout.cameras) {
    ASSERT_TRUE(c.rail);
    testing::ExpectWithinBounds(c.rail->state.pitch, c.rail->state.yaw_offset, rail,
                                c.id);
  }
}

}  // namespace
}  // namespace vantage::planning
