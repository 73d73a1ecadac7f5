// Trajectory plots of a closed-loop log (metrics.hpp), drawn once with cairo
// onto an SVG or a PNG surface.

#include "vantage/runtime/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "vantage/canvas/canvas.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/atomic_file.hpp"

namespace vantage::runtime {
namespace {

using canvas::Rgb;
using geometry::kPi;

constexpr Rgb kPersonTruth{0.12, 0.35, 0.85};
constexpr Rgb kPersonFused{0.85, 0.15, 0.15};
constexpr Rgb kQuadTruth{0.10, 0.60, 0.20};
constexpr Rgb kQuadFused{0.95, 0.50, 0.05};
constexpr Rgb kGoal{0.0, 0.0, 0.0};
constexpr Rgb kGrey{0.55, 0.55, 0.55};

enum class Dash { kSolid, kDashed, kDotted };

void SetDash(cairo_t* cr, Dash d) {
  if (d == Dash::kDashed)
    canvas::SetDash(cr, 6.0, 4.0);
  else if (d == Dash::kDotted)
    canvas::SetDash(cr, 1.5, 3.0);
  else
    canvas::NoDash(cr);
}

void Text(cairo_t* cr, double x, double y, const std::string& s, double align_x = 0.0,
          double size = 12.0) {
  cairo_set_font_size(cr, size);
  canvas::ShowText(cr, x, y, s, align_x);
}

void LegendEntry(cairo_t* cr, double x, double y, const Rgb& c, Dash d,
                 const std::string& label) {
  canvas::SetColour(cr, c);
  SetDash(cr, d);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x, y - 4);
  cairo_line_to(cr, x + 24, y - 4);
  cairo_stroke(cr);
  SetDash(cr, Dash::kSolid);
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, x + 30, y, label);
}

// Renders `draw(cr)` on a width x height canvas in memory and writes it to
// `path` (.svg or .png) with layout::WriteFileAtomically.
void Render(const std::string& path, int width, int height,
            const std::function<void(cairo_t*)>& draw) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".svg" && ext != ".png")
    throw std::invalid_argument(path + ": unsupported plot type (expected .svg or .png)");
  canvas::Canvas page(ext == ".svg" ? canvas::Format::kSvg : canvas::Format::kPng, width,
                      height);
  cairo_t* cr = page.cr();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         CAIRO_FONT_WEIGHT_NORMAL);
  draw(cr);
  layout::WriteFileAtomically(path, page.Finish("cannot draw " + path));
}

// ---- top view -------------------------------------------------------------------------

struct TopCanvas {
  double x0, y0, scale, left, top, height_px;
  double u(double x) const { return left + (x - x0) * scale; }
  double v(double y) const { return top + height_px - (y - y0) * scale; }
};

void Path(cairo_t* cr, const TopCanvas& cv, std::span<const LogRow> rows,
          const std::function<std::optional<Eigen::Vector3d>(const LogRow&)>& get,
          const Rgb& c, Dash d, double width) {
  canvas::SetColour(cr, c, 0.9);
  SetDash(cr, d);
  cairo_set_line_width(cr, width);
  bool open = false;
  for (const LogRow& r : rows) {
    const std::optional<Eigen::Vector3d> p = get(r);
    if (!p) {
      open = false;
      continue;
    }
    if (open)
      cairo_line_to(cr, cv.u(p->x()), cv.v(p->y()));
    else
      cairo_move_to(cr, cv.u(p->x()), cv.v(p->y()));
    open = true;
  }
  cairo_stroke(cr);
  SetDash(cr, Dash::kSolid);
}

// ---- time series
// ------------------------------------------------------------------------

struct Panel {
  double left, top, width, height;
  double t0, t1, v0, v1;
  double u(double t) const { return left + (t - t0) / (t1 - t0) * width; }
  double v(double x) const { return top + height - (x - v0) / (v1 - v0) * height; }
};

using Getter = std::function<std::optional<double>(const LogRow&)>;

