#include "vantage/canvas/canvas.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace vantage::canvas {
namespace {

bool StartsWith(const std::string& s, const char* prefix) {
  return s.compare(0, std::strlen(prefix), prefix) == 0;
}

// The path cairo holds, as (type, x, y) of each point.
struct PathPoint {
  cairo_path_data_type_t type;
  double x, y;
};
std::vector<PathPoint> CurrentPath(cairo_t* cr) {
  cairo_path_t* path = cairo_copy_path(cr);
  std::vector<PathPoint> out;
  for (int i = 0; i < path->num_data; i += path->data[i].header.length) {
    const cairo_path_data_t& h = path->data[i];
    if (h.header.type == CAIRO_PATH_CLOSE_PATH)
      out.push_back({h.header.type, 0.0, 0.0});
    else
      out.push_back(
          {h.header.type, path->data[i + 1].point.x, path->data[i + 1].point.y});
  }
  cairo_path_destroy(path);
  return out;
}

TEST(Canvas, EachFormatGivesItsFile) {
  for (const auto& [format, magic] :
       {std::pair{Format::kSvg, "<?xml"}, std::pair{Format::kPdf, "%PDF-"},
        std::pair{Format::kPng, "\x89PNG"}}) {
    Canvas c(format, 40, 30);
    cairo_set_source_rgb(c.cr(), 1, 0, 0);
    cairo_paint(c.cr());
    const std::string bytes = c.Finish("test");
    EXPECT_TRUE(StartsWith(bytes, magic)) << bytes.substr(0, 16);
    EXPECT_EQ(c.cr(), nullptr);
    EXPECT_EQ(c.surface(), nullptr);
  }
}

// cairo numbers SVG surfaces per process ("surfaceN"): the rest is the same.
std::string WithoutSurfaceId(std::string svg) {
  const size_t at = svg.find("id=\"surface");
  if (at == std::string::npos) return svg;
  return svg.erase(at, svg.find('"', at + 4) + 1 - at);
}

TEST(Canvas, SameDrawingSameBytes) {
  auto draw = [](const char* text) {
    Canvas c(Format::kSvg, 100, 50);
    SelectFont(c.cr(), "DejaVu Sans", 10.0);
    ShowText(c.cr(), 50, 25, text, 0.5, 0.5);
    return WithoutSurfaceId(c.Finish("test"));
  };
  EXPECT_EQ(draw("abc"), draw("abc"));
  EXPECT_NE(draw("abc"), draw("abd"));
}

TEST(Canvas, PngHasTheRequestedSize) {
  Canvas c(Format::kPng, 17.9, 9.2);  // whole pixels: 17 x 9
  EXPECT_EQ(cairo_image_surface_get_width(c.surface()), 17);
  EXPECT_EQ(cairo_image_surface_get_height(c.surface()), 9);
}

TEST(Canvas, ErrorsAreReportedWithTheirContext) {
  Canvas c(Format::kSvg, 10, 10);
  cairo_scale(c.cr(), 0.0, 0.0);  // a singular matrix: the context is in error
  try {
    c.Finish("my drawing");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(StartsWith(e.what(), "my drawing: ")) << e.what();
  }
  EXPECT_THROW(c.Finish("again"), std::logic_error);
}

TEST(Canvas, UnfinishedCanvasIsReleased) {
  // Nothing to observe but the absence of leaks (ASan/valgrind) and crashes.
  Canvas c(Format::kPdf, 10, 10);
  cairo_pdf_surface_set_size(c.surface(), 20, 20);
  cairo_show_page(c.cr());
}

TEST(Canvas, SetColourUsesEveryComponent) {
  Canvas c(Format::kPng, 1, 1);
  SetColour(c.cr(), {0.25, 0.5, 0.75}, 0.5);
  double r = 0, g = 0, b = 0, a = 0;
  ASSERT_EQ(cairo_pattern_get_rgba(cairo_get_source(c.cr()), &r, &g, &b, &a),
            CAIRO_STATUS_SUCCESS);
  EXPECT_DOUBLE_EQ(r, 0.25);
  EXPECT_DOUBLE_EQ(g, 0.5);
  EXPECT_DOUBLE_EQ(b, 0.75);
  EXPECT_DOUBLE_EQ(a, 0.5);
}

TEST(Canvas, PolylineOpenAndClosed) {
  Canvas c(Format::kPng, 10, 10);
  Polyline(c.cr(), {}, true);
  EXPECT_TRUE(CurrentPath(c.cr()).empty());
  Polyline(c.cr(), {{1, 2}, {3, 4}, {5, 2}}, false);
  std::vector<PathPoint> p = CurrentPath(c.cr());
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].type, CAIRO_PATH_MOVE_TO);
  EXPECT_EQ(p[2].type, CAIRO_PATH_LINE_TO);
  EXPECT_DOUBLE_EQ(p[2].x, 5.0);
  cairo_new_path(c.cr());
  Polyline(c.cr(), {{1, 2}, {3, 4}}, true);
  p = CurrentPath(c.cr());
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(p[2].type, CAIRO_PATH_CLOSE_PATH);
}

