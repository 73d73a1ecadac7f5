#include "vantage/report/evaluate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/ray_caster.hpp"
#include "vantage/coverage/volume.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::report {
namespace {

using namespace vantage::layout;  // the layout data every module exchanges

using geometry::DegToRad;
using ::testing::HasSubstr;

// A 2 x 2 m area (heights 0.8-1.4 m) with a pillar in the middle; four cameras.
// Nothing is aligned with the 0.1 m grid: a ray through a grid point that grazes
// a pillar edge exactly is a tie Embree and the naive reference may break
// differently (the symmetric version of this scene has such rays).
geometry::Scene PillarScene() {
  geometry::Scene scene;
  scene.name = "pillar";
  scene.source_path = "pillar.yaml";
  scene.roi.step_m = 0.1;
  geometry::RoiBox box;
  box.min = {0.0, 0.0, 0.8};
  box.max = {2.0, 2.0, 1.4};
  scene.roi.boxes.push_back(box);
  geometry::Box pillar;
  pillar.name = "pillar";
  pillar.center = {1.013, 0.977, 1.25};
  pillar.half_extents = {0.147, 0.161, 1.25};
  scene.room.boxes.push_back(pillar);
  scene.requirements.occlusion = true;
  return scene;
}

Layout FourCorners() {
  Layout layout;
  const double z = 2.4;
  const std::pair<Eigen::Vector2d, double> corners[] = {{{-0.83, -0.77}, 44.0},
                                                        {{2.81, -0.79}, 136.0},
                                                        {{2.77, 2.82}, -133.0},
                                                        {{-0.79, 2.84}, -46.0}};
  int i = 0;
  for (const auto& [xy, yaw] : corners) {
    PlacedCamera c;
    c.id = std::string("c").append(std::to_string(++i));
    c.position = {xy.x(), xy.y(), z};
    c.orientation = {DegToRad(yaw), DegToRad(25.0), 0.0};
    layout.cameras.push_back(c);
  }
  return layout;
}

// The reference: the engine with the naive ray caster, summarised directly.
coverage::CoverageReport Reference(const geometry::Scene& scene, const Layout& layout,
                                   bool occlusion, int k) {
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  std::shared_ptr<const coverage::RayCaster> occluder;
  if (occlusion)
    occluder = std::make_shared<coverage::NaiveRayCaster>(scene.room.Triangulate());
  coverage::CoverageOptions options;
  options.threads = 1;
  const coverage::CoverageEngine engine(roi, scene.camera.ReducedFov(), occluder,
                                        options);
  std::vector<coverage::Bitset> visible;
  for (const auto& c : layout.cameras)
    visible.push_back(engine.Visible(c.world_T_camera()));
  return coverage::Summarize(visible, roi.size(), k);
}

void ExpectSameReport(const coverage::CoverageReport& a,
                      const coverage::CoverageReport& b) {
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.uncovered, b.uncovered);
  EXPECT_EQ(a.sum_n, b.sum_n);
  EXPECT_EQ(a.min_n, b.min_n);
  EXPECT_DOUBLE_EQ(a.mean_n, b.mean_n);
  EXPECT_EQ(a.k, b.k);
  EXPECT_EQ(a.k_covered, b.k_covered);
  EXPECT_EQ(a.per_camera_visible, b.per_camera_visible);
  EXPECT_EQ(a.n, b.n);
}

TEST(Evaluate, MatchesTheEngineWithAndWithoutOcclusion) {
  const geometry::Scene scene = PillarScene();
  const Layout layout = FourCorners();
  const Evaluation with = EvaluateLayout(scene, layout);
  EXPECT_TRUE(with.occlusion_used);
  EXPECT_EQ(with.occluder_triangles, 12u);
  ExpectSameReport(with.report, Reference(scene, layout, true, 1));

  EvaluateOptions off;
  off.occlusion = false;
  const Evaluation without = EvaluateLayout(scene, layout, off);
  EXPECT_FALSE(without.occlusion_used);
  ExpectSameReport(without.report, Reference(scene, layout, false, 1));
  // The pillar hides something from somebody.
  EXPECT_LT(with.report.sum_n, without.report.sum_n);

  // The scene can switch occlusion off too.
  geometry::Scene no_rays = scene;
  no_rays.requirements.occlusion = false;
  EXPECT_FALSE(EvaluateLayout(no_rays, layout).occlusion_used);
}

