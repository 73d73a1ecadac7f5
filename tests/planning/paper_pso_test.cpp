#include "vantage/planning/paper_pso.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bounds_check.hpp"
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

PaperOptions SmallOptions(uint64_t seed) {
  PaperOptions o;
  o.swarm_size = 16;
  o.generations = 30;
  o.readjust_generations = 30;
  o.final.swarm_size = 12;
  o.final.generations = 15;
  o.seed = seed;
  return o;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("vantage_paper_pso_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::vector<nlohmann::json> ReadLog(const std::string& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

// What `vantage check` does: the layout file read back against the scene, then
// the coverage evaluation.
size_t CheckUncovered(const geometry::Scene& scene, const Layout& layout) {
  const Layout reread = FromJson(ToJson(layout), "planned.json", &scene);
  const Evaluation e = EvaluateLayout(scene, reread);
  return e.report.points - e.report.k_covered;
}

TEST(PaperOptions, ValidateNamesTheProblem) {
  EXPECT_EQ(PaperOptions{}.validate(), "");
  PaperOptions o;
  o.swarm_size = 1;
  EXPECT_NE(o.validate().find("swarm_size"), std::string::npos);
  o = {};
  o.generations = 0;
  EXPECT_NE(o.validate().find("generations"), std::string::npos);
  o = {};
  o.max_cameras = 0;
  EXPECT_NE(o.validate().find("max_cameras"), std::string::npos);
  o = {};
  o.pso.omega = 1.5;
  EXPECT_NE(o.validate().find("omega"), std::string::npos);
  o = {};
  o.pso.variant = 7;
  EXPECT_NE(o.validate().find("variant"), std::string::npos);
  o = {};
  o.final.swarm_size = 0;
  EXPECT_NE(o.validate().find("final"), std::string::npos);
  o.final_step = false;  // the final step's settings only matter when it runs
  EXPECT_EQ(o.validate(), "");
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  o = {};
  o.threads = -1;
  EXPECT_THROW(PlanPaper(scene, engine, o, StopToken{}), std::invalid_argument);
}

class PaperPsoTest : public ::testing::TestWithParam<bool> {
 protected:
  geometry::Scene scene_ =
      GetParam() ? testing::TinyOccludedScene() : testing::TinyScene();
  coverage::CoverageEngine engine_ = coverage::MakeEngine(scene_);
};

TEST_P(PaperPsoTest, ReachesFullCoverageThatPassesTheCheck) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const PlanSummary r = PlanPaper(scene_, engine_, SmallOptions(seed), StopToken{});
    ASSERT_EQ(r.status, PlanSummary::Status::kComplete) << "seed " << seed;
    EXPECT_EQ(r.uncovered, 0u);
    EXPECT_EQ(r.elements, engine_.roi().size());
    EXPECT_GE(r.cameras, 2);  // one Kinect cannot cover the tiny ROI
    EXPECT_EQ(r.cameras, static_cast<int>(r.layout.cameras.size()));
    EXPECT_EQ(CheckUncovered(scene_, r.layout), 0u);
    // Summary numbers equal a from-scratch evaluation.
    const auto sets = engine_.VisibleMany(r.layout.Poses());
    EXPECT_EQ(r.sum_n, coverage::Summarize(sets, engine_.roi().size()).sum_n);
    EXPECT_GT(r.min_margin_m, 0.0);
    EXPECT_DOUBLE_EQ(
        r.min_margin_m,
        MinMargin(engine_.roi(), engine_.fov(), r.layout.Poses(), sets).min_margin_m);
    // Every camera is on the rail, inside the scene's limits.
    for (const auto& cam : r.layout.cameras) {
      ASSERT_TRUE(cam.rail.has_value());
      EXPECT_EQ(cam.rail->rail_id, "front");
      EXPECT_GE(cam.rail->state.s, 0.0);
      EXPECT_LE(cam.rail->state.s, scene_.rails[0].length());
      EXPECT_GE(cam.rail->state.pitch, scene_.bounds.pitch_min);
      EXPECT_LE(cam.rail->state.pitch, scene_.bounds.pitch_max);
      EXPECT_GE(cam.rail->state.yaw_offset, scene_.bounds.yaw_offset_min);
      EXPECT_LE(cam.rail->state.yaw_offset, scene_.bounds.yaw_offset_max);
    }
    EXPECT_EQ(r.layout.metadata.method, "paper");
    EXPECT_EQ(r.layout.metadata.seed, seed);
  }
}