void Series(cairo_t* cr, const Panel& p, std::span<const LogRow> rows, const Getter& get,
            const Rgb& c, Dash d, bool angle, double width = 1.5) {
  canvas::SetColour(cr, c, 0.9);
  SetDash(cr, d);
  cairo_set_line_width(cr, width);
  bool open = false;
  double prev = 0.0;
  for (const LogRow& r : rows) {
    const std::optional<double> x = get(r);
    if (!x) {
      open = false;
      continue;
    }
    if (open && angle && std::abs(*x - prev) > kPi) open = false;  // wrapped: break
    const double xc = std::clamp(*x, p.v0, p.v1);
    if (open)
      cairo_line_to(cr, p.u(r.time_s), p.v(xc));
    else
      cairo_move_to(cr, p.u(r.time_s), p.v(xc));
    open = true;
    prev = *x;
  }
  cairo_stroke(cr);
  SetDash(cr, Dash::kSolid);
}

void Axes(cairo_t* cr, const Panel& p, const std::string& label, double tick_step) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, p.left, p.top, p.width, p.height);
  cairo_stroke(cr);
  char buf[32];
  const double first = std::ceil(p.v0 / tick_step - 1e-9) * tick_step;
  for (double y = first; y <= p.v1 + 1e-9; y += tick_step) {
    cairo_set_source_rgba(cr, 0, 0, 0, 0.12);
    cairo_move_to(cr, p.left, p.v(y));
    cairo_line_to(cr, p.left + p.width, p.v(y));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::snprintf(buf, sizeof buf, "%.4g", std::abs(y) < 1e-12 ? 0.0 : y);
    Text(cr, p.left - 6, p.v(y) + 4, buf, 1.0, 10.0);
  }
  // Above the box (in the gap between panels): inside it, the series drew over it.
  Text(cr, p.left + 2, p.top - 5, label, 0.0, 11.0);
}

void TimeAxis(cairo_t* cr, const Panel& p) {
  const double span = p.t1 - p.t0;
  const double step = span > 200  ? 50
                      : span > 60 ? 10
                      : span > 20 ? 5
                      : span > 5  ? 1
                                  : 0.5;
  char buf[32];
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (double t = std::ceil(p.t0 / step) * step; t <= p.t1 + 1e-9; t += step) {
    cairo_move_to(cr, p.u(t), p.top + p.height);
    cairo_line_to(cr, p.u(t), p.top + p.height + 4);
    cairo_stroke(cr);
    std::snprintf(buf, sizeof buf, "%g", t);
    Text(cr, p.u(t), p.top + p.height + 16, buf, 0.5, 10.0);
  }
  Text(cr, p.left + p.width, p.top + p.height + 30, "time (s)", 1.0, 11.0);
}

}  // namespace

