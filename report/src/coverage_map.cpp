#include "vantage/report/coverage_map.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "vantage/canvas/canvas.hpp"
#include "vantage/errors.hpp"
#include "vantage/layout/atomic_file.hpp"

namespace vantage::report {
namespace {

constexpr double kMaxImageSidePx = 6000.0;  // larger maps get a coarser scale
constexpr double kWorldMarginM = 0.35;      // around everything drawn
constexpr double kLeftPx = 56.0;            // y-axis labels
constexpr double kBottomPx = 46.0;          // x-axis labels
constexpr double kRightPx = 190.0;          // legend
constexpr double kTopPadPx = 14.0;
constexpr double kFontPx = 12.0;
constexpr int kMaxDiscreteLegend = 10;  // more n values: a continuous bar

const Eigen::Vector3d kRed(0.84, 0.09, 0.11);
const Eigen::Vector3d kOrange(1.0, 0.62, 0.10);
const Eigen::Vector3d kPurple(0.55, 0.0, 0.65);
// n >= k ramp: light green -> teal -> dark blue (none of them near red).
const Eigen::Vector3d kRamp[3] = {
    {0.80, 0.92, 0.62}, {0.25, 0.67, 0.64}, {0.12, 0.19, 0.50}};

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity();
  double y0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity();
  double y1 = -std::numeric_limits<double>::infinity();
  void Add(double x, double y) {
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
  void Add(const Eigen::Vector2d& p) { Add(p.x(), p.y()); }
  bool valid() const { return x0 <= x1 && y0 <= y1; }
};

std::vector<Eigen::Vector2d> RectCorners(const Eigen::Vector3d& lo,
                                         const Eigen::Vector3d& hi) {
  return {{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}};
}

// The map's world-to-canvas transform (y up in the world, down on the canvas).
struct Canvas {
  Bounds world;
  double ppm = 100.0;
  double left = kLeftPx;
  double top = kTopPadPx;
  double width = 0.0;
  double height = 0.0;
  double u(double x) const { return left + (x - world.x0) * ppm; }
  double v(double y) const { return top + (world.y1 - y) * ppm; }
  double plot_w() const { return (world.x1 - world.x0) * ppm; }
  double plot_h() const { return (world.y1 - world.y0) * ppm; }
};

using canvas::Circle;

void SetColour(cairo_t* cr, const Eigen::Vector3d& c, double alpha = 1.0) {
  canvas::SetColour(cr, {c.x(), c.y(), c.z()}, alpha);
}

// World xy (m) -> canvas.
std::vector<Eigen::Vector2d> OnCanvas(const Canvas& cv,
                                      const std::vector<Eigen::Vector2d>& xy) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(xy.size());
  for (const Eigen::Vector2d& p : xy) out.emplace_back(cv.u(p.x()), cv.v(p.y()));
  return out;
}

void Polygon(cairo_t* cr, const Canvas& cv, const std::vector<Eigen::Vector2d>& xy) {
  canvas::Polyline(cr, OnCanvas(cv, xy), true);
}

// align_x: 0 left, 0.5 centre, 1 right; align_y: 0 baseline, 0.5 middle, 1 top.
void Text(cairo_t* cr, double x, double y, const std::string& text, double align_x = 0.0,
          double align_y = 0.0) {
  canvas::ShowText(cr, x, y, text, align_x, align_y);
  cairo_new_path(cr);  // show_text leaves a current point: no later path may join it
}

std::string FormatMetres(double v, double step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, step < 0.99 ? "%.1f" : "%.0f", v);
  return std::string(buf) == "-0.0" || std::string(buf) == "-0" ? buf + 1 : buf;
}

double NiceStep(double extent_m) {
  for (double s : {0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0})
    if (extent_m / s <= 10.0) return s;
  return 100.0;
}