TEST_P(PaperPsoTest, SameSeedGivesBitwiseTheSameLayoutWhateverTheThreads) {
  PaperOptions o = SmallOptions(42);
  const PlanSummary a = PlanPaper(scene_, engine_, o, StopToken{});
  o.threads = 1;
  const PlanSummary b = PlanPaper(scene_, engine_, o, StopToken{});
  ASSERT_EQ(a.layout.cameras.size(), b.layout.cameras.size());
  for (size_t i = 0; i < a.layout.cameras.size(); ++i) {
    const auto& sa = a.layout.cameras[i].rail->state;
    const auto& sb = b.layout.cameras[i].rail->state;
    EXPECT_EQ(sa.s, sb.s);
    EXPECT_EQ(sa.pitch, sb.pitch);
    EXPECT_EQ(sa.yaw_offset, sb.yaw_offset);
  }
  // The whole file too, apart from the measured run time.
  Layout la = a.layout, lb = b.layout;
  la.metadata.stats.erase("runtime_s");
  lb.metadata.stats.erase("runtime_s");
  EXPECT_EQ(ToJson(la), ToJson(lb));
  EXPECT_EQ(a.sum_n, b.sum_n);
  // A different seed explores differently (states differ somewhere).
  o.seed = 43;
  const PlanSummary c = PlanPaper(scene_, engine_, o, StopToken{});
  bool differs = c.layout.cameras.size() != a.layout.cameras.size();
  for (size_t i = 0; !differs && i < a.layout.cameras.size(); ++i)
    differs = a.layout.cameras[i].rail->state.s != c.layout.cameras[i].rail->state.s;
  EXPECT_TRUE(differs);
}

TEST_P(PaperPsoTest, LogShowsMonotoneStepsAndTheFinalStepNeverLoses) {
  PaperOptions o = SmallOptions(7);
  o.log_path = TempPath("log.jsonl");
  const PlanSummary r = PlanPaper(scene_, engine_, o, StopToken{});
  ASSERT_EQ(r.status, PlanSummary::Status::kComplete);
  const auto lines = ReadLog(o.log_path);
  std::filesystem::remove(o.log_path);
  ASSERT_FALSE(lines.empty());
  size_t last_uncovered = engine_.roi().size();
  uint64_t last_sum_n = 0;
  int adds = 0, readjusts = 0, finals = 0;
  for (const auto& l : lines) {
    for (const char* key :
         {"phase", "cameras", "uncovered", "evaluations", "seconds", "seed"})
      ASSERT_TRUE(l.contains(key)) << key;
    const std::string phase = l["phase"];
    const size_t uncovered = l["uncovered"];
    if (phase == "add") {
      ++adds;
      EXPECT_EQ(l["cameras"].get<int>(), adds);
      EXPECT_LT(uncovered, last_uncovered);  // every add covers something new
      last_uncovered = uncovered;
    } else if (phase == "readjust") {
      ++readjusts;
      EXPECT_LE(uncovered, last_uncovered);  // readjust never increases uncovered
      last_uncovered = uncovered;
    } else {
      ASSERT_EQ(phase, "final");
      ++finals;
      EXPECT_EQ(uncovered, 0u);
      EXPECT_GE(l["sum_n"].get<uint64_t>(), last_sum_n);  // never decreases sum n
      last_sum_n = l["sum_n"];
    }
    EXPECT_GT(l["evaluations"].get<uint64_t>(), 0u);
  }
  EXPECT_EQ(adds, r.cameras);
  EXPECT_EQ(readjusts, r.cameras - 1);  // no readjust once the add covered all
  EXPECT_GE(finals, r.cameras);         // at least one pass over every camera
  EXPECT_EQ(last_sum_n, r.sum_n);
}

