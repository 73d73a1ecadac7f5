// The HTML view in a real browser: `vantage export -o view.html` opened by
// headless Chromium (software WebGL, SwiftShader). The page must load with no
// script error or console.error (it counts them in data-errors), draw every
// camera (data-ready = cameras drawn, data-camera-pixels = pixels of the body
// colour in its first frame), and the screenshot must show camera bodies.
// Registered only when CMake finds chromium; skips when it is gone at run time.

#include <cairo.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "cli_runner.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/report/html_export.hpp"

namespace vantage::cli::testing {
namespace {

using geometry::DegToRad;
using ::testing::HasSubstr;
using ::testing::Not;

// The body colour of report/assets/viewer.js (CAMERA_BODY).
constexpr int kBodyRgb[3] = {0xe6, 0x00, 0x7e};

// Runs chromium headless on `page` with `mode` (--dump-dom or --screenshot=...);
// stdout and stderr into files of `dir`. Returns the exit status.
int RunChromium(const TempDir& dir, const std::string& page, const std::string& mode) {
  std::string command = "timeout 180 ";
  command.append(ShellQuote(VANTAGE_CHROMIUM))
      .append(" --headless --disable-gpu --no-sandbox --use-angle=swiftshader")
      .append(" --enable-unsafe-swiftshader --hide-scrollbars --window-size=1200,800")
      .append(" --enable-logging=stderr --v=0 --user-data-dir=")
      .append(ShellQuote(dir / "profile"))
      .append(" ")
      .append(mode)
      .append(" ")
      .append(ShellQuote("file://" + page))
      .append(" >")
      .append(ShellQuote(dir / "chromium.out"))
      .append(" 2>")
      .append(ShellQuote(dir / "chromium.err"));
  return std::system(command.c_str());
}

int Attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex(name + "=\"([0-9]+)\""))) return -1;
  return std::stoi(m[1]);
}

