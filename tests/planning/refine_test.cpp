#include "vantage/planning/refine.hpp"

#include <gtest/gtest.h>

#include "pso_test_scenes.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/report.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/planning/objectives.hpp"
#include "vantage/report/evaluate.hpp"

namespace vantage::planning {
namespace {

using namespace vantage::layout;  // the layout data every module exchanges
using namespace vantage::report;  // EvaluateLayout: the reference coverage check

using geometry::DegToRad;

// Cameras along the rail looking straight in: full coverage, poor sum n (with
// the pillar two more cameras see behind it).
Layout HandLayout(const geometry::Scene& scene) {
  std::vector<RailCameraState> states;
  const std::vector<double> s_values =
      scene.room.empty() ? std::vector<double>{0.2, 1.0, 1.8, 2.6}
                         : std::vector<double>{0.2, 0.7, 1.2, 1.7, 2.2, 2.6};
  for (double s : s_values) states.push_back({"front", {s, DegToRad(25), 0.0}});
  return LayoutFromRailStates(scene, states);
}

size_t CheckUncovered(const geometry::Scene& scene, const Layout& layout) {
  const Layout reread = FromJson(ToJson(layout), "refined.json", &scene);
  const Evaluation e = EvaluateLayout(scene, reread);
  return e.report.points - e.report.k_covered;
}

RefineOptions Fast() {
  RefineOptions o;
  o.max_evaluations = 150;
  o.final.swarm_size = 10;
  o.final.generations = 10;
  return o;
}

TEST(RefineOptions, Validate) {
  EXPECT_EQ(RefineOptions{}.validate(), "");
  RefineOptions o;
  o.algorithm = "lbfgs";
  EXPECT_NE(o.validate().find("algorithm"), std::string::npos);
  o = {};
  o.sigmoid_width_m = 0.0;
  EXPECT_NE(o.validate().find("sigmoid_width_m"), std::string::npos);
  o = {};
  o.initial_step = 2.0;
  EXPECT_NE(o.validate().find("initial_step"), std::string::npos);
}

class RefineTest : public ::testing::TestWithParam<std::tuple<bool, std::string>> {
 protected:
  geometry::Scene scene_ =
      std::get<0>(GetParam()) ? testing::TinyOccludedScene() : testing::TinyScene();
  coverage::CoverageEngine engine_ = coverage::MakeEngine(scene_);
};

TEST_P(RefineTest, KeepsCoverageAndDoesNotDecreaseSumN) {
  const Layout input = HandLayout(scene_);
  const auto input_sets = engine_.VisibleMany(input.Poses());
  ASSERT_EQ(UncoveredCount(input_sets, engine_.roi().size(), 1), 0u);
  RefineOptions o = Fast();
  o.algorithm = std::get<1>(GetParam());
  for (bool final_step : {false, true}) {
    o.final_step = final_step;
    const PlanSummary r = RefineLayout(scene_, engine_, input, o, StopToken{});
    EXPECT_EQ(r.status, PlanSummary::Status::kComplete);
    EXPECT_EQ(r.uncovered, 0u);
    EXPECT_EQ(CheckUncovered(scene_, r.layout), 0u);
    EXPECT_GE(r.sum_n, SumN(input_sets));
    // NLopt alone already finds better sum n from this poor start.
    EXPECT_GT(r.sum_n, SumN(input_sets)) << "final_step " << final_step;
    const auto sets = engine_.VisibleMany(r.layout.Poses());
    EXPECT_EQ(r.sum_n, SumN(sets));
    // NLopt keeps the cameras in their boxes around the input states (the final
    // step's passes may move them further).
    for (size_t i = 0; i < input.cameras.size() && !final_step; ++i) {
      const auto& a = input.cameras[i].rail->state;
      const auto& b = r.layout.cameras[i].rail->state;
      EXPECT_EQ(r.layout.cameras[i].id, input.cameras[i].id);
      EXPECT_LE(std::abs(a.s - b.s), scene_.bounds.readjust_s_m + 1e-9);
      EXPECT_LE(std::abs(a.yaw_offset - b.yaw_offset), scene_.bounds.readjust_yaw + 1e-9);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Algorithms, RefineTest,
                         ::testing::Combine(::testing::Bool(),
                                            ::testing::Values("sbplx", "bobyqa")));

TEST(Refine, MarginModeRaisesTheMinimumMarginAndKeepsCoverage) {
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const Layout input = HandLayout(scene);
  const auto input_sets = engine.VisibleMany(input.Poses());
  const double input_margin =
      MinMargin(engine.roi(), engine.fov(), input.Poses(), input_sets).min_margin_m;
  RefineOptions o = Fast();
  o.objective = RefineOptions::Objective::kMinMargin;
  o.max_evaluations = 300;
  const PlanSummary r = RefineLayout(scene, engine, input, o, StopToken{});
  EXPECT_EQ(r.status, PlanSummary::Status::kComplete);
  EXPECT_EQ(CheckUncovered(scene, r.layout), 0u);
  const auto sets = engine.VisibleMany(r.layout.Poses());
  const double margin =
      MinMargin(engine.roi(), engine.fov(), r.layout.Poses(), sets).min_margin_m;
  EXPECT_DOUBLE_EQ(r.min_margin_m, margin);
  EXPECT_GT(margin, input_margin);
}

// Above max_joint_cameras the NLopt phase is skipped (its state is O(dim^2)):
// the layout stays feasible, and without the final step it is unchanged.
TEST(Refine, SkipsTheJointPhaseAboveItsCameraCap) {
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const Layout input = HandLayout(scene);
  RefineOptions o = Fast();
  o.final_step = false;
  o.max_joint_cameras = static_cast<int>(input.cameras.size()) - 1;
  const PlanSummary r = RefineLayout(scene, engine, input, o, StopToken{});
  EXPECT_EQ(r.status, PlanSummary::Status::kComplete);
  bool noted = false;
  for (const std::string& n : r.notes) noted |= n.find("joint NLopt phase skipped") == 0;
  EXPECT_TRUE(noted);
  ASSERT_EQ(r.layout.cameras.size(), input.cameras.size());
  for (size_t i = 0; i < input.cameras.size(); ++i) {
    EXPECT_EQ(r.layout.cameras[i].rail->state.s, input.cameras[i].rail->state.s);
    EXPECT_EQ(r.layout.cameras[i].rail->state.yaw_offset,
              input.cameras[i].rail->state.yaw_offset);
  }
  o.max_joint_cameras = -1;
  EXPECT_NE(o.validate(), "");
}

TEST(Refine, IsDeterministic) {
  const geometry::Scene scene = testing::TinyOccludedScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const Layout input = HandLayout(scene);
  RefineOptions o = Fast();
  const PlanSummary a = RefineLayout(scene, engine, input, o, StopToken{});
  o.threads = 1;
  const PlanSummary b = RefineLayout(scene, engine, input, o, StopToken{});
  EXPECT_EQ(ToJson(a.layout), ToJson(b.layout));
  EXPECT_EQ(a.sum_n, b.sum_n);
}

TEST(Refine, LeavesAnIncompleteInputUnchanged) {
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  Layout input = HandLayout(scene);
  input.cameras.resize(1);
  const PlanSummary r = RefineLayout(scene, engine, input, Fast(), StopToken{});
  EXPECT_EQ(r.status, PlanSummary::Status::kIncomplete);
  EXPECT_EQ(ToJson(r.layout), ToJson(input));
  EXPECT_GT(r.uncovered, 0u);
}

TEST(Refine, StopKeepsAValidLayout) {
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const Layout input = HandLayout(scene);
  StopToken stop;
  stop.RequestStop();
  const PlanSummary r = RefineLayout(scene, engine, input, Fast(), stop);
  EXPECT_EQ(r.status, PlanSummary::Status::kStopped);
  EXPECT_EQ(r.uncovered, 0u);
  EXPECT_EQ(ToJson(r.layout), ToJson(input));
}

// Surface cameras move too: the hand layout with two of its rail cameras
// replaced by ceiling cameras looking straight down keeps full coverage, sum n
// does not fall, and every surface camera stays on its polygon, inside its
// bounds and within its readjust box (the layout file passes the scene checks).
TEST(Refine, MovesSurfaceCamerasInsideTheirSurfaceAndBounds) {
  geometry::Scene scene = testing::TinyScene();
  scene.surfaces.push_back(geometry::Surface::Ceiling(
      "ceiling", {{0.0, 0.0}, {2.4, 0.0}, {2.4, 1.0}, {0.0, 1.0}}, 2.9, 0.0, 0.5));
  geometry::StateBounds ceiling = scene.bounds;
  ceiling.pitch_min = DegToRad(70);
  ceiling.pitch_max = DegToRad(90);
  ceiling.yaw_offset_min = DegToRad(-90);
  ceiling.yaw_offset_max = DegToRad(90);
  scene.surface_bounds = {ceiling};
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  Layout input = HandLayout(scene);
  input.cameras.push_back(
      MakeSurfaceCamera("top1", scene.surfaces[0], {0.5, 0.5, DegToRad(90), 0.0}));
  input.cameras.push_back(
      MakeSurfaceCamera("top2", scene.surfaces[0], {1.9, 0.5, DegToRad(90), 0.0}));
  const auto input_sets = engine.VisibleMany(input.Poses());
  ASSERT_EQ(UncoveredCount(input_sets, engine.roi().size(), 1), 0u);
  const PlanSummary r = RefineLayout(scene, engine, input, Fast(), StopToken{});
  EXPECT_EQ(r.status, PlanSummary::Status::kComplete);
  EXPECT_EQ(CheckUncovered(scene, r.layout), 0u);
  EXPECT_GE(r.sum_n, SumN(input_sets));
  EXPECT_TRUE(OutOfBounds(r.layout, scene).empty());
  int moved = 0;
  for (size_t i = input.cameras.size() - 2; i < input.cameras.size(); ++i) {
    const PlacedCamera& c = r.layout.cameras[i];
    ASSERT_TRUE(c.surface);
    const geometry::SurfaceState& s = c.surface->state;
    const geometry::SurfaceState& s0 = input.cameras[i].surface->state;
    EXPECT_TRUE(scene.surfaces[0].Contains(s.u, s.v));
    EXPECT_LE(std::abs(s.u - s0.u), scene.bounds.readjust_s_m + 1e-12);
    EXPECT_LE(std::abs(s.v - s0.v), scene.bounds.readjust_s_m + 1e-12);
    moved += s.u != s0.u || s.v != s0.v || s.pitch != s0.pitch ||
             s.yaw_offset != s0.yaw_offset;
  }
  // The hand-placed straight-down cameras are not optimal for sum n.
  EXPECT_GT(moved, 0);
}

}  // namespace
}  // namespace vantage::planning