TEST_P(PaperPsoTest, FinalStepRaisesSumNOverTheLoopResultAndKeepsCoverage) {
  PaperOptions o = SmallOptions(9);
  o.final_step = false;
  const PlanSummary loop = PlanPaper(scene_, engine_, o, StopToken{});
  ASSERT_EQ(loop.status, PlanSummary::Status::kComplete);
  o.final_step = true;
  const PlanSummary full = PlanPaper(scene_, engine_, o, StopToken{});
  ASSERT_EQ(full.status, PlanSummary::Status::kComplete);
  // The add/readjust calls get the same seeds, so the loop is the same.
  ASSERT_EQ(full.cameras, loop.cameras);
  EXPECT_GE(full.sum_n, loop.sum_n);
  EXPECT_EQ(CheckUncovered(scene_, full.layout), 0u);

  // The final step alone on the loop's layout gives the same result.
  FinalStepOptions f = o.final;
  f.seed = 5;
  const PlanSummary alone = PaperFinalStep(scene_, engine_, loop.layout, f, StopToken{});
  EXPECT_EQ(alone.status, PlanSummary::Status::kComplete);
  EXPECT_GE(alone.sum_n, loop.sum_n);
  EXPECT_EQ(alone.uncovered, 0u);
  EXPECT_EQ(CheckUncovered(scene_, alone.layout), 0u);
}

INSTANTIATE_TEST_SUITE_P(FovOnlyAndOccluded, PaperPsoTest, ::testing::Bool());

TEST(PaperPso, FinalStepImprovesAPoorHandLayoutAndKeepsFreeCamerasFixed) {
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  // Four cameras along the rail looking straight in: covers everything.
  std::vector<RailCameraState> states;
  for (double s : {0.2, 1.0, 1.8, 2.6})
    states.push_back({"front", {s, DegToRad(25), 0.0}});
  Layout layout = LayoutFromRailStates(scene, states);
  // Plus a free-standing camera (no rail) that must not move.
  PlacedCamera free_cam;
  free_cam.id = "tripod";
  free_cam.position = {1.2, -2.5, 1.5};
  free_cam.orientation = {DegToRad(90), DegToRad(10), 0.0};
  layout.cameras.push_back(free_cam);
  const auto input_sets = engine.VisibleMany(layout.Poses());
  ASSERT_EQ(UncoveredCount(input_sets, engine.roi().size(), 1), 0u);
  const uint64_t input_sum = SumN(input_sets);

  FinalStepOptions f;
  f.swarm_size = 12;
  f.generations = 20;
  const PlanSummary r = PaperFinalStep(scene, engine, layout, f, StopToken{});
  EXPECT_EQ(r.status, PlanSummary::Status::kComplete);
  EXPECT_EQ(r.uncovered, 0u);
  EXPECT_GT(r.sum_n, input_sum);  // four straight cameras are far from the best
  ASSERT_EQ(r.layout.cameras.size(), layout.cameras.size());
  EXPECT_EQ(r.layout.cameras.back().position, free_cam.position);
  EXPECT_FALSE(r.layout.cameras.back().rail.has_value());
  // Moved cameras stay inside the limits (each pass moves them inside a box
  // around their current state, so over passes they may travel further).
  for (size_t i = 0; i < states.size(); ++i) {
    const auto& st = r.layout.cameras[i].rail->state;
    EXPECT_GE(st.s, 0.0);
    EXPECT_LE(st.s, scene.rails[0].length());
    EXPECT_GE(st.pitch, scene.bounds.pitch_min);
    EXPECT_LE(st.pitch, scene.bounds.pitch_max);
  }

  // An input that does not cover everything comes back unchanged.
  Layout partial = LayoutFromRailStates(scene, {states[0]});
  const PlanSummary p = PaperFinalStep(scene, engine, partial, f, StopToken{});
  EXPECT_EQ(p.status, PlanSummary::Status::kIncomplete);
  EXPECT_EQ(p.layout.cameras[0].rail->state.s, states[0].state.s);
}

TEST(PaperPso, StopsCleanlyWithTheLastCompleteLayout) {
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  StopToken stopped;
  stopped.RequestStop();
  const PlanSummary r = PlanPaper(scene, engine, SmallOptions(1), stopped);
  EXPECT_EQ(r.status, PlanSummary::Status::kStopped);
  EXPECT_EQ(r.cameras, 0);  // the first add was dropped
  EXPECT_EQ(r.uncovered, engine.roi().size());

  // A deadline mid-run: whatever was kept is consistent with its summary.
  PaperOptions big = SmallOptions(1);
  big.generations = 100000;
  const StopToken deadline(std::chrono::steady_clock::now() +
                           std::chrono::milliseconds(200));
  const PlanSummary d = PlanPaper(scene, engine, big, deadline);
  EXPECT_EQ(d.status, PlanSummary::Status::kStopped);
  const auto sets = engine.VisibleMany(d.layout.Poses());
  EXPECT_EQ(d.uncovered, UncoveredCount(sets, engine.roi().size(), 1));
}