void WriteTrajectoryPlot(const std::string& path, const PlotContext& ctx,
                         std::span<const LogRow> rows) {
  double xmin = ctx.area_min.x(), xmax = ctx.area_max.x();
  double ymin = ctx.area_min.y(), ymax = ctx.area_max.y();
  auto grow = [&](const Eigen::Vector2d& p) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  };
  for (const auto& rail : ctx.rails)
    for (const Eigen::Vector2d& v : rail) grow(v);
  for (const PlotCamera& c : ctx.cameras) grow(c.position_world.head<2>());
  for (const LogRow& r : rows) {
    grow(r.quad_truth.head<2>());
    grow(r.person_head_truth.head<2>());
  }
  const double pad = 0.3;
  xmin -= pad, ymin -= pad, xmax += pad, ymax += pad;
  const double plot_w = 640.0;
  const double scale = plot_w / (xmax - xmin);
  const double plot_h = (ymax - ymin) * scale;
  const int width = static_cast<int>(plot_w + 250);
  const int height = static_cast<int>(plot_h + 100);
  const TopCanvas cv{xmin, ymin, scale, 50.0, 50.0, plot_h};

  Render(path, width, height, [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, 40, 24, ctx.title + " - top view", 0.0, 14.0);
    // Metre grid.
    cairo_set_line_width(cr, 0.5);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.1);
    for (double x = std::ceil(xmin); x <= xmax; x += 1.0) {
      cairo_move_to(cr, cv.u(x), cv.v(ymin));
      cairo_line_to(cr, cv.u(x), cv.v(ymax));
    }
    for (double y = std::ceil(ymin); y <= ymax; y += 1.0) {
      cairo_move_to(cr, cv.u(xmin), cv.v(y));
      cairo_line_to(cr, cv.u(xmax), cv.v(y));
    }
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    char label[16];
    for (double x = std::ceil(xmin); x <= xmax; x += 1.0) {
      std::snprintf(label, sizeof label, "%g", x == 0.0 ? 0.0 : x);  // no "-0"
      Text(cr, cv.u(x), cv.v(ymin) + 14, label, 0.5, 10.0);
    }
    for (double y = std::ceil(ymin); y <= ymax; y += 1.0) {
      std::snprintf(label, sizeof label, "%g", y == 0.0 ? 0.0 : y);
      Text(cr, cv.u(xmin) - 4, cv.v(y) + 4, label, 1.0, 10.0);
    }
    Text(cr, cv.u(xmax), cv.v(ymin) + 28, "x (m)", 1.0, 11.0);
    Text(cr, cv.u(xmin) - 4, cv.v(ymax) - 6, "y (m)", 1.0, 11.0);
    // Area and rails.
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.5);
    cairo_rectangle(cr, cv.u(ctx.area_min.x()), cv.v(ctx.area_max.y()),
                    (ctx.area_max.x() - ctx.area_min.x()) * scale,
                    (ctx.area_max.y() - ctx.area_min.y()) * scale);
    cairo_stroke(cr);
    canvas::SetColour(cr, kGrey, 0.6);
    cairo_set_line_width(cr, 5.0);
    for (const auto& rail : ctx.rails) {
      std::vector<Eigen::Vector2d> on_canvas;
      for (const Eigen::Vector2d& p : rail)
        on_canvas.emplace_back(cv.u(p.x()), cv.v(p.y()));
      canvas::Polyline(cr, on_canvas, false);
      cairo_stroke(cr);
    }
    // Cameras: a short FOV wedge.
    for (const PlotCamera& c : ctx.cameras) {
      const Eigen::Vector2d o = c.position_world.head<2>();
      const double len = 1.0;
      cairo_set_source_rgba(cr, 0.3, 0.3, 0.3, 0.15);
      cairo_move_to(cr, cv.u(o.x()), cv.v(o.y()));
      for (double a : {c.yaw - c.half_hfov, c.yaw + c.half_hfov})
        cairo_line_to(cr, cv.u(o.x() + len * std::cos(a)),
                      cv.v(o.y() + len * std::sin(a)));
      cairo_close_path(cr);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      canvas::Circle(cr, cv.u(o.x()), cv.v(o.y()), 4.0);
      cairo_fill(cr);
      Text(cr, cv.u(o.x()) + 6, cv.v(o.y()) - 6, c.id, 0.0, 10.0);
    }
    // Paths.
    Path(
        cr, cv, rows, [](const LogRow& r) { return std::optional(r.person_head_truth); },
        kPersonTruth, Dash::kSolid, 2.0);
    Path(
        cr, cv, rows,
        [](const LogRow& r) {
          return r.person_fused ? std::optional(r.person_fused->position_world)
                                : std::nullopt;
        },
        kPersonFused, Dash::kDashed, 1.2);
    Path(
        cr, cv, rows, [](const LogRow& r) { return std::optional(r.quad_truth); },
        kQuadTruth, Dash::kSolid, 2.0);
    Path(
        cr, cv, rows,
        [](const LogRow& r) {
          return r.quad_fused ? std::optional(r.quad_fused->position_world)
                              : std::nullopt;
        },
        kQuadFused, Dash::kDashed, 1.2);
    Path(
        cr, cv, rows,
        [](const LogRow& r) {
          return r.goal_held ? std::optional(r.goal_held->position_world) : std::nullopt;
        },
        kGoal, Dash::kDotted, 1.5);
    // Held goals: arrows in the goal's heading.
    std::optional<Eigen::Vector3d> last_goal;
    for (const LogRow& r : rows) {
      if (!r.goal_held) continue;
      const Eigen::Vector3d g = r.goal_held->position_world;
      if (last_goal && (g - *last_goal).norm() < 0.05) continue;
      last_goal = g;
      const double a = r.goal_held->yaw;
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1.2);
      cairo_move_to(cr, cv.u(g.x()), cv.v(g.y()));
      cairo_line_to(cr, cv.u(g.x() + 0.2 * std::cos(a)), cv.v(g.y() + 0.2 * std::sin(a)));
      cairo_stroke(cr);
      canvas::Circle(cr, cv.u(g.x()), cv.v(g.y()), 2.5);
      cairo_fill(cr);
    }
    // Start markers.
    if (!rows.empty()) {
      for (const auto& [p, c] : {std::pair{rows.front().person_head_truth, kPersonTruth},
                                 std::pair{rows.front().quad_truth, kQuadTruth}}) {
        canvas::SetColour(cr, c);
        cairo_rectangle(cr, cv.u(p.x()) - 4, cv.v(p.y()) - 4, 8, 8);
        cairo_fill(cr);
      }
    }
    // Legend.
    const double lx = 40 + plot_w + 20;
    double ly = 70;
    LegendEntry(cr, lx, ly, kPersonTruth, Dash::kSolid, "person head (truth)");
    LegendEntry(cr, lx, ly += 20, kPersonFused, Dash::kDashed, "person (fused)");
    LegendEntry(cr, lx, ly += 20, kQuadTruth, Dash::kSolid, "quadrotor (truth)");
    LegendEntry(cr, lx, ly += 20, kQuadFused, Dash::kDashed, "quadrotor (fused)");
    LegendEntry(cr, lx, ly += 20, kGoal, Dash::kDotted, "thresholded goal");
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, lx, ly += 24, "squares: start; wedges: camera", 0.0, 10.0);
    Text(cr, lx, ly += 14, "FOV (first metre)", 0.0, 10.0);
    Text(cr, lx, ly += 14, "area: ROI floor rectangle", 0.0, 10.0);
  });
}