// Columns holding an uncertain cell, crossed out (over the fill, so a column
// whose worst sample is covered still shows that the volume is not proven).
void DrawUncertain(cairo_t* cr, const Canvas& cv, const coverage::RoiSamples& roi,
                   const std::vector<uint8_t>& uncertain) {
  if (uncertain.empty()) return;
  std::vector<uint16_t> flag(roi.size());
  for (size_t i = 0; i < roi.size(); ++i) flag[i] = uncertain[i] ? 0 : 1;
  const ColumnMap map = MinOverHeights(roi, flag);  // 0 = some uncertain cell
  const double half = 0.5 * map.step_m, inset = 0.15 * map.step_m;
  SetColour(cr, kPurple);
  cairo_set_line_width(cr, std::max(1.0, 0.08 * map.step_m * cv.ppm));
  for (int j = 0; j < map.ny; ++j)
    for (int i = 0; i < map.nx; ++i) {
      if (map.at(i, j) != 0) continue;
      const Eigen::Vector2d c = map.center(i, j);
      const double d = half - inset;
      cairo_move_to(cr, cv.u(c.x() - d), cv.v(c.y() - d));
      cairo_line_to(cr, cv.u(c.x() + d), cv.v(c.y() + d));
      cairo_move_to(cr, cv.u(c.x() - d), cv.v(c.y() + d));
      cairo_line_to(cr, cv.u(c.x() + d), cv.v(c.y() - d));
    }
  cairo_stroke(cr);
}

void DrawCells(cairo_t* cr, const Canvas& cv, const coverage::RoiSamples& roi,
               const std::vector<uint16_t>& n, const HeatMapOptions& o, int n_max) {
  if (roi.is_grid()) {
    const ColumnMap map = MinOverHeights(roi, n);
    const double half = 0.5 * map.step_m;
    // No antialiasing: adjacent cells must not leave hairline seams.
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (int j = 0; j < map.ny; ++j)
      for (int i = 0; i < map.nx; ++i) {
        const int value = map.at(i, j);
        if (value < 0) continue;
        const Eigen::Vector2d c = map.center(i, j);
        const double u0 = cv.u(c.x() - half), v0 = cv.v(c.y() + half);
        SetColour(cr, HeatMapColour(value, o.k, n_max));
        cairo_rectangle(cr, u0, v0, cv.u(c.x() + half) - u0, cv.v(c.y() - half) - v0);
        cairo_fill(cr);
      }
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
    DrawUncertain(cr, cv, roi, o.uncertain);
    return;
  }
  // Not a grid: the lowest n per distinct xy, as dots (sorted so lower n is on top).
  std::vector<size_t> order(roi.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return n[a] > n[b]; });
  for (size_t i : order) {
    SetColour(cr, HeatMapColour(n[i], o.k, n_max));
    Circle(cr, cv.u(roi.x[i]), cv.v(roi.y[i]), 3.0);
    cairo_fill(cr);
  }
}

// Mesh triangles that reach into the ROI's height range, as one translucent
// footprint (a group, so overlapping triangles do not darken each other). Floors
// and ceilings outside that range would cover the whole map and are left out.
void DrawMeshFootprints(cairo_t* cr, const Canvas& cv, const geometry::Scene& scene,
                        const coverage::RoiSamples& roi) {
  if (scene.room.meshes.empty() || roi.size() == 0) return;
  double z0 = roi.z[0], z1 = roi.z[0];
  for (size_t i = 0; i < roi.size(); ++i) {
    z0 = std::min<double>(z0, roi.z[i]);
    z1 = std::max<double>(z1, roi.z[i]);
  }
  const double half = 0.5 * roi.step_m;
  cairo_push_group(cr);
  cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
  cairo_set_line_width(cr, 0.5);  // closes hairline gaps between triangles
  for (const auto& mesh : scene.room.meshes)
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3f& a = mesh.vertices[t[0]];
      const Eigen::Vector3f& b = mesh.vertices[t[1]];
      const Eigen::Vector3f& c = mesh.vertices[t[2]];
      const double lo = std::min({a.z(), b.z(), c.z()}),
                   hi = std::max({a.z(), b.z(), c.z()});
      if (hi < z0 - half || lo > z1 + half) continue;
      Polygon(cr, cv, {{a.x(), a.y()}, {b.x(), b.y()}, {c.x(), c.y()}});
      cairo_fill_preserve(cr);
      cairo_stroke(cr);
    }
  cairo_pop_group_to_source(cr);
  cairo_paint_with_alpha(cr, 0.55);
}