// --volume figures: cells as the library counts them, and the finer-grid audit
// recomputed here point by point: every point of the 2x finer grid inside a
// certified cell is covered (the certificate seen through the sample rule),
// and the shifted grid is the finer grid's cell corners.
TEST(Evaluate, VolumeCountsAndTheFinerGridAudit) {
  const geometry::Scene scene = PillarScene();
  const Layout layout = FourCorners();
  EvaluateOptions options;
  options.volume = true;
  const Evaluation e = EvaluateLayout(scene, layout, options);
  ASSERT_TRUE(e.volume);
  const coverage::CoverageEngine samples = coverage::MakeEngine(scene);
  const coverage::CoverageEngine cells = coverage::MakeVolumeEngine(scene);
  const std::vector<coverage::Bitset> cell_sets = cells.VisibleMany(layout.Poses());
  const coverage::VolumeCounts ref = coverage::CountVolume(
      samples.VisibleMany(layout.Poses()), cell_sets, samples.roi().size(), 1);
  EXPECT_EQ(e.volume->cells.covered, ref.covered);
  EXPECT_EQ(e.volume->cells.uncertain, ref.uncertain);
  EXPECT_EQ(e.volume->cells.uncovered, ref.uncovered);
  EXPECT_GT(ref.covered, 0u);
  EXPECT_GT(ref.uncertain, 0u);
  size_t flagged = 0;
  for (uint8_t u : e.volume->uncertain) flagged += u;
  EXPECT_EQ(flagged, ref.uncertain);
  EXPECT_EQ(e.complete(), ref.covered == ref.cells);

  geometry::Scene fine = scene;
  fine.roi.step_m = 0.05;
  const coverage::CoverageEngine fine_engine = coverage::MakeEngine(fine);
  const coverage::RoiSamples& f = fine_engine.roi();
  ASSERT_EQ(e.volume->fine_points, f.size());
  const coverage::Bitset fine_covered =
      coverage::AtLeastK(fine_engine.VisibleMany(layout.Poses()), f.size(), 1);
  EXPECT_EQ(e.volume->fine_uncovered, f.size() - fine_covered.Count());
  coverage::Bitset certified = coverage::AtLeastK(cell_sets, cells.roi().size(), 1);
  const coverage::RoiSamples& c = cells.roi();
  size_t inside_certified = 0, shifted = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector3d p = f.point(i);
    const Eigen::Vector3d g = (p - c.origin) / c.step_m;
    const bool corner = (((g.array() - g.array().floor()) - 0.5).abs() < 1e-4).all();
    shifted += corner;
    for (size_t j : certified.Indices())
      if (((c.point(j) - p).cwiseAbs().array() <= 0.5 * c.step_m + 1e-6).all()) {
        ++inside_certified;
        EXPECT_TRUE(fine_covered.Test(i)) << p.transpose();
        break;
      }
  }
  EXPECT_EQ(e.volume->shifted_points, shifted);
  EXPECT_GT(inside_certified, 1000u);
  // Volume figures in the text and JSON reports.
  const ReportSource source{"pillar.yaml", "layout.json"};
  EXPECT_THAT(FormatReportText(e, layout, source), HasSubstr("volume      "));
  const auto doc = nlohmann::json::parse(FormatReportJson(e, layout, source));
  EXPECT_EQ(doc["volume"]["uncertain"], ref.uncertain);
}

TEST(Evaluate, KComesFromTheSceneUnlessGiven) {
  geometry::Scene scene = PillarScene();
  scene.requirements.k = 2;
  const Layout layout = FourCorners();
  EXPECT_EQ(EvaluateLayout(scene, layout).report.k, 2);
  EvaluateOptions k3;
  k3.k = 3;
  const Evaluation e = EvaluateLayout(scene, layout, k3);
  ExpectSameReport(e.report, Reference(scene, layout, true, 3));
  EXPECT_EQ(e.all_k_covered(), e.report.k_covered == e.report.points);
  EvaluateOptions bad;
  bad.k = -1;
  EXPECT_FALSE(bad.validate().empty());
  EXPECT_THROW(EvaluateLayout(scene, layout, bad), std::invalid_argument);
}