TEST(Canvas, CircleStartsItsOwnSubPath) {
  Canvas c(Format::kPng, 20, 20);
  cairo_move_to(c.cr(), 0, 0);  // a current point the circle must not join
  Circle(c.cr(), 10, 10, 3);
  // The arc starts with a move to (13, 10) (replacing the lone move to the
  // origin), and no line joins it.
  const std::vector<PathPoint> p = CurrentPath(c.cr());
  ASSERT_GE(p.size(), 2u);
  EXPECT_EQ(p[0].type, CAIRO_PATH_MOVE_TO);
  EXPECT_NEAR(p[0].x, 13.0, 1e-6);
  EXPECT_NEAR(p[0].y, 10.0, 1e-6);
  for (const PathPoint& q : p) EXPECT_NE(q.type, CAIRO_PATH_LINE_TO);
  // Without the new sub-path cairo_arc joins the current point with a line.
  cairo_new_path(c.cr());
  cairo_move_to(c.cr(), 0, 0);
  cairo_arc(c.cr(), 10, 10, 3, 0, 1);
  const std::vector<PathPoint> joined = CurrentPath(c.cr());
  ASSERT_GE(joined.size(), 2u);
  EXPECT_EQ(joined[1].type, CAIRO_PATH_LINE_TO);
}

TEST(Canvas, DashOnAndOff) {
  Canvas c(Format::kPng, 1, 1);
  SetDash(c.cr(), 4.0, 2.0);
  ASSERT_EQ(cairo_get_dash_count(c.cr()), 2);
  double dashes[2] = {0, 0}, offset = -1;
  cairo_get_dash(c.cr(), dashes, &offset);
  EXPECT_EQ(dashes[0], 4.0);
  EXPECT_EQ(dashes[1], 2.0);
  EXPECT_EQ(offset, 0.0);
  NoDash(c.cr());
  EXPECT_EQ(cairo_get_dash_count(c.cr()), 0);
}

TEST(Canvas, ShowTextAlignsOnItsExtents) {
  Canvas c(Format::kPng, 200, 50);
  SelectFont(c.cr(), "DejaVu Sans", 12.0, true);
  const cairo_text_extents_t e = TextExtents(c.cr(), "Wide text");
  ASSERT_GT(e.x_advance, 10.0);
  EXPECT_EQ(TextWidth(c.cr(), "Wide text"), e.x_advance);
  // Right-aligned at 150 with its top at 20: the text ends at 150 (the current
  // point after show_text is the end of the advance) on the baseline below 20.
  ShowText(c.cr(), 150, 20, "Wide text", 1.0, 1.0);
  ASSERT_TRUE(cairo_has_current_point(c.cr()));
  double x = 0, y = 0;
  cairo_get_current_point(c.cr(), &x, &y);
  EXPECT_NEAR(x, 150.0, 0.01);
  EXPECT_NEAR(y, 20.0 - e.y_bearing, 0.01);
  EXPECT_GT(y, 20.0);  // y_bearing < 0: the baseline is below the top
  // Left-aligned on the baseline.
  ShowText(c.cr(), 10, 40, "Wide text");
  cairo_get_current_point(c.cr(), &x, &y);
  EXPECT_NEAR(x, 10.0 + e.x_advance, 0.01);
  EXPECT_NEAR(y, 40.0, 0.01);
}

}  // namespace
}  // namespace vantage::canvas