void DrawScene(cairo_t* cr, const Canvas& cv, const geometry::Scene& scene,
               const coverage::RoiSamples& roi, const HeatMapOptions& o) {
  if (o.draw_room) {
    DrawMeshFootprints(cr, cv, scene, roi);
    auto solid = [&](const std::vector<Eigen::Vector2d>& xy) {
      Polygon(cr, cv, xy);
      cairo_set_source_rgba(cr, 0.45, 0.45, 0.45, 0.55);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
    };
    for (const auto& box : scene.room.boxes) solid(box.FloorCorners());
    for (const auto& prism : scene.room.prisms) solid(prism.xy);
    if (scene.room.shell) {  // the floor outline: the walls
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      cairo_set_line_width(cr, 2.0);
      for (const auto* rings : {&scene.room.shell->floors, &scene.room.shell->holes})
        for (const auto& ring : *rings) {
          Polygon(cr, cv, ring);
          cairo_stroke(cr);
        }
    }
  }
  // ROI outline (solid) and exclusions (dashed).
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.5);
  for (const auto& box : scene.roi.boxes) {
    Polygon(cr, cv, RectCorners(box.min, box.max));
    cairo_stroke(cr);
  }
  for (const auto& poly : scene.roi.polygons) {
    Polygon(cr, cv, poly.xy);
    cairo_stroke(cr);
  }
  canvas::SetDash(cr, 5.0, 3.0);
  cairo_set_line_width(cr, 1.0);
  for (const auto& box : scene.roi.exclusions) {
    Polygon(cr, cv, box.FloorCorners());
    cairo_stroke(cr);
  }
  canvas::NoDash(cr);
  if (o.draw_rails) {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (const auto& rail : scene.rails) {
      const auto& vs = rail.vertices();
      cairo_set_source_rgba(cr, 0.35, 0.35, 0.35, 0.9);
      cairo_set_line_width(cr, 4.0);
      std::vector<Eigen::Vector2d> xy;
      for (const auto& v : vs) xy.emplace_back(v.x(), v.y());
      canvas::Polyline(cr, OnCanvas(cv, xy), false);
      cairo_stroke(cr);
      // A tick at s = 0 shows where arc length starts.
      cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
      Circle(cr, cv.u(vs[0].x()), cv.v(vs[0].y()), 4.5);
      cairo_fill(cr);
      Text(cr, cv.u(vs[0].x()) + 6.0, cv.v(vs[0].y()) + 14.0,
           "rail " + rail.id() + " (s=0)");
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  }
}