TEST(Evaluate, JsonCarriesTheReport) {
  const geometry::Scene scene = PillarScene();
  Layout layout = FourCorners();
  layout.cameras[1].rail = RailPlacement{"r", {}};
  const Evaluation e = EvaluateLayout(scene, layout);
  const auto doc =
      nlohmann::json::parse(FormatReportJson(e, layout, {"s.yaml", "l.json"}));
  const coverage::CoverageReport& r = e.report;
  EXPECT_EQ(doc["scene"], "s.yaml");
  EXPECT_EQ(doc["layout"], "l.json");
  EXPECT_EQ(doc["occlusion"], true);
  EXPECT_EQ(doc["points"], r.points);
  EXPECT_EQ(doc["uncovered"], r.uncovered);
  EXPECT_EQ(doc["sum_n"], r.sum_n);
  EXPECT_EQ(doc["min_n"], r.min_n);
  EXPECT_DOUBLE_EQ(doc["mean_n"].get<double>(), r.mean_n);
  EXPECT_EQ(doc["k"], 1);
  EXPECT_EQ(doc["k_covered"], r.k_covered);
  EXPECT_EQ(doc["all_k_covered"], r.k_covered == r.points);
  // Histogram: counts of each n, summing to the points and to sum_n.
  size_t points = 0, sum = 0;
  const auto& hist = doc["n_histogram"];
  for (size_t v = 0; v < hist.size(); ++v) {
    points += hist[v].get<size_t>();
    sum += v * hist[v].get<size_t>();
  }
  EXPECT_EQ(points, r.points);
  EXPECT_EQ(sum, r.sum_n);
  EXPECT_EQ(hist[0], r.uncovered);
  ASSERT_EQ(doc["cameras"].size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(doc["cameras"][i]["id"], layout.cameras[i].id);
    EXPECT_EQ(doc["cameras"][i]["visible"], r.per_camera_visible[i]);
    EXPECT_DOUBLE_EQ(doc["cameras"][i]["share"].get<double>(),
                     static_cast<double>(r.per_camera_visible[i]) / r.points);
  }
  EXPECT_TRUE(doc["cameras"][0]["rail"].is_null());
  EXPECT_EQ(doc["cameras"][1]["rail"], "r");
}

TEST(Evaluate, TextNamesTheNumbersAndTheVerdict) {
  const geometry::Scene scene = PillarScene();
  const Layout layout = FourCorners();
  const Evaluation e = EvaluateLayout(scene, layout);
  const std::string text = FormatReportText(e, layout, {"s.yaml", "l.json"});
  const coverage::CoverageReport& r = e.report;
  EXPECT_THAT(text, HasSubstr("points      " + std::to_string(r.points) + "\n"));
  EXPECT_THAT(text, HasSubstr("sum n       " + std::to_string(r.sum_n) + "\n"));
  EXPECT_THAT(text, HasSubstr("uncovered   " + std::to_string(r.uncovered) + " ("));
  EXPECT_THAT(text, HasSubstr("occlusion   on (12 triangles)"));
  EXPECT_THAT(text, HasSubstr("l.json (4 cameras)"));
  for (size_t i = 0; i < 4; ++i)
    EXPECT_THAT(text, HasSubstr(layout.cameras[i].id +
                                std::string(8 - layout.cameras[i].id.size(), ' ') +
                                "-     " + std::to_string(r.per_camera_visible[i])));
  if (e.all_k_covered())
    EXPECT_THAT(text, HasSubstr("covered: every point"));
  else
    EXPECT_THAT(text,
                HasSubstr("NOT covered: " + std::to_string(r.points - r.k_covered)));

  // An empty layout: nothing covered, said so.
  const Evaluation none = EvaluateLayout(scene, Layout{});
  EXPECT_EQ(none.report.uncovered, none.report.points);
  EXPECT_THAT(FormatReportText(none, Layout{}, {"s", "l"}),
              HasSubstr("NOT covered: " + std::to_string(none.report.points) +
                        " points seen by no camera"));
}

}  // namespace
}  // namespace vantage::report