class HtmlBrowser : public ::testing::Test {
 protected:
  HtmlBrowser() : dir_("vantage_html_browser") {}
  void SetUp() override {
    if (!std::filesystem::exists(VANTAGE_CHROMIUM)) GTEST_SKIP() << "no chromium";
    if (!report::HtmlViewAvailable()) GTEST_SKIP() << "built without libjs-three";
    const std::string scene_path = dir_ / "scene.yaml";
    WriteFile(scene_path, PillarSceneText());
    const geometry::Scene scene = geometry::LoadScene(scene_path);
    const std::string layout_path = dir_ / "layout.json";
    layout::SaveLayout(
        layout::LayoutFromRailStates(scene, {{"lab", {1.5, DegToRad(25.0), 0.0}},
                                             {"lab", {4.5, DegToRad(20.0), 0.0}},
                                             {"lab", {8.0, DegToRad(25.0), 0.0}}}),
        layout_path);
    page_ = dir_ / "view.html";
    const CliResult r =
        RunVantage({"export", scene_path, layout_path, "-o", page_}, dir_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }

  TempDir dir_;
  std::string page_;
};

// Opened as view.html#cam=cam2: the camera panel shows cam2 as a click would.
TEST_F(HtmlBrowser, LoadsWithoutErrorsAndDrawsEveryCamera) {
  ASSERT_EQ(RunChromium(dir_, page_ + "#cam=cam2", "--dump-dom"), 0)
      << ReadFile(dir_ / "chromium.err");
  const std::string dom = ReadFile(dir_ / "chromium.out");
  const std::string log = ReadFile(dir_ / "chromium.err");
  EXPECT_EQ(Attribute(dom, "data-errors"), 0) << log;
  EXPECT_EQ(Attribute(dom, "data-ready"), 3) << log;
  EXPECT_GT(Attribute(dom, "data-camera-pixels"), 50) << log;
  // Console lines of the page itself (not the browser's own D-Bus chatter).
  EXPECT_THAT(log, Not(HasSubstr("Uncaught")));
  EXPECT_THAT(log, Not(HasSubstr("THREE.WebGLRenderer: Error")));
  // The panels were built from the data.
  EXPECT_THAT(dom, HasSubstr("cli-pillar: camera layout"));
  EXPECT_THAT(dom, HasSubstr(">cam3</button>"));
  const nlohmann::json data =
      nlohmann::json::parse(report::ExtractHtmlViewJson(ReadFile(page_)));
  const size_t covered = data.at("cameras")[1].at("covered_points").get<size_t>();
  EXPECT_GT(covered, 0u);
  EXPECT_THAT(dom, HasSubstr("<td>id</td><td>cam2</td>"));
  EXPECT_THAT(dom,
              HasSubstr("<td>covers</td><td>" + std::to_string(covered) + " points"));
  EXPECT_THAT(dom, HasSubstr("<td>rail</td><td>lab, s = 4.500 m</td>"));
}

// A click on a camera body (pointer events at its drawn position) selects it.
TEST_F(HtmlBrowser, ClickOnACameraShowsIt) {
  std::string html = ReadFile(page_);
  html.insert(html.rfind("</body>"),
              "<script>(function(){var p=vantageScreenPosition('cam3');"
              "var c=document.querySelector('canvas');"
              "['pointerdown','pointerup'].forEach(function(t){c.dispatchEvent("
              "new PointerEvent(t,{clientX:p[0],clientY:p[1],bubbles:true}));});"
              "})();</script>\n");
  const std::string clicked = dir_ / "clicked.html";
  WriteFile(clicked, html);
  ASSERT_EQ(RunChromium(dir_, clicked, "--dump-dom"), 0);
  const std::string dom = ReadFile(dir_ / "chromium.out");
  EXPECT_EQ(Attribute(dom, "data-errors"), 0) << ReadFile(dir_ / "chromium.err");
  EXPECT_THAT(dom, HasSubstr("<td>id</td><td>cam3</td>"));
  EXPECT_THAT(dom, HasSubstr("<button type=\"button\" class=\"on\">cam3</button>"));
}

// The error count works: a page with a failing script reports it.
TEST_F(HtmlBrowser, ScriptErrorsAreCounted) {
  std::string html = ReadFile(page_);
  html.insert(html.rfind("</body>"), "<script>undefined_function();</script>\n");
  const std::string broken = dir_ / "broken.html";
  WriteFile(broken, html);
  ASSERT_EQ(RunChromium(dir_, broken, "--dump-dom"), 0);
  const std::string dom = ReadFile(dir_ / "chromium.out");
  EXPECT_EQ(Attribute(dom, "data-errors"), 1);
  EXPECT_EQ(Attribute(dom, "data-ready"), 3);  // the view itself still ran
}

TEST_F(HtmlBrowser, ScreenshotShowsTheCameras) {
  const std::string png = dir_ / "shot.png";
  ASSERT_EQ(RunChromium(dir_, page_, "--screenshot=" + png), 0)
      << ReadFile(dir_ / "chromium.err");
  cairo_surface_t* image = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  const int w = cairo_image_surface_get_width(image);
  const int h = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* px = cairo_image_surface_get_data(image);
  int body = 0, other = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Cairo ARGB32, native endian: B, G, R, A in memory on little-endian.
      const unsigned char* p = px + y * stride + 4 * x;
      const bool match = std::abs(p[2] - kBodyRgb[0]) <= 8 &&
                         std::abs(p[1] - kBodyRgb[1]) <= 8 &&
                         std::abs(p[0] - kBodyRgb[2]) <= 8;
      (match ? body : other) += 1;
    }
  cairo_surface_destroy(image);
  EXPECT_EQ(w, 1200);
  EXPECT_EQ(h, 800);
  EXPECT_GT(body, 50);     // the camera bodies are drawn
  EXPECT_GT(other, body);  // and not only them
}

}  // namespace
}  // namespace vantage::cli::testing