void DrawCameras(cairo_t* cr, const Canvas& cv, const layout::Layout& layout) {
  const double size_px = std::max(12.0, 0.16 * cv.ppm);
  for (const auto& cam : layout.cameras) {
    const Eigen::Vector3d forward =
        geometry::RotationFromYpr(cam.orientation) * Eigen::Vector3d::UnitX();
    const double u = cv.u(cam.position.x()), v = cv.v(cam.position.y());
    // Canvas direction of the view axis (v grows downwards); straight down: none.
    const bool has_direction = forward.head<2>().norm() > 1e-6;
    const double a = has_direction ? std::atan2(-forward.y(), forward.x()) : 0.0;
    const double ca = std::cos(a), sa = std::sin(a);
    auto at = [&](double along, double across) {
      return std::pair{u + along * ca - across * sa, v + along * sa + across * ca};
    };
    if (has_direction) {
      // An arrow along the view direction: a shaft, then a triangular head.
      const auto [sx, sy] = at(1.6 * size_px, 0.0);
      const auto [tx, ty] = at(2.3 * size_px, 0.0);
      const auto [bx0, by0] = at(1.4 * size_px, 0.38 * size_px);
      const auto [bx1, by1] = at(1.4 * size_px, -0.38 * size_px);
      for (int pass = 0; pass < 2; ++pass) {  // white halo, then black
        cairo_set_source_rgb(cr, 1.0 - pass, 1.0 - pass, 1.0 - pass);
        cairo_set_line_width(cr, pass == 0 ? 4.0 : 1.8);
        cairo_move_to(cr, u, v);
        cairo_line_to(cr, sx, sy);
        cairo_stroke(cr);
        cairo_move_to(cr, tx, ty);
        cairo_line_to(cr, bx0, by0);
        cairo_line_to(cr, bx1, by1);
        cairo_close_path(cr);
        if (pass == 0) {
          cairo_stroke(cr);
        } else {
          cairo_fill(cr);
        }
      }
    }
    // The camera itself: a black dot ringed white.
    Circle(cr, u, v, 4.5);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
    // The id behind the camera (usually outside the area), on a white box.
    const cairo_text_extents_t ext = canvas::TextExtents(cr, cam.id);
    const auto [cx, cy] = at(-0.9 * size_px - 0.35 * ext.x_advance, 0.0);
    const double bx = cx - ext.x_advance / 2.0, by = cy - ext.height / 2.0;
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
    cairo_rectangle(cr, bx - 2.0, by - 2.0, ext.x_advance + 4.0, ext.height + 4.0);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    Text(cr, cx, cy, cam.id, 0.5, 0.5);
  }
}

void DrawAxes(cairo_t* cr, const Canvas& cv) {
  const double x_extent = cv.world.x1 - cv.world.x0;
  const double y_extent = cv.world.y1 - cv.world.y0;
  const double step = NiceStep(std::max(x_extent, y_extent));
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, cv.u(cv.world.x0), cv.v(cv.world.y1), cv.plot_w(), cv.plot_h());
  cairo_stroke(cr);
  const double bottom = cv.v(cv.world.y0), left = cv.u(cv.world.x0);
  for (double x = std::ceil(cv.world.x0 / step) * step; x <= cv.world.x1 + 1e-9;
       x += step) {
    cairo_move_to(cr, cv.u(x), bottom);
    cairo_line_to(cr, cv.u(x), bottom + 5.0);
    cairo_stroke(cr);
    Text(cr, cv.u(x), bottom + 7.0, FormatMetres(x, step), 0.5, 1.0);
  }
  for (double y = std::ceil(cv.world.y0 / step) * step; y <= cv.world.y1 + 1e-9;
       y += step) {
    cairo_move_to(cr, left, cv.v(y));
    cairo_line_to(cr, left - 5.0, cv.v(y));
    cairo_stroke(cr);
    Text(cr, left - 7.0, cv.v(y), FormatMetres(y, step), 1.0, 0.5);
  }
  Text(cr, cv.u(cv.world.x1), bottom + 34.0, "x (m)", 1.0, 0.0);
  cairo_save(cr);
  cairo_translate(cr, 14.0, cv.v(cv.world.y1));
  cairo_rotate(cr, -std::numbers::pi / 2.0);
  Text(cr, 0.0, 0.0, "y (m)", 1.0, 0.5);
  cairo_restore(cr);
}