void WriteTimeSeriesPlot(const std::string& path, const PlotContext& ctx,
                         std::span<const LogRow> rows) {
  const int width = 1100;
  const double panel_h = 130.0, gap = 22.0, left = 60.0, top = 50.0;
  const double plot_w = width - left - 190.0;
  const int n_panels = 5;
  const int height = static_cast<int>(top + n_panels * (panel_h + gap) + 40);
  double t0 = rows.empty() ? 0.0 : rows.front().time_s;
  double t1 = rows.empty() ? 1.0 : rows.back().time_s;
  if (t1 <= t0) t1 = t0 + 1.0;

  auto range = [&](int axis) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    auto add = [&](double v) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    };
    for (const LogRow& r : rows) {
      add(r.person_head_truth[axis]);
      add(r.quad_truth[axis]);
      if (r.goal_held) add(r.goal_held->position_world[axis]);
    }
    if (!(lo <= hi)) lo = 0.0, hi = 1.0;
    const double m = std::max(0.1, 0.05 * (hi - lo));
    return std::pair{std::floor((lo - m) * 2.0) / 2.0, std::ceil((hi + m) * 2.0) / 2.0};
  };
  int max_cams = 1;
  for (const LogRow& r : rows)
    max_cams = std::max({max_cams, r.person_cameras_detecting, r.quad_cameras_detecting,
                         r.person_cameras_fov, r.quad_cameras_fov});

  Render(path, width, height, [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, left, 24, ctx.title + " - x, y, z, yaw over time", 0.0, 14.0);
    const char* names[] = {"x (m)", "y (m)", "z (m)"};
    for (int k = 0; k < n_panels; ++k) {
      Panel p{left, top + k * (panel_h + gap), plot_w, panel_h, t0, t1, 0, 1};
      if (k < 3) {
        std::tie(p.v0, p.v1) = range(k);
        Axes(cr, p, names[k], p.v1 - p.v0 > 3 ? 1.0 : 0.5);
        Series(
            cr, p, rows,
            [k](const LogRow& r) { return std::optional(r.person_head_truth[k]); },
            kPersonTruth, Dash::kSolid, false);
        Series(
            cr, p, rows,
            [k](const LogRow& r) {
              return r.goal_held ? std::optional(r.goal_held->position_world[k])
                                 : std::nullopt;
            },
            kGoal, Dash::kDotted, false, 2.0);
        Series(
            cr, p, rows, [k](const LogRow& r) { return std::optional(r.quad_truth[k]); },
            kQuadTruth, Dash::kSolid, false);
        Series(
            cr, p, rows,
            [k](const LogRow& r) {
              return r.quad_fused ? std::optional(r.quad_fused->position_world[k])
                                  : std::nullopt;
            },
            kQuadFused, Dash::kDashed, false, 1.0);
      } else if (k == 3) {
        p.v0 = -kPi - 0.2;
        p.v1 = kPi + 0.2;
        Axes(cr, p, "yaw (rad)", kPi / 2);
        Series(
            cr, p, rows,
            [](const LogRow& r) { return std::optional(r.person_yaw_truth); },
            kPersonTruth, Dash::kSolid, true);
        Series(
            cr, p, rows,
            [](const LogRow& r) {
              return r.goal_held ? std::optional(r.goal_held->yaw) : std::nullopt;
            },
            kGoal, Dash::kDotted, true, 2.0);
        Series(
            cr, p, rows, [](const LogRow& r) { return std::optional(r.quad_yaw_truth); },
            kQuadTruth, Dash::kSolid, true);
        Series(
            cr, p, rows, [](const LogRow& r) { return std::optional(r.quad_imu_yaw); },
            kQuadFused, Dash::kDashed, true, 1.0);
      } else {
        p.v0 = -0.3;
        p.v1 = max_cams + 0.3;
        Axes(cr, p, "cameras detecting", 1.0);
        Series(
            cr, p, rows,
            [](const LogRow& r) {
              return std::optional<double>(r.person_cameras_detecting + 0.04);
            },
            kPersonTruth, Dash::kSolid, false);
        Series(
            cr, p, rows,
            [](const LogRow& r) {
              return std::optional<double>(r.quad_cameras_detecting - 0.04);
            },
            kQuadTruth, Dash::kSolid, false);
        TimeAxis(cr, p);
      }
    }
    const double lx = left + plot_w + 20;
    double ly = top + 20;
    LegendEntry(cr, lx, ly, kPersonTruth, Dash::kSolid, "person (truth)");
    LegendEntry(cr, lx, ly += 20, kGoal, Dash::kDotted, "thresholded goal");
    LegendEntry(cr, lx, ly += 20, kQuadTruth, Dash::kSolid, "quadrotor (truth)");
    LegendEntry(cr, lx, ly += 20, kQuadFused, Dash::kDashed, "quad fused / IMU yaw");
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, lx, ly += 24, "person: head centre,", 0.0, 10.0);
    Text(cr, lx, ly += 13, "facing yaw", 0.0, 10.0);
  });
}

void WriteSimulationPlots(const geometry::Scene& scene, const layout::Layout& layout,
                          const SimulationOptions& options, SimulationSummary* summary) {
  const PlotContext ctx =
      MakePlotContext(scene, layout,
                      (scene.name.empty() ? std::string("simulation") : scene.name) +
                          " - " + std::string(ToString(options.tracker.fusion.mode)) +
                          " fusion, seed " + std::to_string(options.seed));
  const std::filesystem::path dir(options.output_dir);
  for (const char* ext : {".svg", ".png"}) {
    const std::string top = (dir / (std::string("trajectory-top") + ext)).string();
    WriteTrajectoryPlot(top, ctx, summary->log);
    summary->files.push_back(top);
    const std::string ts = (dir / (std::string("timeseries") + ext)).string();
    WriteTimeSeriesPlot(ts, ctx, summary->log);
    summary->files.push_back(ts);
  }
}

}  // namespace vantage::runtime
