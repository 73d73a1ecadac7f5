// `vantage export`: every format through the binary, the JSON round trip, the
// output rules (atomic file, stdout for text formats) and bad input (exit 2).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "installer_scene.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/report/export.hpp"
#include "vantage/report/html_export.hpp"

namespace vantage::cli::testing {
namespace {

using geometry::DegToRad;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class Export : public ::testing::Test {
 protected:
  Export() : dir_("vantage_cli_export") {
    scene_path_ = dir_ / "scene.yaml";
    WriteFile(scene_path_, InstallerSceneText());
    scene_ = geometry::LoadScene(scene_path_);
    layout_ = layout::LayoutFromRailStates(
        scene_, {{"wall", {3.0, DegToRad(38.5), DegToRad(-11.0)}},
                 {"wall", {1.0, DegToRad(30.0), DegToRad(5.0)}}});
    layout_path_ = dir_ / "layout.json";
    layout::SaveLayout(layout_, layout_path_);
  }

  TempDir dir_;
  std::string scene_path_, layout_path_;
  geometry::Scene scene_;
  layout::Layout layout_;
};

TEST_F(Export, CsvToStdoutIsTheLibraryTable) {
  const CliResult r =
      RunVantage({"export", scene_path_, layout_path_, "--format", "csv"}, dir_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, report::ExportCsv(scene_, layout::LoadLayout(layout_path_, &scene_)));
  EXPECT_THAT(r.out, StartsWith("id,rail_id,s_m,"));
}

TEST_F(Export, JsonFileRoundTripsThePoses) {
  const std::string out = dir_ / "copy.json";
  const CliResult r = RunVantage({"export", scene_path_, layout_path_, "-o", out}, dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const layout::Layout back = layout::LoadLayout(out, &scene_);
  ASSERT_EQ(back.cameras.size(), layout_.cameras.size());
  for (size_t i = 0; i < back.cameras.size(); ++i)
    EXPECT_LT((back.cameras[i].world_T_camera().matrix() -
               layout_.cameras[i].world_T_camera().matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
}

TEST_F(Export, SvgAndPdfFilesByExtension) {
  const std::string svg = dir_ / "plan.svg", pdf = dir_ / "pack.pdf";
  CliResult r = RunVantage({"export", scene_path_, layout_path_, "-o", svg}, dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(ReadFile(svg), HasSubstr("<svg"));
  r = RunVantage({"export", scene_path_, layout_path_, "-o", pdf, "--paper", "a3",
                  "--heights", "0.8,1.4"},
                 dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(ReadFile(pdf), StartsWith("%PDF-"));
  EXPECT_THAT(r.err, HasSubstr("3 pages"));
}

TEST_F(Export, HtmlViewByExtensionOrFormat) {
  if (!report::HtmlViewAvailable()) GTEST_SKIP() << "built without libjs-three";
  const std::string html = dir_ / "view.html";
  CliResult r = RunVantage({"export", scene_path_, layout_path_, "-o", html}, dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(ReadFile(html), StartsWith("<!DOCTYPE html>"));
  EXPECT_THAT(ReadFile(html), HasSubstr("id=\"vantage-data\""));
  EXPECT_THAT(r.err, HasSubstr("(html, 2 cameras)"));
  const nlohmann::json data =
      nlohmann::json::parse(report::ExtractHtmlViewJson(ReadFile(html)));
  EXPECT_EQ(data.at("cameras").size(), 2u);
  EXPECT_EQ(data.at("roi").at("n").size(), data.at("roi").at("count").get<size_t>());
  EXPECT_EQ(data.at("layout"), layout_path_);
  // --no-coverage-map: the points without counts.
  r = RunVantage({"export", scene_path_, layout_path_, "-o", html, "--no-coverage-map"},
                 dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(report::ExtractHtmlViewJson(ReadFile(html)))
                  .at("roi")
                  .at("n")
                  .is_null());
  r = RunVantage({"export", scene_path_, layout_path_, "--format", "html"}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("the html export needs an output file"));
}

// A drawing's cost grows with the square of its cameras: a PDF beyond its limit
// is refused at once with the limit and the way out, exit 2, nothing written.
TEST_F(Export, TooManyCamerasForADrawingAreRefused) {
  std::vector<layout::RailCameraState> states;
  for (int i = 0; i <= static_cast<int>(report::kMaxPdfCameras); ++i)
    states.push_back({"wall", {0.5 + 0.01 * i, DegToRad(30.0), 0.0}});
  const std::string many = dir_ / "many.json", pdf = dir_ / "many.pdf";
  layout::SaveLayout(layout::LayoutFromRailStates(scene_, states), many);
  const CliResult r = RunVantage({"export", scene_path_, many, "-o", pdf}, dir_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, StartsWith(many + ": cameras: the pdf export draws at most 100 "
                                       "cameras (got 101)"));
  EXPECT_FALSE(std::filesystem::exists(pdf));
  EXPECT_EQ(
      RunVantage({"export", scene_path_, many, "-o", dir_ / "many.csv"}, dir_).exit_code,
      0);
}

TEST_F(Export, BadInputExitsTwoAndWritesNothing) {
  const std::string png = dir_ / "plan.png";
  CliResult r = RunVantage({"export", scene_path_, layout_path_, "-o", png}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown export format (got \"png\""));
  EXPECT_FALSE(std::filesystem::exists(png));
  r = RunVantage({"export", scene_path_, layout_path_, "--format", "pdf"}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("needs an output file"));
  r = RunVantage({"export", scene_path_, layout_path_}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  r = RunVantage({"export", scene_path_, layout_path_, "-o", dir_ / "p.svg", "--heights",
                  "0.5,1,1.5,2"},
                 dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("at most 3 footprint heights"));
  // A layout that does not fit the scene: the loader's file:line message.
  const std::string bad = dir_ / "bad.json";
  WriteFile(bad, Replace(ReadFile(layout_path_), "\"wall\"", "\"nowhere\""));
  r = RunVantage({"export", scene_path_, bad, "-f", "csv"}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(bad + ":"));
  EXPECT_THAT(r.err, HasSubstr("no such rail"));
}

}  // namespace
}  // namespace vantage::cli::testing