void DrawLegend(cairo_t* cr, const Canvas& cv, const HeatMapOptions& o, int n_max) {
  double x = cv.left + cv.plot_w() + 24.0;
  double y = cv.top + 4.0;
  const double sw = 16.0;  // swatch side
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  Text(cr, x, y, "cameras seeing the", 0.0, 1.0);
  Text(cr, x, y + 15.0, "worst point of a column", 0.0, 1.0);
  y += 38.0;
  auto swatch = [&](const Eigen::Vector3d& colour, const std::string& label) {
    SetColour(cr, colour);
    cairo_rectangle(cr, x, y, sw, sw);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    Text(cr, x + sw + 6.0, y + sw / 2.0, label, 0.0, 0.5);
    y += sw + 4.0;
  };
  swatch(HeatMapColour(0, o.k, n_max), "0  not covered");
  if (o.k > 1)
    swatch(HeatMapColour(1, o.k, n_max),
           (o.k == 2 ? std::string("1") : "1-" + std::to_string(o.k - 1)) +
               "  below k=" + std::to_string(o.k));
  if (!o.uncertain.empty()) {
    const double top = y;
    swatch(Eigen::Vector3d(1.0, 1.0, 1.0), "X  an uncertain cell");
    SetColour(cr, kPurple);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, x + 3.0, top + 3.0);
    cairo_line_to(cr, x + sw - 3.0, top + sw - 3.0);
    cairo_move_to(cr, x + 3.0, top + sw - 3.0);
    cairo_line_to(cr, x + sw - 3.0, top + 3.0);
    cairo_stroke(cr);
  }
  const int lo = o.k;
  if (n_max - lo + 1 <= kMaxDiscreteLegend) {
    for (int v = lo; v <= n_max; ++v)
      swatch(HeatMapColour(v, o.k, n_max), std::to_string(v));
  } else {  // a continuous bar with ticks
    const double bar_h = 160.0;
    for (int px = 0; px < static_cast<int>(bar_h); ++px) {
      const double t = 1.0 - px / (bar_h - 1.0);
      const int v = lo + static_cast<int>(std::lround(t * (n_max - lo)));
      SetColour(cr, HeatMapColour(v, o.k, n_max));
      cairo_rectangle(cr, x, y + px, sw, 1.0);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    for (int q = 0; q <= 4; ++q) {
      const int v = lo + static_cast<int>(std::lround(q / 4.0 * (n_max - lo)));
      const double ty = y + bar_h - 1.0 - q / 4.0 * (bar_h - 1.0);
      Text(cr, x + sw + 6.0, ty, std::to_string(v), 0.0, 0.5);
    }
    y += bar_h + 8.0;
  }
  // Camera glyph and rail in the legend.
  y += 10.0;
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  Text(cr, x, y, "dot: camera", 0.0, 1.0);
  Text(cr, x, y + 15.0, "arrow: view direction", 0.0, 1.0);
  y += 44.0;
  // Scale bar: 1 m (or the nice step when 1 m would be too long or too short).
  double bar_m = 1.0;
  while (bar_m * cv.ppm > kRightPx - 40.0) bar_m /= 2.0;
  while (bar_m * cv.ppm < 30.0) bar_m *= 2.0;
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + bar_m * cv.ppm, y);
  cairo_move_to(cr, x, y - 5.0);
  cairo_line_to(cr, x, y + 5.0);
  cairo_move_to(cr, x + bar_m * cv.ppm, y - 5.0);
  cairo_line_to(cr, x + bar_m * cv.ppm, y + 5.0);
  cairo_stroke(cr);
  char label[32];
  std::snprintf(label, sizeof label, "%g m", bar_m);
  Text(cr, x + bar_m * cv.ppm / 2.0, y + 8.0, label, 0.5, 1.0);
}

