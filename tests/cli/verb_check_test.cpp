// `vantage check SCENE LAYOUT`: exit codes, the report's numbers against a direct
// library computation, the heat map file and the error messages.

#include <cairo.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/report.hpp"
#include "vantage/coverage/volume.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/layout_io.hpp"

namespace vantage::cli::testing {
namespace {

using geometry::DegToRad;
using ::testing::HasSubstr;

class Check : public ::testing::Test {
 protected:
  Check() : dir_("vantage_cli_check") {
    scene_path_ = dir_ / "pillar.yaml";
    WriteFile(scene_path_, PillarSceneText());
    scene_ = geometry::LoadScene(scene_path_);
    // The rail's edges: south s in [0, 3], east [3, 6.5], north [6.5, 9.5], west.
    // Four cameras mid-edge looking inwards, 30 deg down: everything covered.
    full_ = layout::LayoutFromRailStates(scene_, {{"lab", {1.5, DegToRad(30.0), 0.0}},
                                                  {"lab", {8.0, DegToRad(30.0), 0.0}},
                                                  {"lab", {4.75, DegToRad(30.0), 0.0}},
                                                  {"lab", {11.25, DegToRad(30.0), 0.0}}});
    // Two of them, 20 deg down: a good part uncovered.
    partial_ = layout::LayoutFromRailStates(
        scene_,
        {{"lab", {1.5, DegToRad(20.0), 0.0}}, {"lab", {8.0, DegToRad(20.0), 0.0}}});
    full_path_ = dir_ / "full.json";
    partial_path_ = dir_ / "partial.json";
    layout::SaveLayout(full_, full_path_);
    layout::SaveLayout(partial_, partial_path_);
  }

  // The report straight from the coverage library.
  coverage::CoverageReport Reference(const layout::Layout& layout, bool occlusion,
                                     int k) const {
    coverage::CoverageOptions options;
    options.occlusion = occlusion;
    const coverage::CoverageEngine engine = coverage::MakeEngine(scene_, options);
    return coverage::Summarize(engine.VisibleMany(layout.Poses()), engine.roi().size(),
                               k);
  }

  static void ExpectJsonMatches(const CliResult& r, const coverage::CoverageReport& ref,
                                const layout::Layout& layout, bool occlusion) {
    ASSERT_TRUE(nlohmann::json::accept(r.out)) << r.out << r.err;
    const auto doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc["occlusion"], occlusion);
    EXPECT_EQ(doc["points"], ref.points);
    EXPECT_EQ(doc["uncovered"], ref.uncovered);
    EXPECT_EQ(doc["sum_n"], ref.sum_n);
    EXPECT_EQ(doc["min_n"], ref.min_n);
    EXPECT_DOUBLE_EQ(doc["mean_n"].get<double>(), ref.mean_n);
    EXPECT_EQ(doc["k"], ref.k);
    EXPECT_EQ(doc["k_covered"], ref.k_covered);
    EXPECT_EQ(doc["all_k_covered"], ref.k_covered == ref.points);
    ASSERT_EQ(doc["cameras"].size(), layout.cameras.size());
    for (size_t i = 0; i < layout.cameras.size(); ++i) {
      EXPECT_EQ(doc["cameras"][i]["id"], layout.cameras[i].id);
      EXPECT_EQ(doc["cameras"][i]["visible"], ref.per_camera_visible[i]);
      EXPECT_DOUBLE_EQ(doc["cameras"][i]["share"].get<double>(), ref.per_camera_share[i]);
    }
    EXPECT_EQ(r.exit_code, ref.k_covered == ref.points ? 0 : 1);
  }