TEST(PaperPso, GivesUpAtMaxCamerasOrOnUncoverablePoints) {
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  PaperOptions o = SmallOptions(3);
  o.max_cameras = 1;
  const PlanSummary r = PlanPaper(scene, engine, o, StopToken{});
  EXPECT_EQ(r.status, PlanSummary::Status::kIncomplete);
  EXPECT_EQ(r.cameras, 1);
  EXPECT_GT(r.uncovered, 0u);

  // A second ROI box 10 m away from the rail: beyond the 4.37 m depth.
  geometry::Scene far = scene;
  geometry::RoiBox box;
  box.min = {1.0, 9.0, 1.0};
  box.max = {1.0, 9.0, 1.0};
  far.roi.boxes.push_back(box);
  const coverage::CoverageEngine far_engine = coverage::MakeEngine(far);
  const PlanSummary u = PlanPaper(far, far_engine, SmallOptions(3), StopToken{});
  EXPECT_EQ(u.status, PlanSummary::Status::kIncomplete);
  EXPECT_EQ(u.uncovered, 1u);
  EXPECT_LE(u.cameras, 4);
}

TEST(PaperPso, KTwoCoverage) {
  geometry::Scene scene = testing::TinyScene();
  scene.requirements.k = 2;
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const PlanSummary r = PlanPaper(scene, engine, SmallOptions(4), StopToken{});
  ASSERT_EQ(r.status, PlanSummary::Status::kComplete);
  const auto sets = engine.VisibleMany(r.layout.Poses());
  const auto report = coverage::Summarize(sets, engine.roi().size(), 2);
  EXPECT_EQ(report.k_covered, report.points);
  EXPECT_GE(report.min_n, 2);
}

// Two rails with different bounds (the west one much tighter than the global
// ones): every camera of the paper's search sits inside its own rail's bounds,
// and the result still covers.
TEST(PaperPso, HonoursPerRailBounds) {
  geometry::Scene scene = testing::TwoRailScene();
  const geometry::StateBounds west = testing::WithAngles(scene.bounds, 24, 26, -10, 0);
  scene.rail_bounds = {scene.bounds, west};
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const PlanSummary r = PlanPaper(scene, engine, SmallOptions(5), StopToken{});
  ASSERT_GT(r.layout.cameras.size(), 0u);
  EXPECT_TRUE(OutOfBounds(r.layout, scene).empty());
  int on_west = 0;  // informative: the search may or may not use the west rail
  for (const PlacedCamera& c : r.layout.cameras) {
    ASSERT_TRUE(c.rail);
    on_west += c.rail->rail_id == "west";
    testing::ExpectWithinBounds(c.rail->state.pitch, c.rail->state.yaw_offset,
                                c.rail->rail_id == "west" ? west : scene.bounds, c.id);
  }
  if (r.status == PlanSummary::Status::kComplete) {
    EXPECT_EQ(CheckUncovered(scene, r.layout), 0u);
  }
  // The state space projects any state of the hull onto the owning rail's bounds.
  const RailStateSpace space(scene);
  const StateBox full = space.FullBox();
  EXPECT_DOUBLE_EQ(full.lo[1], scene.bounds.pitch_min);
  const CameraState far_off{space.RailStart(1) + 0.5, full.hi[1], full.lo[2]};
  const RailCameraState projected = space.ToRailState(far_off);
  EXPECT_EQ(projected.rail_id, "west");
  EXPECT_DOUBLE_EQ(projected.state.pitch, west.pitch_max);
  EXPECT_DOUBLE_EQ(projected.state.yaw_offset, west.yaw_offset_min);
  (void)on_west;
}

// Surfaces are outside the paper's state space: refused, saying what to use.
TEST(PaperPso, RefusesScenesWithSurfaces) {
  geometry::Scene scene = testing::TinyScene();
  scene.surfaces.push_back(
      geometry::Surface::Ceiling("ceiling", {{0, 0}, {2, 0}, {2, 1}}, 2.5, 0.0, 0.5));
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  try {
    PlanPaper(scene, engine, SmallOptions(1), StopToken{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("surfaces: not supported by --method paper, "
                                         "use setcover"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vantage::planning