Canvas MakeCanvas(const geometry::Scene& scene, const coverage::RoiSamples& roi,
                  const layout::Layout& layout, const HeatMapOptions& o) {
  Bounds b;
  const double half = roi.is_grid() ? 0.5 * roi.step_m : 0.0;
  for (size_t i = 0; i < roi.size(); ++i) {
    b.Add(roi.x[i] - half, roi.y[i] - half);
    b.Add(roi.x[i] + half, roi.y[i] + half);
  }
  for (const auto& box : scene.roi.boxes)
    for (const auto& c : RectCorners(box.min, box.max)) b.Add(c);
  for (const auto& poly : scene.roi.polygons)
    for (const auto& c : poly.xy) b.Add(c);
  if (o.draw_rails)
    for (const auto& rail : scene.rails)
      for (const auto& v : rail.vertices()) b.Add(v.x(), v.y());
  for (const auto& cam : layout.cameras) b.Add(cam.position.x(), cam.position.y());
  if (!b.valid()) b.Add(0.0, 0.0), b.Add(1.0, 1.0);
  // Room solids can be far larger than the area of interest (walls, a building):
  // they are drawn, clipped, but do not stretch the map.
  b.x0 -= kWorldMarginM;
  b.y0 -= kWorldMarginM;
  b.x1 += kWorldMarginM;
  b.y1 += kWorldMarginM;

  Canvas cv;
  cv.world = b;
  const double longest = std::max(b.x1 - b.x0, b.y1 - b.y0);
  cv.ppm = std::min(o.pixels_per_metre, kMaxImageSidePx / longest);
  double caption = 0.0;
  if (!o.title.empty()) caption += 20.0;
  if (!o.subtitle.empty())
    caption += 17.0 * static_cast<double>(
                          1 + std::count(o.subtitle.begin(), o.subtitle.end(), '\n'));
  cv.top = kTopPadPx + caption;
  cv.width = std::ceil(cv.left + cv.plot_w() + kRightPx);
  cv.height = std::ceil(std::max(cv.top + cv.plot_h() + kBottomPx, cv.top + 400.0));
  return cv;
}

void Draw(cairo_t* cr, const Canvas& cv, const geometry::Scene& scene,
          const coverage::RoiSamples& roi, const std::vector<uint16_t>& n,
          const layout::Layout& layout, const HeatMapOptions& o, int n_max) {
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  canvas::SelectFont(cr, "DejaVu Sans", kFontPx);

  cairo_save(cr);
  cairo_rectangle(cr, cv.u(cv.world.x0), cv.v(cv.world.y1), cv.plot_w(), cv.plot_h());
  cairo_clip(cr);
  DrawCells(cr, cv, roi, n, o, n_max);
  DrawScene(cr, cv, scene, roi, o);
  DrawCameras(cr, cv, layout);
  cairo_restore(cr);

  DrawAxes(cr, cv);
  DrawLegend(cr, cv, o, n_max);
  double y = kTopPadPx - 2.0;
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  if (!o.title.empty()) {
    cairo_set_font_size(cr, kFontPx + 3.0);
    Text(cr, cv.left, y, o.title, 0.0, 1.0);
    y += 20.0;
    cairo_set_font_size(cr, kFontPx);
  }
  // One line per '\n' of the subtitle.
  for (size_t begin = 0; !o.subtitle.empty() && begin <= o.subtitle.size();) {
    size_t end = o.subtitle.find('\n', begin);
    if (end == std::string::npos) end = o.subtitle.size();
    Text(cr, cv.left, y, o.subtitle.substr(begin, end - begin), 0.0, 1.0);
    y += 17.0;
    begin = end + 1;
  }
}

}  // namespace

ColumnMap MinOverHeights(const coverage::RoiSamples& roi,
                         const std::vector<uint16_t>& n) {
  if (!roi.is_grid()) throw std::invalid_argument("MinOverHeights: ROI is not a grid");
  if (n.size() != roi.size())
    throw std::invalid_argument("MinOverHeights: n has " + std::to_string(n.size()) +
                                " values for " + std::to_string(roi.size()) + " points");
  ColumnMap map;
  map.step_m = roi.step_m;
  if (roi.size() == 0) return map;
  int i0 = std::numeric_limits<int>::max(), j0 = i0;
  int i1 = std::numeric_limits<int>::min(), j1 = i1;
  for (const auto& ijk : roi.ijk) {
    i0 = std::min(i0, ijk.x());
    i1 = std::max(i1, ijk.x());
    j0 = std::min(j0, ijk.y());
    j1 = std::max(j1, ijk.y());
  }
  map.nx = i1 - i0 + 1;
  map.ny = j1 - j0 + 1;
  map.origin = roi.origin.head<2>() + roi.step_m * Eigen::Vector2d(i0, j0);
  map.min_n.assign(static_cast<size_t>(map.nx) * map.ny, -1);
  for (size_t p = 0; p < roi.size(); ++p) {
    const size_t cell =
        static_cast<size_t>(roi.ijk[p].y() - j0) * map.nx + (roi.ijk[p].x() - i0);
    int& value = map.min_n[cell];
    value = value < 0 ? n[p] : std::min<int>(value, n[p]);
  }
  return map;
}