  TempDir dir_;
  std::string scene_path_, full_path_, partial_path_;
  geometry::Scene scene_;
  layout::Layout full_, partial_;
};

TEST_F(Check, CoveredExitsZeroAndSaysSo) {
  const coverage::CoverageReport ref = Reference(full_, true, 1);
  ASSERT_EQ(ref.uncovered, 0u) << "the fixture's full layout must cover everything";
  const CliResult r = RunVantage({"check", scene_path_, full_path_}, dir_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("uncovered   0 (0.00 %)"));
  EXPECT_THAT(r.out, HasSubstr("sum n       " + std::to_string(ref.sum_n) + "\n"));
  EXPECT_THAT(r.out, HasSubstr("occlusion   on (12 triangles)"));
  EXPECT_THAT(r.out, HasSubstr("covered: every point is seen by >= 1 camera"));
}

TEST_F(Check, UncoveredExitsOne) {
  const coverage::CoverageReport ref = Reference(partial_, true, 1);
  ASSERT_GT(ref.uncovered, 0u);
  const CliResult r = RunVantage({"check", scene_path_, partial_path_}, dir_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("NOT covered: " + std::to_string(ref.uncovered) +
                               " points seen by no camera"));
}

TEST_F(Check, JsonEqualsTheLibrary) {
  for (const auto* layout : {&full_, &partial_}) {
    const std::string& path = layout == &full_ ? full_path_ : partial_path_;
    SCOPED_TRACE(path);
    ExpectJsonMatches(RunVantage({"check", scene_path_, path, "--json"}, dir_),
                      Reference(*layout, true, 1), *layout, true);
    ExpectJsonMatches(
        RunVantage({"check", scene_path_, path, "--json", "--no-occlusion"}, dir_),
        Reference(*layout, false, 1), *layout, false);
    ExpectJsonMatches(
        RunVantage({"check", scene_path_, path, "--json", "--k", "2"}, dir_),
        Reference(*layout, true, 2), *layout, true);
  }
  // The pillar matters: without rays more points are seen.
  EXPECT_GT(Reference(partial_, false, 1).sum_n, Reference(partial_, true, 1).sum_n);
  // Everything covered once but not twice: --k 2 turns exit 0 into 1.
  ASSERT_LT(Reference(full_, true, 2).k_covered, Reference(full_, true, 2).points);
  EXPECT_EQ(RunVantage({"check", scene_path_, full_path_, "--k", "2"}, dir_).exit_code,
            1);
}

// Red pixels of a PNG (the uncovered colour; the legend has one 16 x 16 swatch).
int RedPixels(const std::string& path, int* width) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return -1;
  }
  *width = cairo_image_surface_get_width(s);
  int red = 0;
  for (int v = 0; v < cairo_image_surface_get_height(s); ++v)
    for (int u = 0; u < *width; ++u) {
      uint32_t px;
      std::memcpy(
          &px,
          cairo_image_surface_get_data(s) + v * cairo_image_surface_get_stride(s) + 4 * u,
          4);
      const int r = (px >> 16) & 255, g = (px >> 8) & 255, b = px & 255;
      red += r > 180 && g < 70 && b < 70;
    }
  cairo_surface_destroy(s);
  return red;
}

TEST_F(Check, MapIsWrittenAsPngOrSvg) {
  const std::string png_full = dir_ / "full.png", png_partial = dir_ / "partial.png";
  EXPECT_EQ(
      RunVantage({"check", scene_path_, full_path_, "--map", png_full}, dir_).exit_code,
      0);
  EXPECT_EQ(
      RunVantage({"check", scene_path_, partial_path_, "--json", "--map", png_partial},
                 dir_)
          .exit_code,
      1);
  int width = 0;
  const int red_full = RedPixels(png_full, &width);
  EXPECT_GT(width, 400);
  EXPECT_GE(red_full, 0) << "not a PNG";
  EXPECT_LE(red_full, 16 * 16 + 64);  // the legend swatch only
  EXPECT_GT(RedPixels(png_partial, &width), 2000);

  const std::string svg = dir_ / "map.SVG";
  EXPECT_EQ(RunVantage({"check", scene_path_, full_path_, "--map", svg}, dir_).exit_code,
            0);
  EXPECT_THAT(ReadFile(svg), HasSubstr("<svg"));
  // No temp files left beside the outputs.
  for (const auto& e : std::filesystem::directory_iterator(dir_.path()))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

// --volume: the cell figures equal the library's (sample engine and cell
// engine), the finer grids are reported, the exit code follows the cells, and
// the map crosses out the uncertain columns.
TEST_F(Check, VolumeEqualsTheLibraryAndDrawsUncertainCells) {
  const coverage::CoverageEngine samples = coverage::MakeEngine(scene_);
  const coverage::CoverageEngine cells = coverage::MakeVolumeEngine(scene_);
  size_t uncertain_seen = 0;
  for (const auto* layout : {&full_, &partial_}) {
    const std::string& path = layout == &full_ ? full_path_ : partial_path_;
    SCOPED_TRACE(path);
    const coverage::VolumeCounts ref = coverage::CountVolume(
        samples.VisibleMany(layout->Poses()), cells.VisibleMany(layout->Poses()),
        samples.roi().size(), 1);
    const CliResult r =
        RunVantage({"check", scene_path_, path, "--json", "--volume"}, dir_);
    ASSERT_TRUE(nlohmann::json::accept(r.out)) << r.out << r.err;
    const auto doc = nlohmann::json::parse(r.out)["volume"];
    EXPECT_EQ(doc["cells"], ref.cells);
    EXPECT_EQ(doc["certified"], ref.covered);
    EXPECT_EQ(doc["uncertain"], ref.uncertain);
    EXPECT_EQ(doc["uncovered"], ref.uncovered);
    EXPECT_EQ(doc["cells"], ref.covered + ref.uncertain + ref.uncovered);
    geometry::Scene fine = scene_;
    fine.roi.step_m = 0.5 * scene_.roi.step_m;
    EXPECT_EQ(doc["fine_points"], coverage::SampleRoi(fine).size());
    EXPECT_GT(doc["shifted_points"].get<size_t>(), 0u);
    EXPECT_EQ(r.exit_code, ref.covered == ref.cells ? 0 : 1);
    uncertain_seen += ref.uncertain;
  }
  ASSERT_GT(uncertain_seen, 0u) << "the fixture must show uncertain cells";
  // Sample-covered but not certified: plain check passes, --volume does not.
  const CliResult text = RunVantage({"check", scene_path_, full_path_, "--volume"}, dir_);
  EXPECT_THAT(text.out, HasSubstr("volume      "));
  EXPECT_THAT(text.out, HasSubstr("finer grid  "));
  // The map: purple crosses where cells are uncertain.
  const std::string png = dir_ / "volume.png", plain = dir_ / "plain.png";
  RunVantage({"check", scene_path_, full_path_, "--volume", "--map", png}, dir_);
  RunVantage({"check", scene_path_, full_path_, "--map", plain}, dir_);
  auto purple = [](const std::string& file) {
    cairo_surface_t* s = cairo_image_surface_create_from_png(file.c_str());
    int count = 0;
    if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
      const int w = cairo_image_surface_get_width(s),
                h = cairo_image_surface_get_height(s);
      const int stride = cairo_image_surface_get_stride(s);
      const unsigned char* d = cairo_image_surface_get_data(s);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const unsigned char* p = d + y * stride + 4 * x;  // B G R A
          count += p[2] > 110 && p[2] < 170 && p[1] < 40 && p[0] > 130 && p[0] < 190;
        }
    }
    cairo_surface_destroy(s);
    return count;
  };
  const CliResult full_volume =
      RunVantage({"check", scene_path_, full_path_, "--json", "--volume"}, dir_);
  if (nlohmann::json::parse(full_volume.out)["volume"]["uncertain"] > 0) {
    EXPECT_GT(purple(png), 200);
  }
  EXPECT_EQ(purple(plain), 0);
}

TEST_F(Check, VolumeRefusesCellsLargerThanTheFov) {
  const std::string big = dir_ / "big.yaml";
  WriteFile(big, Replace(PillarSceneText(), "step: 0.1", "step: 3"));
  const CliResult r = RunVantage({"check", big, full_path_, "--volume"}, dir_);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("roi.step: cells of 3"));
  EXPECT_EQ(r.out, "");
}

TEST_F(Check, MalformedLayoutIsReportedWithFileLineAndField) {
  const std::string text =
      Replace(ReadFile(full_path_), "\"yaw_deg\": 180.0", "\"yaw_deg\": \"west\"");
  ASSERT_EQ(text.find("REPLACE FAILED"), std::string::npos) << ReadFile(full_path_);
  const std::string bad = dir_ / "bad.json", map = dir_ / "bad.png";
  WriteFile(bad, text);
  const int line = 1 + static_cast<int>(std::count(
                           text.begin(), text.begin() + text.find("\"west\""), '\n'));
  const CliResult r = RunVantage({"check", scene_path_, bad, "--map", map}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            bad + ":" + std::to_string(line) +
                ": cameras[2].yaw_deg: expected a number (got \"west\", a string)\n");
  EXPECT_FALSE(std::filesystem::exists(map));

  WriteFile(bad, "{\n  \"version\": 1,\n  \"cameras\": [\n}\n");
  const CliResult syntax = RunVantage({"check", scene_path_, bad}, dir_);
  EXPECT_EQ(syntax.exit_code, 2);
  EXPECT_THAT(syntax.err, ::testing::StartsWith(bad + ":4: JSON: "));
}

TEST_F(Check, LayoutNotMatchingTheSceneExitsTwo) {
  layout::Layout moved = full_;
  moved.cameras[1].position.x() += 0.05;  // 5 cm off its rail state
  const std::string path = dir_ / "moved.json";
  layout::SaveLayout(moved, path);
  const CliResult r = RunVantage({"check", scene_path_, path}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err,
              HasSubstr(": cameras[1].position: does not match the rail state: 50 mm"));

  layout::Layout other_rail = full_;
  other_rail.cameras[0].rail->rail_id = "ceiling";
  layout::SaveLayout(other_rail, path);
  const CliResult r2 = RunVantage({"check", scene_path_, path}, dir_);
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_THAT(r2.err, HasSubstr("cameras[0].rail.id: no such rail in the scene"));
}

TEST_F(Check, BadArgumentsExitTwoBeforeAnyWork) {
  const std::string map = dir_ / "map.jpg";
  CliResult r = RunVantage({"check", scene_path_, full_path_, "--map", map}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, HasSubstr("--map: unsupported image type"));
  EXPECT_FALSE(std::filesystem::exists(map));
  r = RunVantage({"check", scene_path_, dir_ / "missing.json"}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing.json: cannot open"));
  r = RunVantage({"check", dir_ / "missing.yaml", full_path_}, dir_);
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace vantage::cli::testing