std::optional<ImageFormat> ImageFormatForPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".svg") return ImageFormat::kSvg;
  if (ext == ".pdf") return ImageFormat::kPdf;
  return std::nullopt;
}

std::string HeatMapOptions::validate() const {
  if (!(pixels_per_metre > 0.0) || !std::isfinite(pixels_per_metre))
    return "pixels_per_metre must be > 0";
  if (k < 1) return "k must be >= 1";
  if (n_max < 0) return "n_max must be >= 0 (0 = automatic)";
  return {};
}

Eigen::Vector3d HeatMapColour(int n, int k, int n_max) {
  if (n <= 0) return kRed;
  if (n < k) return kOrange;
  const double t =
      n_max > k ? std::clamp(static_cast<double>(n - k) / (n_max - k), 0.0, 1.0) : 0.0;
  if (t <= 0.5) return kRamp[0] + (kRamp[1] - kRamp[0]) * (t / 0.5);
  return kRamp[1] + (kRamp[2] - kRamp[1]) * ((t - 0.5) / 0.5);
}

std::string RenderHeatMap(ImageFormat format, const geometry::Scene& scene,
                          const coverage::RoiSamples& roi, const std::vector<uint16_t>& n,
                          const layout::Layout& layout, const HeatMapOptions& options,
                          MapFrame* frame) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument("RenderHeatMap: " + problem);
  if (n.size() != roi.size())
    throw std::invalid_argument("RenderHeatMap: n has " + std::to_string(n.size()) +
                                " values for " + std::to_string(roi.size()) + " points");
  if (!options.uncertain.empty() &&
      (options.uncertain.size() != roi.size() || !roi.is_grid()))
    throw std::invalid_argument(
        "RenderHeatMap: uncertain needs one value per point of a grid ROI");
  int n_max = options.n_max;
  if (n_max == 0)
    for (uint16_t v : n) n_max = std::max<int>(n_max, v);
  n_max = std::max(n_max, options.k);

  const Canvas cv = MakeCanvas(scene, roi, layout, options);
  if (frame != nullptr)
    *frame = MapFrame{cv.ppm,
                      cv.left,
                      cv.top,
                      cv.world.x0,
                      cv.world.y1,
                      static_cast<int>(cv.width),
                      static_cast<int>(cv.height)};
  canvas::Format surface_format = canvas::Format::kPng;
  if (format == ImageFormat::kSvg) surface_format = canvas::Format::kSvg;
  if (format == ImageFormat::kPdf) surface_format = canvas::Format::kPdf;
  canvas::Canvas map(surface_format, cv.width, cv.height);
  Draw(map.cr(), cv, scene, roi, n, layout, options, n_max);
  return map.Finish("RenderHeatMap");
}

void WriteHeatMap(const std::string& path, const geometry::Scene& scene,
                  const coverage::RoiSamples& roi, const std::vector<uint16_t>& n,
                  const layout::Layout& layout, const HeatMapOptions& options) {
  const auto format = ImageFormatForPath(path);
  if (!format)
    throw vantage::InputError(path, 0, "",
                              "unsupported image type (expected .png, .svg or .pdf)");
  layout::WriteFileAtomically(path,
                              RenderHeatMap(*format, scene, roi, n, layout, options));
}

}  // namespace vantage::report
