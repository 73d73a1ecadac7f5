// The SVG plan and the PDF installer pack. One cairo drawing code path: the plan
// page is drawn by DrawPlanPage on whichever surface (cairo_svg_surface or
// cairo_pdf_surface); the PDF adds one mounting sheet per camera. Paper units
// are points (1/72 in); the plan is drawn to a round scale (1:N) so it can be
// measured with a ruler when printed at 100 %.

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "vantage/canvas/canvas.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/atomic_file.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/report/coverage_map.hpp"
#include "vantage/report/evaluate.hpp"
#include "vantage/report/export.hpp"
#include "vantage/report/html_export.hpp"

namespace vantage::report {
namespace {

using canvas::Rgb;
using canvas::SetColour;
using canvas::TextWidth;
using Eigen::Vector2d;
using Eigen::Vector3d;
using geometry::RadToDeg;

constexpr double kPtPerMm = 72.0 / 25.4;
constexpr double kMarginMm = 10.0;
constexpr const char* kFont = "DejaVu Sans";

// A qualitative palette (distinct when printed in colour, different greys in
// black and white) for the cameras.
constexpr std::array<Rgb, 10> kCameraColours = {{{0.12, 0.47, 0.71},
                                                 {0.84, 0.15, 0.16},
                                                 {0.17, 0.63, 0.17},
                                                 {0.58, 0.40, 0.74},
                                                 {1.00, 0.50, 0.05},
                                                 {0.55, 0.34, 0.29},
                                                 {0.89, 0.47, 0.76},
                                                 {0.09, 0.75, 0.81},
                                                 {0.74, 0.74, 0.13},
                                                 {0.30, 0.30, 0.30}}};
constexpr Rgb kRailColour{0.35, 0.22, 0.10};
constexpr Rgb kSurfaceColour{0.10, 0.30, 0.55};  // mounting surfaces (dash-dot)
constexpr Rgb kRoiColour{0.05, 0.05, 0.05};
constexpr Rgb kSolidFill{0.62, 0.62, 0.62};
constexpr Rgb kInk{0.0, 0.0, 0.0};

Rgb CameraColour(size_t i) { return kCameraColours[i % kCameraColours.size()]; }

std::string Fmt(const char* format, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, format, std::abs(v) < 5e-7 ? 0.0 : v);
  return buf;
}
std::string Fmt2(const char* format, double a, double b) {
  char buf[128];
  std::snprintf(buf, sizeof buf, format, std::abs(a) < 5e-7 ? 0.0 : a,
                std::abs(b) < 5e-7 ? 0.0 : b);
  return buf;
}
std::string Deg(double rad) { return Fmt("%.1f\u00b0", RadToDeg(rad)); }

// ---------------------------------------------------------------- drawing helpers

void Font(cairo_t* cr, double size_pt, bool bold = false) {
  canvas::SelectFont(cr, kFont, size_pt, bold);
}

// `text` broken at spaces into lines no wider than `width` (pt) in the
// current font.
std::vector<std::string> Wrap(cairo_t* cr, const std::string& text, double width) {
  std::vector<std::string> lines;
  std::string current;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t next = text.find(' ', pos);
    if (next == std::string::npos) next = text.size();
    const std::string word = text.substr(pos, next - pos);
    const std::string trial = current.empty() ? word : current + " " + word;
    if (!current.empty() && TextWidth(cr, trial) > width) {
      lines.push_back(current);
      current = word;
    } else {
      current = trial;
    }
    pos = next + 1;
  }
  if (!current.empty()) lines.push_back(current);
  return lines;
}

enum class Align { kLeft, kCentre, kRight };

double AlignX(Align align) {
  return align == Align::kCentre ? 0.5 : align == Align::kRight ? 1.0 : 0.0;
}

// Text with its baseline at y (or centred vertically on y when `vcentre`).
void Text(cairo_t* cr, double x, double y, const std::string& s,
          Align align = Align::kLeft, bool vcentre = false) {
  if (vcentre) {
    const cairo_text_extents_t e = canvas::TextExtents(cr, s);
    y -= e.y_bearing + 0.5 * e.height;
  }
  canvas::ShowText(cr, x, y, s, AlignX(align));
}

// Text on a white box (for labels drawn over the colour map), centred
// vertically on y.
void BoxedText(cairo_t* cr, double x, double y, const std::string& s, Rgb ink,
               Align align = Align::kCentre) {
  const cairo_text_extents_t e = canvas::TextExtents(cr, s);
  const double left = x - AlignX(align) * e.x_advance;
  const double pad = 1.2;
  cairo_rectangle(cr, left - pad, y - 0.5 * e.height - pad, e.x_advance + 2 * pad,
                  e.height + 2 * pad);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill(cr);
  SetColour(cr, ink);
  cairo_move_to(cr, left, y - (e.y_bearing + 0.5 * e.height));
  cairo_show_text(cr, s.c_str());
}

void Arrow(cairo_t* cr, Vector2d from, Vector2d to, double head_pt) {
  cairo_move_to(cr, from.x(), from.y());
  cairo_line_to(cr, to.x(), to.y());
  cairo_stroke(cr);
  const Vector2d d = (to - from).normalized();
  const Vector2d n(-d.y(), d.x());
  const Vector2d a = to - head_pt * d + 0.45 * head_pt * n;
  const Vector2d b = to - head_pt * d - 0.45 * head_pt * n;
  cairo_move_to(cr, to.x(), to.y());
  cairo_line_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
  cairo_close_path(cr);
  cairo_fill(cr);
}

using canvas::NoDash;
using canvas::Polyline;
using canvas::SetDash;

// ---------------------------------------------------------------- geometry

// Paper rectangle (pt, y down).
struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
};

// World (m, y up) -> paper (pt, y down) at a uniform scale.
struct View {
  Rect area;
  Vector2d world_centre = Vector2d::Zero();
  double pt_per_m = 1.0;
  Vector2d P(const Vector2d& w) const {
    return {area.x + 0.5 * area.w + (w.x() - world_centre.x()) * pt_per_m,
            area.y + 0.5 * area.h - (w.y() - world_centre.y()) * pt_per_m};
  }
  Vector2d P(const Vector3d& w) const { return P(Vector2d(w.head<2>())); }
  // Paper direction of a world yaw.
  static Vector2d Dir(double yaw) { return {std::cos(yaw), -std::sin(yaw)}; }
};

// Rail distance along it (s) -> world position, sampled between s0 and s1.
std::vector<Vector2d> RailPath(const geometry::Rail& rail, double s0, double s1) {
  std::vector<Vector2d> out;
  if (s1 < s0) std::swap(s0, s1);
  out.push_back(rail.PositionAt(s0).head<2>());
  for (double c : rail.cumulative_lengths())
    if (c > s0 && c < s1) out.push_back(rail.PositionAt(c).head<2>());
  out.push_back(rail.PositionAt(s1).head<2>());
  return out;
}

// Everything the pages draw, prepared once.
struct PlanData {
  const geometry::Scene* scene = nullptr;
  const layout::Layout* layout = nullptr;
  std::vector<MountingInstructions> mounts;
  std::optional<ColumnMap> columns;
  int k = 1;
  int n_max = 1;
  size_t points = 0;
  size_t uncovered = 0;
  bool occlusion = false;
  std::vector<double> heights;
  geometry::FovLimits reduced;
  geometry::FovLimits full;
  Eigen::AlignedBox2d extent;
  std::string title;
  PaperSize paper = PaperSize::kA4;
};

Eigen::AlignedBox2d SceneExtent(const geometry::Scene& scene,
                                const layout::Layout& layout) {
  Eigen::AlignedBox2d box = PlanExtent(scene);
  for (const auto& c : layout.cameras) box.extend(Vector2d(c.position.head<2>()));
  if (box.isEmpty()) box.extend(Vector2d::Zero());
  // A degenerate extent (one camera, no rails) still needs a drawing.
  const Vector2d size = box.sizes();
  for (int a = 0; a < 2; ++a)
    if (size[a] < 1.0) {
      box.min()[a] -= 0.5 * (1.0 - size[a]);
      box.max()[a] += 0.5 * (1.0 - size[a]);
    }
  return box;
}

PlanData Prepare(const geometry::Scene& scene, const layout::Layout& layout,
                 const PlanCoverage& coverage, const ExportOptions& options) {
  if (const std::string why = options.validate(); !why.empty())
    throw std::invalid_argument("ExportOptions: " + why);
  PlanData d;
  d.scene = &scene;
  d.layout = &layout;
  d.paper = options.paper;
  d.title = options.title.empty() ? (scene.name.empty() ? std::string("camera layout")
                                                        : scene.name + ": camera layout")
                                  : options.title;
  for (const auto& cam : layout.cameras) d.mounts.push_back(ComputeMounting(scene, cam));
  d.reduced = scene.camera.ReducedFov();
  d.full = scene.camera.FullFov();
  d.k = coverage.k;
  d.points = coverage.roi.size();
  d.uncovered = coverage.uncovered;
  d.occlusion = coverage.occlusion;
  if (!coverage.n.empty() && coverage.roi.is_grid() &&
      coverage.n.size() == coverage.roi.size()) {
    d.columns = MinOverHeights(coverage.roi, coverage.n);
    int top = 0;
    for (int v : d.columns->min_n) top = std::max(top, v);
    d.n_max = std::max({top, d.k, 1});
  }
  d.heights = options.footprint_heights_m;
  if (d.heights.empty()) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (size_t i = 0; i < coverage.roi.size(); ++i) {
      lo = std::min(lo, static_cast<double>(coverage.roi.z[i]));
      hi = std::max(hi, static_cast<double>(coverage.roi.z[i]));
    }
    for (const auto& b : scene.roi.boxes)
      if (coverage.roi.size() == 0)
        lo = std::min(lo, b.min.z()), hi = std::max(hi, b.max.z());
    for (const auto& p : scene.roi.polygons)
      if (coverage.roi.size() == 0)
        lo = std::min(lo, p.z_min), hi = std::max(hi, p.z_max);
    if (std::isfinite(lo)) {
      // Round away float noise (0.7f prints as 0.7000000477).
      lo = std::round(lo * 1e4) / 1e4;
      hi = std::round(hi * 1e4) / 1e4;
      d.heights.push_back(lo);
      if (hi > lo + 1e-6) d.heights.push_back(hi);
    }
  }
  d.extent = SceneExtent(scene, layout);
  return d;
}

// ---------------------------------------------------------------- the plan

struct PlanStyle {
  int highlight = -1;  // camera index drawn prominently; others muted
  bool coverage_map = true;
  bool footprints_all = true;  // footprints of every camera (else only highlight)
  bool camera_labels = true;
  double font = 7.5;     // base font size, pt
  double pad_mm = 11.0;  // room around the extent for marks and names
};

// The plan's View for `area` at scale 1:denominator.
View MakeView(const PlanData& d, Rect area, double denominator) {
  View v;
  v.area = area;
  v.world_centre = d.extent.center();
  v.pt_per_m = 1000.0 / denominator * kPtPerMm;
  return v;
}

// Labels outside the rails and the scale bar need room (pad_mm) around the
// drawing.
double ScaleFor(const PlanData& d, Rect area, double pad_mm) {
  const Vector2d size = d.extent.sizes();
  return PlanScaleDenominator(size.x(), size.y(), area.w / kPtPerMm - 2 * pad_mm,
                              area.h / kPtPerMm - 2 * pad_mm);
}

void DrawColumns(cairo_t* cr, const PlanData& d, const View& v) {
  const ColumnMap& map = *d.columns;
  const double half = 0.5 * map.step_m * v.pt_per_m;
  for (int j = 0; j < map.ny; ++j)
    for (int i = 0; i < map.nx; ++i) {
      const int n = map.at(i, j);
      if (n < 0) continue;
      const Eigen::Vector3d c = HeatMapColour(n, d.k, d.n_max);
      const Vector2d p = v.P(map.center(i, j));
      // A hair wider than the cell so neighbouring cells leave no seams.
      cairo_rectangle(cr, p.x() - half - 0.05, p.y() - half - 0.05, 2 * half + 0.1,
                      2 * half + 0.1);
      cairo_set_source_rgb(cr, c.x(), c.y(), c.z());
      cairo_fill(cr);
    }
}

void DrawRoom(cairo_t* cr, const PlanData& d, const View& v) {
  const geometry::Room& room = d.scene->room;
  cairo_set_line_width(cr, 0.5);
  // Meshes: their vertical faces project to the walls' outlines.
  SetColour(cr, {0.35, 0.35, 0.35});
  for (const auto& mesh : room.meshes)
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3f a = mesh.vertices[t[0]], b = mesh.vertices[t[1]],
                            c = mesh.vertices[t[2]];
      const Eigen::Vector3f n = (b - a).cross(c - a);
      if (n.norm() <= 0.0f || std::abs(n.z()) > 0.3f * n.norm()) continue;
      const Vector2d pa = v.P(Vector2d(a.x(), a.y())), pb = v.P(Vector2d(b.x(), b.y())),
                     pc = v.P(Vector2d(c.x(), c.y()));
      Polyline(cr, {pa, pb, pc}, true);
      cairo_stroke(cr);
    }
  // The room shell: its floor outline is the walls.
  if (room.shell) {
    SetColour(cr, {0.1, 0.1, 0.1});
    cairo_set_line_width(cr, 1.4);
    for (const auto* rings : {&room.shell->floors, &room.shell->holes})
      for (const auto& ring : *rings) {
        std::vector<Vector2d> pts;
        for (const auto& w : ring) pts.push_back(v.P(w));
        Polyline(cr, pts, true);
        cairo_stroke(cr);
      }
  }
  auto solid = [&](const std::vector<Vector2d>& world) {
    std::vector<Vector2d> pts;
    for (const auto& w : world) pts.push_back(v.P(w));
    Polyline(cr, pts, true);
    SetColour(cr, kSolidFill, 0.85);
    cairo_fill_preserve(cr);
    SetColour(cr, {0.2, 0.2, 0.2});
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
  };
  for (const auto& b : room.boxes) solid(b.FloorCorners());
  for (const auto& p : room.prisms) solid(p.xy);
}

void DrawRoi(cairo_t* cr, const PlanData& d, const View& v) {
  const geometry::RoiSpec& roi = d.scene->roi;
  SetColour(cr, kRoiColour);
  cairo_set_line_width(cr, 1.1);
  SetDash(cr, 5.0, 2.5);
  for (const auto& b : roi.boxes) {
    const Vector2d a = v.P(Vector2d(b.min.x(), b.min.y()));
    const Vector2d c = v.P(Vector2d(b.max.x(), b.max.y()));
    cairo_rectangle(cr, a.x(), c.y(), c.x() - a.x(), a.y() - c.y());
    cairo_stroke(cr);
  }
  for (const auto& p : roi.polygons) {
    std::vector<Vector2d> pts;
    for (const auto& w : p.xy) pts.push_back(v.P(w));
    Polyline(cr, pts, true);
    cairo_stroke(cr);
  }
  cairo_set_line_width(cr, 0.6);
  SetDash(cr, 1.5, 1.5);
  for (const auto& e : roi.exclusions) {
    std::vector<Vector2d> pts;
    for (const auto& w : e.FloorCorners()) pts.push_back(v.P(w));
    Polyline(cr, pts, true);
    cairo_stroke(cr);
  }
  NoDash(cr);
}

// Paper boxes for label placement.
struct Box2 {
  double x0, y0, x1, y1;
  bool Overlaps(const Box2& o) const {
    return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
};

// The box of text drawn by Text(..., Align::kCentre, vcentre = true) at q.
Box2 CentredBox(cairo_t* cr, Vector2d q, const std::string& text) {
  const cairo_text_extents_t e = canvas::TextExtents(cr, text);
  return {q.x() - 0.5 * e.x_advance - 1.0, q.y() - 0.5 * e.height - 1.0,
          q.x() + 0.5 * e.x_advance + 1.0, q.y() + 0.5 * e.height + 1.0};
}

// Finds a spot for a label of half size (hw, hh) near `anchor` (paper): at
// growing distance, turning away from `preferred` (a paper direction), the
// first spot inside `area` that overlaps nothing in `taken` wins (the first
// candidate when none is free). The result is the label's centre; its box is
// added to `taken`.
Vector2d PlaceLabel(Vector2d anchor, double hw, double hh, double preferred_angle,
                    const Rect& area, std::vector<Box2>* taken) {
  Vector2d best(0, 0);
  bool have_first = false, found = false;
  for (double radius : {4.5, 7.5, 11.0, 15.0, 20.0}) {
    for (double turn : {0.0, 180.0, 45.0, -45.0, 135.0, -135.0, 90.0, -90.0}) {
      const double a = preferred_angle + geometry::DegToRad(turn);
      const Vector2d dir(std::cos(a), std::sin(a));
      // The label's near edge sits `radius` away whatever its size.
      const Vector2d q =
          anchor + radius * kPtPerMm * dir + Vector2d(dir.x() * hw, dir.y() * hh);
      const Box2 box{q.x() - hw, q.y() - hh, q.x() + hw, q.y() + hh};
      bool free = box.x0 >= area.x && box.x1 <= area.x + area.w && box.y0 >= area.y &&
                  box.y1 <= area.y + area.h;
      for (const Box2& t : *taken) free = free && !box.Overlaps(t);
      if (!have_first) best = q, have_first = true;
      if (free) {
        best = q;
        found = true;
        break;
      }
    }
    if (found) break;
  }
  taken->push_back({best.x() - hw, best.y() - hh, best.x() + hw, best.y() + hh});
  return best;
}

// A label placed by PlaceLabel, on a white box, with a leader line when far.
void PlacedLabel(cairo_t* cr, Vector2d anchor, const std::string& text, Rgb ink,
                 double preferred_angle, const Rect& area, std::vector<Box2>* taken) {
  const cairo_text_extents_t e = canvas::TextExtents(cr, text);
  const Vector2d q = PlaceLabel(anchor, 0.5 * e.x_advance + 1.5, 0.5 * e.height + 1.5,
                                preferred_angle, area, taken);
  if ((q - anchor).norm() > 7.0 * kPtPerMm + 0.5 * e.x_advance) {
    SetColour(cr, ink);
    cairo_set_line_width(cr, 0.4);
    const Vector2d from = anchor + 2.0 * kPtPerMm * (q - anchor).normalized();
    cairo_move_to(cr, from.x(), from.y());
    cairo_line_to(cr, q.x(), q.y());
    cairo_stroke(cr);
  }
  BoxedText(cr, q.x(), q.y(), text, ink);
}

// Draws the rails with their marks and names; returns the boxes of the text
// drawn (camera labels avoid them). Corner names are placed first, outward of
// the corner when there is room (a small closed rail around a pillar has none);
// distance labels are left out where they would overlap.
std::vector<Box2> DrawRails(cairo_t* cr, const PlanData& d, const View& v, double font) {
  std::vector<Box2> taken;
  struct Tick {
    Vector2d at;
    std::string text;
  };
  std::vector<Tick> tick_labels;
  for (const auto& rail : d.scene->rails) {
    std::vector<Vector2d> pts;
    for (const auto& w : rail.vertices()) pts.push_back(v.P(w));
    SetColour(cr, kRailColour);
    cairo_set_line_width(cr, 2.2);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    Polyline(cr, pts, false);
    cairo_stroke(cr);
    // Distance marks on the outer side: 0.5 m short, whole metres long with
    // the distance from V0.
    const double length = rail.length();
    const double step = v.pt_per_m * 0.5 < 4.0 ? 1.0 : 0.5;
    cairo_set_line_width(cr, 0.6);
    for (int i = 0;; ++i) {
      const double s = i * step;
      if (s > length + 1e-9 || (rail.closed() && s > length - 1e-9 && i > 0)) break;
      const bool metre = std::abs(s - std::round(s)) < 1e-9;
      const Vector2d p = v.P(rail.PositionAt(s));
      const Vector2d out = -View::Dir(rail.BaseYawAt(s));
      const double len = (metre ? 2.8 : 1.6) * kPtPerMm;
      SetColour(cr, kRailColour);
      cairo_move_to(cr, p.x(), p.y());
      cairo_line_to(cr, p.x() + len * out.x(), p.y() + len * out.y());
      cairo_stroke(cr);
      if (metre && s > 0.0)
        tick_labels.push_back({p + (len + 2.2 * kPtPerMm) * out, Fmt("%.0f", s)});
    }
    // Vertex names (corners).
    Font(cr, font, true);
    const int vertices =
        static_cast<int>(rail.vertices().size()) - (rail.closed() ? 1 : 0);
    for (int i = 0; i < vertices; ++i) {
      // The last vertex of an open rail is its end: say how long it is.
      const bool end = !rail.closed() && i == vertices - 1;
      const double s = rail.cumulative_lengths()[i];
      const Vector2d p = v.P(rail.vertices()[i]);
      const Vector2d out = -View::Dir(rail.BaseYawAt(s));
      // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on
      // "literal" + std::to_string().
      std::string name = "V";
      name += std::to_string(i);
      if (i == 0 && d.scene->rails.size() > 1) name = rail.id() + " V0";
      if (end) name += Fmt(" (end %.2f)", length);
      const cairo_text_extents_t e = canvas::TextExtents(cr, name);
      const Vector2d q =
          PlaceLabel(p + 2.0 * kPtPerMm * out, 0.5 * e.x_advance + 1.2,
                     0.5 * e.height + 1.2, std::atan2(out.y(), out.x()), v.area, &taken);
      BoxedText(cr, q.x(), q.y(), name, kRailColour);
    }
  }
  Font(cr, font - 0.5);
  SetColour(cr, kInk);
  for (const Tick& t : tick_labels) {
    const Box2 box = CentredBox(cr, t.at, t.text);
    bool free = true;
    for (const Box2& b : taken) free = free && !box.Overlaps(b);
    if (!free) continue;
    Text(cr, t.at.x(), t.at.y(), t.text, Align::kCentre, true);
    taken.push_back(box);
  }
  return taken;
}

void DrawFootprints(cairo_t* cr, const PlanData& d, const View& v, size_t i,
                    double width) {
  const Rgb colour = CameraColour(i);
  const geometry::Pose pose = d.layout->cameras[i].world_T_camera();
  for (size_t h = 0; h < d.heights.size(); ++h) {
    const std::vector<Vector2d> poly = FovFootprint(d.reduced, pose, d.heights[h]);
    if (poly.size() < 3) continue;
    std::vector<Vector2d> pts;
    for (const auto& w : poly) pts.push_back(v.P(w));
    SetColour(cr, colour);
    cairo_set_line_width(cr, width);
    if (h == 0) NoDash(cr);
    if (h == 1) SetDash(cr, 4.0, 2.0);
    if (h == 2) SetDash(cr, 1.0, 1.5);
    Polyline(cr, pts, true);
    cairo_stroke(cr);
  }
  NoDash(cr);
}

void DrawCameraMarker(cairo_t* cr, const PlanData& d, const View& v, size_t i,
                      bool muted) {
  const MountingInstructions& m = d.mounts[i];
  const Rgb colour = muted ? Rgb{0.55, 0.55, 0.55} : CameraColour(i);
  const Vector2d p = v.P(m.position_world);
  const Vector2d dir = View::Dir(m.yaw_world_rad);
  const double r = (muted ? 1.1 : 1.7) * kPtPerMm;
  SetColour(cr, colour);
  cairo_set_line_width(cr, 1.0);
  Arrow(cr, p, p + (r + 5.0 * kPtPerMm) * dir, 2.2 * kPtPerMm);
  cairo_arc(cr, p.x(), p.y(), r, 0, 2 * geometry::kPi);
  cairo_fill_preserve(cr);
  SetColour(cr, kInk);
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);
}

// Camera id labels (cameras often share a corner), beside the viewing arrow.
void DrawCameraLabels(cairo_t* cr, const PlanData& d, const View& v,
                      const PlanStyle& style, const std::vector<size_t>& order,
                      std::vector<Box2>* taken) {
  const double marker = 2.0 * kPtPerMm;
  for (const MountingInstructions& m : d.mounts) {
    const Vector2d p = v.P(m.position_world);
    taken->push_back({p.x() - marker, p.y() - marker, p.x() + marker, p.y() + marker});
  }
  Font(cr, style.font + 0.5, true);
  for (size_t i : order) {
    const MountingInstructions& m = d.mounts[i];
    const bool muted = style.highlight >= 0 && static_cast<int>(i) != style.highlight;
    const Vector2d side = View::Dir(m.yaw_world_rad + geometry::kPi / 2);
    PlacedLabel(cr, v.P(m.position_world), m.camera_id,
                muted ? Rgb{0.45, 0.45, 0.45} : kInk, std::atan2(side.y(), side.x()),
                v.area, taken);
  }
}

void DrawScaleBar(cairo_t* cr, const View& v, double denominator, Vector2d at,
                  double max_length_pt, double font) {
  // Four alternating blocks of a round length, at most max_length_pt in all.
  double unit = 0.1;
  for (double u : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0})
    if (u * v.pt_per_m * 4 <= max_length_pt) unit = u;
  const int blocks = 4;
  const double w = unit * v.pt_per_m;
  const double h = 1.6 * kPtPerMm;
  cairo_set_line_width(cr, 0.5);
  for (int b = 0; b < blocks; ++b) {
    cairo_rectangle(cr, at.x() + b * w, at.y() - h, w, h);
    if (b % 2 == 0)
      SetColour(cr, kInk);
    else
      cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill_preserve(cr);
    SetColour(cr, kInk);
    cairo_stroke(cr);
  }
  Font(cr, font);
  for (int b = 0; b <= blocks; ++b)
    Text(cr, at.x() + b * w, at.y() - h - 2.0,
         Fmt(unit < 1.0 ? "%.1f" : "%.0f", b * unit) + (b == blocks ? " m" : ""),
         Align::kCentre);
  Text(cr, at.x(), at.y() + font + 2.0, Fmt("scale 1:%.0f", denominator));
}

void DrawAxes(cairo_t* cr, Vector2d at, double font) {
  const double len = 7.0 * kPtPerMm;
  SetColour(cr, kInk);
  cairo_set_line_width(cr, 0.9);
  Arrow(cr, at, at + Vector2d(len, 0), 2.0 * kPtPerMm);
  Arrow(cr, at, at + Vector2d(0, -len), 2.0 * kPtPerMm);
  Font(cr, font, true);
  Text(cr, at.x() + len + 1.5, at.y(), "x", Align::kLeft, true);
  Text(cr, at.x() + 2.5, at.y() - len + 2.0, "y (plan north)", Align::kLeft, true);
}

// The plan in `area`; returns the scale denominator used. The bottom strip of
// the area holds the axes and the scale bar.
// Mounting surfaces: their outline (dash-dot) and id at the first corner; a wall
// patch seen from above is a line along the wall.
void DrawSurfaces(cairo_t* cr, const PlanData& d, const View& v, double font,
                  std::vector<Box2>* taken) {
  for (const auto& surface : d.scene->surfaces) {
    std::vector<Vector2d> pts;
    for (const auto& w : surface.CornersWorld()) pts.push_back(v.P(w));
    SetColour(cr, kSurfaceColour);
    cairo_set_line_width(cr, 1.4);
    SetDash(cr, 6.0, 2.0);
    Polyline(cr, pts, true);
    cairo_stroke(cr);
    NoDash(cr);
    Font(cr, font);
    // "ceiling <id>" / "surface <id>", or the id alone when it says so itself.
    const std::string kind =
        surface.kind() == geometry::SurfaceKind::kCeiling ? "ceiling" : "surface";
    const std::string name = surface.id().find(kind) != std::string::npos
                                 ? surface.id()
                                 : kind + " " + surface.id();
    const Vector2d q = pts.front() + Vector2d(4.0, 6.0);
    taken->push_back(CentredBox(cr, q, name));
    BoxedText(cr, q.x(), q.y(), name, kSurfaceColour);
  }
}

double DrawPlan(cairo_t* cr, const PlanData& d, Rect area, const PlanStyle& style) {
  constexpr double kStripMm = 12.0;
  const Rect map{area.x, area.y, area.w, area.h - kStripMm * kPtPerMm};
  const double denominator = ScaleFor(d, map, style.pad_mm);
  const View v = MakeView(d, map, denominator);
  cairo_save(cr);
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_clip(cr);
  if (style.coverage_map && d.columns) DrawColumns(cr, d, v);
  DrawRoom(cr, d, v);
  DrawRoi(cr, d, v);
  std::vector<Box2> taken = DrawRails(cr, d, v, style.font);
  DrawSurfaces(cr, d, v, style.font, &taken);
  {
    // Footprints matter where they cover the ROI: clip them to its shapes (an
    // L-shaped room's bounding box would show them through walls), or to the
    // plan extent for an OctoMap ROI.
    cairo_save(cr);
    std::vector<std::vector<Vector2d>> shapes;
    for (const auto& b : d.scene->roi.boxes)
      shapes.push_back({Vector2d(b.min.x(), b.min.y()), Vector2d(b.max.x(), b.min.y()),
                        Vector2d(b.max.x(), b.max.y()), Vector2d(b.min.x(), b.max.y())});
    for (const auto& p : d.scene->roi.polygons) shapes.push_back(p.xy);
    if (shapes.empty())
      shapes.push_back({d.extent.corner(Eigen::AlignedBox2d::BottomLeft),
                        d.extent.corner(Eigen::AlignedBox2d::BottomRight),
                        d.extent.corner(Eigen::AlignedBox2d::TopRight),
                        d.extent.corner(Eigen::AlignedBox2d::TopLeft)});
    for (auto& shape : shapes) {
      // One orientation for all, so the winding rule gives their union.
      double area = 0.0;
      for (size_t i = 0; i < shape.size(); ++i) {
        const Vector2d& a = shape[i];
        const Vector2d& b = shape[(i + 1) % shape.size()];
        area += a.x() * b.y() - b.x() * a.y();
      }
      if (area < 0) std::reverse(shape.begin(), shape.end());
      std::vector<Vector2d> pts;
      for (const auto& w : shape) pts.push_back(v.P(w));
      Polyline(cr, pts, true);
    }
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    cairo_clip(cr);
    for (size_t i = 0; i < d.mounts.size(); ++i)
      if (style.footprints_all || static_cast<int>(i) == style.highlight)
        DrawFootprints(cr, d, v, i, static_cast<int>(i) == style.highlight ? 1.4 : 0.8);
    cairo_restore(cr);
  }
  std::optional<std::pair<Vector2d, std::string>> aim_label;
  if (style.highlight >= 0) {
    // The distance along the rail from the nearest corner, and the aim point.
    const MountingInstructions& m = d.mounts[style.highlight];
    const geometry::Rail* rail =
        m.rail_id.empty() ? nullptr : d.scene->FindRail(m.rail_id);
    if (rail != nullptr) {
      const double sv = rail->cumulative_lengths()[m.nearest_vertex];
      std::vector<std::vector<Vector3d>> pieces;
      if (rail->closed() && std::abs(m.s_m - sv) > 0.5 * rail->length()) {
        // The short way round wraps through V0: two pieces.
        const double hi = std::max(sv, m.s_m), lo = std::min(sv, m.s_m);
        for (const auto& piece :
             {RailPath(*rail, hi, rail->length()), RailPath(*rail, 0, lo)}) {
          pieces.emplace_back();
          for (const auto& w : piece) pieces.back().push_back({w.x(), w.y(), 0});
        }
      } else {
        pieces.emplace_back();
        for (const auto& w : RailPath(*rail, sv, m.s_m))
          pieces.back().push_back({w.x(), w.y(), 0});
      }
      for (const auto& piece : pieces) {
        std::vector<Vector2d> pts;
        for (const auto& w : piece) pts.push_back(v.P(w));
        SetColour(cr, CameraColour(style.highlight));
        cairo_set_line_width(cr, 4.0);
        Polyline(cr, pts, false);
        cairo_stroke(cr);
      }
    }
    if (m.floor_target_world || m.wall_target_world) {
      // The aim point: on the floor, or on the far wall when the floor target
      // lies beyond the room.
      const bool wall = m.wall_target_world.has_value();
      const Vector2d a = v.P(m.position_world);
      const Vector2d b = v.P(wall ? *m.wall_target_world : *m.floor_target_world);
      SetColour(cr, kInk);
      cairo_set_line_width(cr, 0.7);
      SetDash(cr, 3.0, 1.5);
      cairo_move_to(cr, a.x(), a.y());
      cairo_line_to(cr, b.x(), b.y());
      cairo_stroke(cr);
      NoDash(cr);
      const double c = 2.0 * kPtPerMm;
      cairo_set_line_width(cr, 1.2);
      cairo_move_to(cr, b.x() - c, b.y() - c);
      cairo_line_to(cr, b.x() + c, b.y() + c);
      cairo_move_to(cr, b.x() - c, b.y() + c);
      cairo_line_to(cr, b.x() + c, b.y() - c);
      cairo_stroke(cr);
      taken.push_back({b.x() - c, b.y() - c, b.x() + c, b.y() + c});
      aim_label.emplace(
          b, wall ? Fmt("aim mark on the wall, %.2f m high", m.wall_target_world->z())
                  : std::string("floor target"));
    }
  }
  // Markers (the highlighted one last, on top), then labels (the highlighted
  // camera's and its aim point's first, so they get the best spots).
  std::vector<size_t> order;
  if (style.highlight >= 0) order.push_back(style.highlight);
  for (size_t i = 0; i < d.mounts.size(); ++i)
    if (static_cast<int>(i) != style.highlight) order.push_back(i);
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    DrawCameraMarker(cr, d, v, *it,
                     style.highlight >= 0 && static_cast<int>(*it) != style.highlight);
  if (aim_label) {
    Font(cr, style.font);
    const Vector2d from = v.P(d.mounts[style.highlight].position_world);
    const Vector2d away = aim_label->first - from;
    PlacedLabel(cr, aim_label->first, aim_label->second, kInk,
                std::atan2(away.y(), away.x()), map, &taken);
  }
  if (style.camera_labels) DrawCameraLabels(cr, d, v, style, order, &taken);
  cairo_restore(cr);
  // The strip: axes left, scale bar right.
  const double strip_bottom = area.y + area.h;
  DrawAxes(cr, {area.x + 5.0 * kPtPerMm, strip_bottom - 2.5 * kPtPerMm}, style.font);
  // Right of the axes (about 30 mm), up to 85 mm long, inside the area.
  const double bar_x = area.x + 34.0 * kPtPerMm;
  DrawScaleBar(cr, v, denominator, {bar_x, strip_bottom - 5.0 * kPtPerMm},
               std::min(85.0 * kPtPerMm, area.x + area.w - bar_x - 8.0 * kPtPerMm),
               style.font);
  return denominator;
}

// ---------------------------------------------------------------- plan page

struct Page {
  double w_pt, h_pt;
};

Page PlanPageSize(PaperSize paper) {
  return paper == PaperSize::kA3 ? Page{420.0 * kPtPerMm, 297.0 * kPtPerMm}
                                 : Page{297.0 * kPtPerMm, 210.0 * kPtPerMm};
}
constexpr Page kSheetPage{210.0 * kPtPerMm, 297.0 * kPtPerMm};  // A4 portrait

std::string PaperName(PaperSize paper) { return paper == PaperSize::kA3 ? "A3" : "A4"; }

void DrawLegend(cairo_t* cr, const PlanData& d, Rect r, double denominator) {
  double y = r.y;
  const double font = 7.5;
  const double line = 4.0 * kPtPerMm;
  SetColour(cr, kInk);
  Font(cr, 9.0, true);
  Text(cr, r.x, y += 9.0, "Legend");
  y += 2.0;
  Font(cr, font);
  auto row_line = [&](Rgb c, double width, double on, double off,
                      const std::string& what) {
    y += line;
    SetColour(cr, c);
    cairo_set_line_width(cr, width);
    if (on > 0) SetDash(cr, on, off);
    cairo_move_to(cr, r.x, y - 2.5);
    cairo_line_to(cr, r.x + 9.0 * kPtPerMm, y - 2.5);
    cairo_stroke(cr);
    NoDash(cr);
    SetColour(cr, kInk);
    Text(cr, r.x + 11.0 * kPtPerMm, y, what);
  };
  row_line(kRailColour, 2.2, 0, 0, "mounting rail, marks every 0.5/1 m from V0");
  if (!d.scene->surfaces.empty())
    row_line(kSurfaceColour, 1.4, 6.0, 2.0, "mounting surface (ceiling, wall patch)");
  row_line(kRoiColour, 1.1, 5.0, 2.5, "region of interest (ROI) boundary");
  if (!d.scene->roi.exclusions.empty())
    row_line(kRoiColour, 0.6, 1.5, 1.5, "excluded from the ROI");
  const char* dashes[] = {"solid", "dashed", "dotted"};
  for (size_t h = 0; h < d.heights.size(); ++h)
    row_line(CameraColour(0), 0.8, h == 0 ? 0 : (h == 1 ? 4.0 : 1.0), h == 1 ? 2.0 : 1.5,
             Fmt("reduced-FOV footprint at z = %.2f m", d.heights[h]) + " (" + dashes[h] +
                 ")");
  if (!d.scene->room.empty()) {
    y += line;
    cairo_rectangle(cr, r.x, y - 5.0, 9.0 * kPtPerMm, 4.0);
    SetColour(cr, kSolidFill);
    cairo_fill(cr);
    SetColour(cr, kInk);
    Text(cr, r.x + 11.0 * kPtPerMm, y, "obstacle / room solid");
  }
  y += line;
  SetColour(cr, CameraColour(0));
  cairo_arc(cr, r.x + 1.7 * kPtPerMm, y - 2.5, 1.7 * kPtPerMm, 0, 2 * geometry::kPi);
  cairo_fill(cr);
  cairo_set_line_width(cr, 1.0);
  Arrow(cr, {r.x + 1.7 * kPtPerMm, y - 2.5}, {r.x + 9.0 * kPtPerMm, y - 2.5},
        2.0 * kPtPerMm);
  SetColour(cr, kInk);
  Text(cr, r.x + 11.0 * kPtPerMm, y, "camera and viewing direction (yaw)");

  if (d.columns) {
    y += line + 2.0;
    Font(cr, font, true);
    Text(cr, r.x, y, "Coverage count n (cameras seeing a point),");
    y += font + 1.5;
    Font(cr, font);
    Text(cr, r.x, y,
         std::string("worst height per column, reduced FOV") +
             (d.occlusion ? ", with occlusion" : ""));
    y += 2.0;
    const int n_max = d.n_max;
    const int cells = std::min(n_max + 1, 9);
    const double cw = std::min(8.0 * kPtPerMm, r.w / cells);
    for (int c = 0; c < cells; ++c) {
      const int n = c == cells - 1 ? n_max : c * n_max / (cells - 1);
      const Eigen::Vector3d col = HeatMapColour(n, d.k, n_max);
      cairo_rectangle(cr, r.x + c * cw, y + 1.0, cw, 3.2 * kPtPerMm);
      cairo_set_source_rgb(cr, col.x(), col.y(), col.z());
      cairo_fill(cr);
      SetColour(cr, kInk);
      Text(cr, r.x + (c + 0.5) * cw, y + 3.2 * kPtPerMm + font + 2.0, std::to_string(n),
           Align::kCentre);
    }
    y += 3.2 * kPtPerMm + font + 3.0;
    y += font + 2.0;
    Text(cr, r.x, y,
         (d.k > 1 ? "required k = " + std::to_string(d.k) + "; " : std::string()) +
             "uncovered: " + std::to_string(d.uncovered) + " of " +
             std::to_string(d.points) + " ROI points");
  }

  // The camera table: what an installer looks up first.
  y += line + 3.0;
  Font(cr, 9.0, true);
  Text(cr, r.x, y, "Cameras");
  y += 2.0;
  const double cols[] = {0.0, 13.0, 28.0, 42.0, 55.0, 67.0};  // mm
  const char* heads[] = {"id", "rail", "s (m)", "h (m)", "yaw*", "pitch"};
  Font(cr, 7.0, true);
  y += 3.6 * kPtPerMm;
  const double swatch = 2.4 * kPtPerMm;  // the camera's colour before its id
  for (int c = 0; c < 6; ++c)
    Text(cr, r.x + cols[c] * kPtPerMm + (c == 0 ? swatch + 1.5 : 0.0), y, heads[c]);
  Font(cr, 7.0);
  const double bottom = r.y + r.h - 12.0 * kPtPerMm;
  size_t shown = 0;
  for (const MountingInstructions& m : d.mounts) {
    if (y + 3.4 * kPtPerMm > bottom) break;
    y += 3.4 * kPtPerMm;
    SetColour(cr, CameraColour(shown));
    cairo_rectangle(cr, r.x, y - swatch + 0.3, swatch, swatch);
    cairo_fill(cr);
    SetColour(cr, kInk);
    const bool on_rail = !m.rail_id.empty();
    const bool on_surface = !m.surface_id.empty();
    const std::string cells[] = {
        m.camera_id,
        on_rail ? m.rail_id : (on_surface ? m.surface_id : std::string("free")),
        on_rail      ? Fmt("%.3f", m.s_m)
        : on_surface ? Fmt2("%.2f,%.2f", m.surface_u_m, m.surface_v_m)
                     : std::string("-"),
        Fmt("%.3f", m.height_m),
        on_rail || on_surface ? Deg(m.yaw_from_normal_rad) : Deg(m.yaw_world_rad),
        Deg(m.pitch_rad)};
    for (int c = 0; c < 6; ++c) {
      std::string s = cells[c];
      while (s.size() > 3 &&
             TextWidth(cr, s) > (c < 5 ? (cols[c + 1] - cols[c] - 1.0) : 12.0) * kPtPerMm)
        s.pop_back();
      Text(cr, r.x + cols[c] * kPtPerMm + (c == 0 ? swatch + 1.5 : 0.0), y, s);
    }
    ++shown;
  }
  if (shown < d.mounts.size()) {
    y += 3.4 * kPtPerMm;
    Text(cr, r.x, y,
         "+ " + std::to_string(d.mounts.size() - shown) + " more: see the CSV / sheets");
  }
  y += 3.8 * kPtPerMm;
  Font(cr, 6.5);
  Text(cr, r.x, y, "* yaw from the wall normal, + = counter-clockwise");
  y += 7.5;
  Text(cr, r.x, y, "s: distance along the rail from its start V0");
  if (!d.scene->surfaces.empty()) {
    y += 7.5;
    Text(cr, r.x, y,
         "on a surface: (u, v) surface coordinates, m; yaw from its reference");
  }
  (void)denominator;
}

void DrawPlanPage(cairo_t* cr, const PlanData& d, Page page) {
  const double m = kMarginMm * kPtPerMm;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // Title block.
  SetColour(cr, kInk);
  Font(cr, 14.0, true);
  Text(cr, m, m + 12.0, d.title);
  Font(cr, 8.5);
  std::string sub = std::to_string(d.mounts.size()) + " camera" +
                    (d.mounts.size() == 1 ? "" : "s") + " - " + d.scene->camera.name;
  if (!d.layout->scene.empty()) sub += " - scene " + d.layout->scene;
  if (!d.layout->metadata.method.empty()) sub += " - method " + d.layout->metadata.method;
  Text(cr, m, m + 24.0, sub);
  const double legend_w = 78.0 * kPtPerMm;
  const Rect area{m, m + 30.0, page.w_pt - 2 * m - legend_w - 4.0 * kPtPerMm,
                  page.h_pt - 2 * m - 30.0};
  cairo_set_line_width(cr, 0.5);
  SetColour(cr, {0.6, 0.6, 0.6});
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_stroke(cr);
  PlanStyle style;
  style.font = d.paper == PaperSize::kA3 ? 8.5 : 7.5;
  const double denominator = DrawPlan(cr, d, area, style);
  const Rect legend{page.w_pt - m - legend_w, area.y, legend_w, area.h};
  DrawLegend(cr, d, legend, denominator);
  Font(cr, 6.5);
  SetColour(cr, {0.3, 0.3, 0.3});
  Text(cr, page.w_pt - m, page.h_pt - m + 3.0,
       "Print at 100 % on " + PaperName(d.paper) +
           " landscape: scale 1:" + Fmt("%.0f", denominator) + ". Units: m, degrees.",
       Align::kRight);
}

// ---------------------------------------------------------------- camera sheet

// Side view in the camera's vertical viewing plane: horizontal = distance from
// the wall foot along the viewing direction, vertical = height (m), mapped to
// the drawing rectangle at one scale.
struct SideView {
  Rect r;
  double height = 0.0;  // mounting height, m
  double pitch = 0.0;   // rad, positive down
  double left = -0.6;   // m: room for the height dimension behind the wall
  double far = 1.0;     // m: the width the drawing shows (plus 0.3)
  double top = 1.0;     // m
  double s = 1.0;       // pt per m
  // Camera frame (x, z) in the viewing plane -> (distance, height).
  Vector2d ToPlane(double x, double z) const {
    return Vector2d(x * std::cos(pitch) + z * std::sin(pitch),
                    height - x * std::sin(pitch) + z * std::cos(pitch));
  }
  // The FOV wedge in the viewing plane, near top, far top, far bottom, near bottom.
  std::vector<Vector2d> Wedge(const geometry::FovLimits& f) const {
    const double z0 = f.tan_half_v * f.x_min - f.margin_z;
    const double z1 = f.tan_half_v * f.x_max - f.margin_z;
    return {ToPlane(f.x_min, z0), ToPlane(f.x_max, z1), ToPlane(f.x_max, -z1),
            ToPlane(f.x_min, -z0)};
  }
  Vector2d P(Vector2d w) const {
    return Vector2d(r.x + (w.x() - left) * s, r.y + r.h - w.y() * s);
  }
};

// The extent that shows the full FOV above the floor (and the axis' floor
// target), capped at 1.05 x the depth range and 1 m above the camera.
SideView FitSideView(const PlanData& d, const MountingInstructions& mi, Rect r) {
  SideView v;
  v.r = r;
  v.height = mi.height_m;
  v.pitch = mi.pitch_rad;
  const std::vector<Vector2d> full = v.Wedge(d.full);
  v.far = 1.0;
  v.top = std::max(v.height, 1.0);
  for (const auto& q : full) {
    // The part above the floor decides the width.
    if (q.y() >= 0) v.far = std::max(v.far, q.x());
    v.top = std::max(v.top, q.y());
  }
  if (mi.floor_target_world) v.far = std::max(v.far, mi.floor_target_distance_m);
  // Where the lower edge of the full FOV hits the floor bounds the useful width.
  const Vector2d a = v.ToPlane(0, 0);
  const Vector2d b = full[2];
  if (b.y() < 0)
    v.far = std::max(v.far, a.x() + (b.x() - a.x()) * a.y() / (a.y() - b.y()));
  v.far = std::min(v.far, 1.05 * d.full.x_max);
  v.top = std::min(v.top, v.height + 1.0);
  v.s = std::min(r.w / (v.far + 0.3 - v.left), r.h / (v.top + 0.35));
  return v;
}

void DrawRoiBand(cairo_t* cr, const PlanData& d, const SideView& v) {
  if (d.heights.empty()) return;
  const double lo = d.heights.front(), hi = d.heights.back();
  const Vector2d a = v.P({0, hi}), b = v.P({v.far + 0.3, lo});
  cairo_rectangle(cr, a.x(), a.y(), b.x() - a.x(), b.y() - a.y());
  cairo_set_source_rgba(cr, 0.55, 0.80, 0.55, 0.35);
  cairo_fill(cr);
}

// Full FOV dashed, reduced FOV filled, the lens-to-near-plane edges and the
// optical axis, clipped to above the floor.
void DrawFovWedges(cairo_t* cr, const PlanData& d, size_t i, const SideView& v) {
  const std::vector<Vector2d> reduced = v.Wedge(d.reduced), full = v.Wedge(d.full);
  cairo_save(cr);
  const Vector2d floor_left = v.P({v.left, 0});
  cairo_rectangle(cr, v.r.x, v.r.y, v.r.w, floor_left.y() - v.r.y);
  cairo_clip(cr);
  std::vector<Vector2d> pts;
  for (const auto& q : full) pts.push_back(v.P(q));
  Polyline(cr, pts, true);
  SetColour(cr, {0.3, 0.3, 0.3});
  cairo_set_line_width(cr, 0.6);
  SetDash(cr, 3.0, 2.0);
  cairo_stroke(cr);
  NoDash(cr);
  pts.clear();
  for (const auto& q : reduced) pts.push_back(v.P(q));
  Polyline(cr, pts, true);
  SetColour(cr, CameraColour(i), 0.25);
  cairo_fill_preserve(cr);
  SetColour(cr, CameraColour(i));
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  // The edges from the lens to the near plane (the FOV starts at x_min).
  const Vector2d lens = v.P(v.ToPlane(0, 0));
  SetColour(cr, CameraColour(i), 0.6);
  cairo_set_line_width(cr, 0.5);
  SetDash(cr, 1.0, 1.5);
  for (const auto& q : {reduced[0], reduced[3]}) {
    cairo_move_to(cr, lens.x(), lens.y());
    const Vector2d pq = v.P(q);
    cairo_line_to(cr, pq.x(), pq.y());
    cairo_stroke(cr);
  }
  NoDash(cr);
  // Optical axis.
  SetColour(cr, kInk);
  cairo_set_line_width(cr, 0.8);
  SetDash(cr, 6.0, 2.0);
  const Vector2d axis_end = v.P(v.ToPlane(d.full.x_max, 0));
  cairo_move_to(cr, lens.x(), lens.y());
  cairo_line_to(cr, axis_end.x(), axis_end.y());
  cairo_stroke(cr);
  NoDash(cr);
  cairo_restore(cr);
}

// Floor, wall and the distance marks along the floor.
void DrawFloorAndWall(cairo_t* cr, const MountingInstructions& mi, const SideView& v) {
  SetColour(cr, kInk);
  cairo_set_line_width(cr, 1.4);
  const Vector2d f0 = v.P({v.left, 0}), f1 = v.P({v.far + 0.3, 0});
  cairo_move_to(cr, f0.x(), f0.y());
  cairo_line_to(cr, f1.x(), f1.y());
  cairo_stroke(cr);
  const Vector2d w0 = v.P({0, 0}), w1 = v.P({0, v.top + 0.3});
  cairo_set_line_width(cr, 2.0);
  SetColour(cr, {0.4, 0.4, 0.4});
  cairo_move_to(cr, w0.x() - 1.0, w0.y());
  cairo_line_to(cr, w1.x() - 1.0, w1.y());
  cairo_stroke(cr);
  Font(cr, 7.0);
  SetColour(cr, kInk);
  cairo_set_line_width(cr, 0.5);
  for (int k = 0; k <= static_cast<int>(v.far + 0.3); ++k) {
    const Vector2d q = v.P({static_cast<double>(k), 0});
    cairo_move_to(cr, q.x(), q.y());
    cairo_line_to(cr, q.x(), q.y() + 3.0);
    cairo_stroke(cr);
    Text(cr, q.x(), q.y() + 11.0,
         std::to_string(k) + (k == 0 ? (mi.rail_id.empty() ? "" : " (wall)") : " m"),
         Align::kCentre);
  }
}

// Camera body: a small box along the axis at the lens.
void DrawCameraBody(cairo_t* cr, size_t i, const SideView& v, Vector2d lens) {
  cairo_save(cr);
  cairo_translate(cr, lens.x(), lens.y());
  cairo_rotate(cr, v.pitch);
  cairo_rectangle(cr, -0.12 * v.s, -0.035 * v.s, 0.12 * v.s, 0.07 * v.s);
  SetColour(cr, CameraColour(i));
  cairo_fill_preserve(cr);
  SetColour(cr, kInk);
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);
  cairo_restore(cr);
}

// Height dimension left of the wall.
void DrawHeightDimension(cairo_t* cr, const SideView& v) {
  const Vector2d h0 = v.P({-0.35, 0}), h1 = v.P({-0.35, v.height});
  cairo_set_line_width(cr, 0.6);
  Arrow(cr, {h0.x(), (h0.y() + h1.y()) / 2}, h1, 4.0);
  Arrow(cr, {h0.x(), (h0.y() + h1.y()) / 2}, h0, 4.0);
  Font(cr, 8.0, true);
  cairo_save(cr);
  cairo_translate(cr, h0.x() - 3.0, (h0.y() + h1.y()) / 2);
  cairo_rotate(cr, -geometry::kPi / 2);
  Text(cr, 0, 0, Fmt("height %.3f m", v.height), Align::kCentre);
  cairo_restore(cr);
}

// Pitch arc from the horizontal down to the axis.
void DrawPitchArc(cairo_t* cr, const SideView& v, Vector2d lens) {
  const double p = v.pitch;
  const double arc_r = 0.55 * v.s;
  SetColour(cr, kInk);
  cairo_set_line_width(cr, 0.6);
  SetDash(cr, 2.0, 1.5);
  cairo_move_to(cr, lens.x(), lens.y());
  cairo_line_to(cr, lens.x() + arc_r * 1.25, lens.y());
  cairo_stroke(cr);
  NoDash(cr);
  if (p > 0)
    cairo_arc(cr, lens.x(), lens.y(), arc_r, 0.0, p);
  else
    cairo_arc_negative(cr, lens.x(), lens.y(), arc_r, 0.0, p);
  cairo_stroke(cr);
  Font(cr, 8.0, true);
  BoxedText(cr, lens.x() + arc_r * std::cos(0.5 * p) + 3.0,
            lens.y() + arc_r * std::sin(0.5 * p) + 2.0,
            "pitch " + Deg(std::abs(p)) + (p >= 0 ? " down" : " up"), kInk, Align::kLeft);
}

// Where the optical axis meets the floor: a cross, or an arrow to the right
// edge when that is beyond the drawing.
void DrawFloorTarget(cairo_t* cr, const MountingInstructions& mi, const SideView& v) {
  if (!mi.floor_target_world) return;
  const std::string label =
      Fmt("axis hits the floor %.2f m from the wall", mi.floor_target_distance_m);
  if (mi.floor_target_distance_m > v.far + 0.3) {
    const Vector2d a = v.P({v.far - 0.9, 0.12}), b = v.P({v.far + 0.25, 0.12});
    cairo_set_line_width(cr, 0.8);
    Arrow(cr, a, b, 5.0);
    Font(cr, 7.5);
    BoxedText(cr, b.x(), b.y() - 10.0, label, kInk, Align::kRight);
    return;
  }
  const Vector2d t = v.P({mi.floor_target_distance_m, 0});
  cairo_set_line_width(cr, 1.2);
  cairo_move_to(cr, t.x() - 4, t.y() - 4);
  cairo_line_to(cr, t.x() + 4, t.y() + 4);
  cairo_move_to(cr, t.x() - 4, t.y() + 4);
  cairo_line_to(cr, t.x() + 4, t.y() - 4);
  cairo_stroke(cr);
  Font(cr, 7.5);
  BoxedText(cr, t.x(), t.y() - 10.0, label, kInk);
}

// Caption under the drawing, wrapped to its width; returns the y below it.
double DrawSideCaption(cairo_t* cr, const PlanData& d, Rect r) {
  Font(cr, 7.0);
  SetColour(cr, {0.25, 0.25, 0.25});
  const std::string caption =
      "Section along the viewing direction, equal scales. Filled: reduced FOV (what the "
      "plan relies on); dashed: full FOV; green band: ROI heights " +
      Fmt2("%.2f-%.2f m.", d.heights.empty() ? 0.0 : d.heights.front(),
           d.heights.empty() ? 0.0 : d.heights.back());
  double y = r.y + r.h + 20.0;
  for (const std::string& line : Wrap(cr, caption, r.w)) {
    Text(cr, r.x, y, line);
    y += 9.0;
  }
  return y;
}

// The side view of camera i in `r`; returns the y (pt) below its caption.
double DrawSideView(cairo_t* cr, const PlanData& d, size_t i, Rect r) {
  const MountingInstructions& mi = d.mounts[i];
  const SideView v = FitSideView(d, mi, r);
  const Vector2d lens = v.P(v.ToPlane(0, 0));
  cairo_save(cr);
  cairo_rectangle(cr, r.x, r.y, r.w, r.h);
  cairo_clip(cr);
  DrawRoiBand(cr, d, v);
  DrawFovWedges(cr, d, i, v);
  DrawFloorAndWall(cr, mi, v);
  DrawCameraBody(cr, i, v, lens);
  DrawHeightDimension(cr, v);
  DrawPitchArc(cr, v, lens);
  DrawFloorTarget(cr, mi, v);
  cairo_restore(cr);
  return DrawSideCaption(cr, d, r);
}

std::vector<std::string> MountingLines(const PlanData& d, size_t i) {
  const MountingInstructions& m = d.mounts[i];
  std::vector<std::string> lines;
  const geometry::Tolerances& t = m.tolerances;
  if (!m.rail_id.empty()) {
    const geometry::Rail* rail = d.scene->FindRail(m.rail_id);
    const Vector3d& v0 = rail->vertices().front();
    lines.push_back("Rail \"" + m.rail_id + "\": " + Fmt("%.3f m", m.s_m) +
                    " along the rail from its start V0 " +
                    Fmt2("(%.3f, %.3f)", v0.x(), v0.y()) + ".");
    const int nv = m.nearest_vertex;
    const int vertices =
        static_cast<int>(rail->vertices().size()) - (rail->closed() ? 1 : 0);
    const int next = m.towards_end
                         ? (nv + 1 < vertices ? nv + 1 : (rail->closed() ? 0 : -1))
                         : (nv > 0 ? nv - 1 : (rail->closed() ? vertices - 1 : -1));
    std::string towards = next >= 0 ? " towards V" + std::to_string(next) : "";
    lines.push_back(
        "Nearest corner V" + std::to_string(nv) +
        Fmt2(" (%.3f, %.3f): ", m.nearest_vertex_world.x(), m.nearest_vertex_world.y()) +
        (m.from_nearest_vertex_m < 5e-4
             ? std::string("at the corner.")
             : Fmt("%.3f m", m.from_nearest_vertex_m) + " from it" + towards + "."));
  } else if (!m.surface_id.empty()) {
    const geometry::Surface* surface = d.scene->FindSurface(m.surface_id);
    const bool ceiling = surface && surface->kind() == geometry::SurfaceKind::kCeiling;
    lines.push_back(
        std::string(ceiling ? "Ceiling" : "Surface") + " \"" + m.surface_id + "\": " +
        Fmt2("surface coordinates u %.3f m, v %.3f m", m.surface_u_m, m.surface_v_m) +
        (ceiling ? std::string(" (world x and y).")
                 : std::string(" (u along its first edge from its first corner, v "
                               "across).")));
  } else {
    lines.push_back("Free-standing camera (no rail).");
  }
  lines.push_back(Fmt("Height: %.3f m above the floor (lens centre).", m.height_m));
  lines.push_back(
      "Position (world): " +
      Fmt2("x %.3f m, y %.3f m, ", m.position_world.x(), m.position_world.y()) +
      Fmt("z %.3f m.", m.position_world.z()));
  if (!m.surface_id.empty()) {
    lines.push_back(Fmt("Yaw: %.1f\u00b0 from the surface's reference direction",
                        RadToDeg(m.yaw_from_normal_rad)) +
                    Fmt(" (world yaw %.1f\u00b0), counter-clockwise seen from above.",
                        RadToDeg(m.yaw_world_rad)));
  } else if (!m.rail_id.empty()) {
    const double y = RadToDeg(m.yaw_from_normal_rad);
    lines.push_back(
        "Yaw: " +
        (std::abs(y) < 0.05
             ? std::string("straight out from the wall (along its normal)")
             : Fmt("%.1f\u00b0 ", std::abs(y)) +
                   (y > 0 ? "counter-clockwise (left)" : "clockwise (right)") +
                   " from the wall normal, seen from above") +
        Fmt(" [world yaw %.1f\u00b0].", RadToDeg(m.yaw_world_rad)));
  } else {
    lines.push_back(Fmt("Yaw: %.1f\u00b0 from the world x axis, counter-clockwise.",
                        RadToDeg(m.yaw_world_rad)));
  }
  if (m.floor_target_world) {
    std::string aim =
        "Aim: the optical axis hits the floor at " +
        Fmt2("(%.3f, %.3f)", m.floor_target_world->x(), m.floor_target_world->y()) +
        Fmt(", %.3f m from the wall foot", m.floor_target_distance_m) +
        " (the floor point below the camera)";
    if (m.wall_target_world)
      aim += "; that is beyond the room: aim at the far wall instead, at " +
             Fmt2("(%.3f, %.3f)", m.wall_target_world->x(), m.wall_target_world->y()) +
             Fmt(", %.3f m above the floor", m.wall_target_world->z());
    lines.push_back(aim + ".");
  } else if (m.wall_target_world) {
    lines.push_back(
        "Aim: the optical axis meets the far wall at " +
        Fmt2("(%.3f, %.3f)", m.wall_target_world->x(), m.wall_target_world->y()) +
        Fmt(", %.3f m above the floor.", m.wall_target_world->z()));
  } else {
    lines.push_back("Aim: the optical axis does not reach the floor (level or upward).");
  }
  lines.push_back("Pitch: " + Deg(std::abs(m.pitch_rad)) +
                  (m.pitch_rad >= 0 ? " down" : " up") + " from the horizontal.");
  lines.push_back("Roll: " + Deg(m.roll_rad) +
                  (std::abs(m.roll_rad) < 1e-4 ? " (image level)." : "."));
  lines.push_back("Tolerances: yaw and pitch \u00b1" + Deg(t.angle_rad) +
                  ", roll \u00b1" + Deg(t.angle_rad + t.roll_rad) +
                  Fmt(", position \u00b1%.0f mm", t.translation_m * 1000.0) +
                  " (distance from the planned point).");
  return lines;
}

void DrawCameraSheet(cairo_t* cr, const PlanData& d, size_t i, int page_no, int pages) {
  const Page page = kSheetPage;
  const double m = kMarginMm * kPtPerMm;
  const MountingInstructions& mi = d.mounts[i];
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // Header with the camera's colour.
  SetColour(cr, CameraColour(i));
  cairo_rectangle(cr, m, m, 6.0 * kPtPerMm, 9.0 * kPtPerMm);
  cairo_fill(cr);
  SetColour(cr, kInk);
  Font(cr, 18.0, true);
  Text(cr, m + 9.0 * kPtPerMm, m + 8.0 * kPtPerMm, "Camera " + mi.camera_id);
  Font(cr, 8.5);
  Text(cr, page.w_pt - m, m + 4.0 * kPtPerMm,
       "sheet " + std::to_string(page_no) + " of " + std::to_string(pages),
       Align::kRight);
  Text(cr, page.w_pt - m, m + 8.0 * kPtPerMm, d.title, Align::kRight);
  cairo_set_line_width(cr, 0.8);
  cairo_move_to(cr, m, m + 11.0 * kPtPerMm);
  cairo_line_to(cr, page.w_pt - m, m + 11.0 * kPtPerMm);
  cairo_stroke(cr);

  // Instructions, full width.
  double y = m + 19.0 * kPtPerMm;
  Font(cr, 11.0, true);
  Text(cr, m, y, "Mounting instructions");
  const std::vector<std::string> lines = MountingLines(d, i);
  const double width = page.w_pt - 2 * m - 6.0 * kPtPerMm;
  for (size_t l = 0; l < lines.size(); ++l) {
    Font(cr, 9.5);
    const std::vector<std::string> wrapped = Wrap(cr, lines[l], width);
    y += 5.6 * kPtPerMm;
    Font(cr, 9.5, true);
    Text(cr, m, y, std::to_string(l + 1) + ".");
    Font(cr, 9.5);
    for (size_t w = 0; w < wrapped.size(); ++w) {
      if (w > 0) y += 4.2 * kPtPerMm;
      Text(cr, m + 6.0 * kPtPerMm, y, wrapped[w]);
    }
  }

  // Two columns below: side view and the record to fill in on the left, the
  // key plan (as tall as the rest of the page) on the right.
  const double top = y + 9.0 * kPtPerMm;
  const double gap = 5.0 * kPtPerMm;
  const double left_w = 84.0 * kPtPerMm;
  const double right_x = m + left_w + gap;
  const double right_w = page.w_pt - m - right_x;
  const double bottom = page.h_pt - m;

  Font(cr, 11.0, true);
  SetColour(cr, kInk);
  Text(cr, m, top, "Side view");
  const Rect side{m, top + 3.0 * kPtPerMm, left_w, 58.0 * kPtPerMm};
  double ly = DrawSideView(cr, d, i, side) + 8.0 * kPtPerMm;

  // As-installed record for the installer to fill in.
  Font(cr, 11.0, true);
  SetColour(cr, kInk);
  Text(cr, m, ly, "Installed (fill in)");
  Font(cr, 8.5);
  const bool on_surface = !d.mounts[i].surface_id.empty();
  const char* fields[] = {
      on_surface ? "u, v on the surface (m)" : "s along the rail (m)",
      "height (m)",
      on_surface ? "yaw from the reference (\u00b0)" : "yaw from the wall (\u00b0)",
      "pitch (\u00b0)",
      "roll (\u00b0)",
      "date / initials"};
  cairo_set_line_width(cr, 0.5);
  for (const char* f : fields) {
    ly += 8.0 * kPtPerMm;
    if (ly > bottom) break;
    Text(cr, m, ly, f);
    cairo_move_to(cr, m + 38.0 * kPtPerMm, ly + 0.5);
    cairo_line_to(cr, m + left_w, ly + 0.5);
    cairo_stroke(cr);
  }

  // Key plan.
  Font(cr, 11.0, true);
  Text(cr, right_x, top, "Where (top view)");
  Font(cr, 7.0);
  SetColour(cr, {0.25, 0.25, 0.25});
  const std::vector<std::string> note = Wrap(
      cr,
      "Thick: the distance along the rail from the nearest corner. x: the aim point. "
      "Lines: this camera's reduced-FOV footprints at the ROI heights.",
      right_w);
  const double note_h = 9.0 * note.size() + 2.0;
  const Rect plan{right_x, top + 3.0 * kPtPerMm, right_w,
                  bottom - note_h - (top + 3.0 * kPtPerMm)};
  double ny = plan.y + plan.h + 9.0;
  for (const std::string& line : note) {
    Text(cr, right_x, ny, line);
    ny += 9.0;
  }
  cairo_set_line_width(cr, 0.5);
  SetColour(cr, {0.6, 0.6, 0.6});
  cairo_rectangle(cr, plan.x, plan.y, plan.w, plan.h);
  cairo_stroke(cr);
  PlanStyle style;
  style.highlight = static_cast<int>(i);
  style.coverage_map = false;
  style.footprints_all = false;
  style.camera_labels = true;
  style.pad_mm = 8.0;
  DrawPlan(cr, d, plan, style);
}

}  // namespace

std::string ExportOptions::validate() const {
  if (footprint_heights_m.size() > 3)
    return "at most 3 footprint heights (got " +
           std::to_string(footprint_heights_m.size()) + ")";
  for (double h : footprint_heights_m)
    if (!std::isfinite(h)) return "footprint heights must be finite";
  return {};
}

double PlanScaleDenominator(double extent_x_m, double extent_y_m, double width_mm,
                            double height_mm) {
  const double need = std::max(extent_x_m * 1000.0 / std::max(width_mm, 1e-6),
                               extent_y_m * 1000.0 / std::max(height_mm, 1e-6));
  for (double decade = 10.0;; decade *= 10.0)
    for (double f : {1.0, 2.0, 2.5, 5.0, 7.5})
      if (f * decade >= need - 1e-9) return f * decade;
}

std::vector<Vector2d> FovFootprint(const geometry::FovLimits& fov,
                                   const geometry::Pose& world_T_camera,
                                   double height_m) {
  // Half-spaces n . p_camera <= c of the frustum (fov.hpp), moved to the world:
  // (R n) . p_world <= c + (R n) . O; in the plane z = h they are half-planes.
  const Eigen::Matrix3d r = world_T_camera.linear();
  const Vector3d o = world_T_camera.translation();
  const std::array<std::pair<Vector3d, double>, 6> planes = {{
      {Vector3d(-1, 0, 0), -fov.x_min},
      {Vector3d(1, 0, 0), fov.x_max},
      {Vector3d(-fov.tan_half_h, 1, 0), -fov.margin_y},
      {Vector3d(-fov.tan_half_h, -1, 0), -fov.margin_y},
      {Vector3d(-fov.tan_half_v, 0, 1), -fov.margin_z},
      {Vector3d(-fov.tan_half_v, 0, -1), -fov.margin_z},
  }};
  const double big = 2.0 * fov.x_max + 1.0;
  std::vector<Vector2d> poly = {
      o.head<2>() + Vector2d(-big, -big), o.head<2>() + Vector2d(big, -big),
      o.head<2>() + Vector2d(big, big), o.head<2>() + Vector2d(-big, big)};
  for (const auto& [n_camera, c] : planes) {
    const Vector3d n = r * n_camera;
    const double limit = c + n.dot(o) - n.z() * height_m;
    auto f = [&](const Vector2d& q) { return n.x() * q.x() + n.y() * q.y() - limit; };
    std::vector<Vector2d> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vector2d& a = poly[i];
      const Vector2d& b = poly[(i + 1) % poly.size()];
      const double fa = f(a), fb = f(b);
      if (fa <= 0) out.push_back(a);
      if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0))
        out.push_back(a + fa / (fa - fb) * (b - a));
    }
    poly = std::move(out);
    if (poly.size() < 3) return {};
  }
  return poly;
}

PlanCoverage ComputePlanCoverage(const geometry::Scene& scene,
                                 const layout::Layout& layout, bool occlusion) {
  // The same evaluation as `vantage check`, so the plan shows the same numbers.
  EvaluateOptions options;
  options.occlusion = occlusion;
  Evaluation evaluation = EvaluateLayout(scene, layout, options);
  PlanCoverage out;
  out.roi = std::move(evaluation.roi);
  out.k = evaluation.report.k;
  out.occlusion = evaluation.occlusion_used;
  out.n = std::move(evaluation.report.n);
  out.uncovered = evaluation.report.points - evaluation.report.k_covered;
  return out;
}

std::string RenderPlanSvg(const geometry::Scene& scene, const layout::Layout& layout,
                          const PlanCoverage& coverage, const ExportOptions& options) {
  const PlanData d = Prepare(scene, layout, coverage, options);
  const Page page = PlanPageSize(options.paper);
  canvas::Canvas svg(canvas::Format::kSvg, page.w_pt, page.h_pt);
  cairo_svg_surface_restrict_to_version(svg.surface(), CAIRO_SVG_VERSION_1_1);
  // Width and height in pt, so the file prints at its physical size.
  cairo_svg_surface_set_document_unit(svg.surface(), CAIRO_SVG_UNIT_PT);
  DrawPlanPage(svg.cr(), d, page);
  return svg.Finish("SVG plan");
}

std::string RenderInstallerPdf(const geometry::Scene& scene, const layout::Layout& layout,
                               const PlanCoverage& coverage,
                               const ExportOptions& options) {
  const PlanData d = Prepare(scene, layout, coverage, options);
  const Page page = PlanPageSize(options.paper);
  canvas::Canvas pdf(canvas::Format::kPdf, page.w_pt, page.h_pt);
  cairo_pdf_surface_set_metadata(pdf.surface(), CAIRO_PDF_METADATA_TITLE,
                                 (d.title + " - installer pack").c_str());
  cairo_pdf_surface_set_metadata(pdf.surface(), CAIRO_PDF_METADATA_CREATOR,
                                 "vantage export");
  cairo_t* cr = pdf.cr();
  DrawPlanPage(cr, d, page);
  cairo_show_page(cr);
  const int pages = static_cast<int>(d.mounts.size()) + 1;
  for (size_t i = 0; i < d.mounts.size(); ++i) {
    cairo_pdf_surface_set_size(pdf.surface(), kSheetPage.w_pt, kSheetPage.h_pt);
    DrawCameraSheet(cr, d, i, static_cast<int>(i) + 2, pages);
    cairo_show_page(cr);
  }
  return pdf.Finish("PDF installer pack");
}

void ExportLayout(const geometry::Scene& scene, const layout::Layout& layout,
                  ExportFormat format, const std::string& path,
                  const ExportOptions& options) {
  if (const std::string why = options.validate(); !why.empty())
    throw std::invalid_argument("ExportOptions: " + why);
  std::string bytes;
  switch (format) {
    case ExportFormat::kJson:
      bytes = layout::ToJson(layout);
      break;
    case ExportFormat::kCsv:
      bytes = ExportCsv(scene, layout);
      break;
    case ExportFormat::kSvg:
    case ExportFormat::kPdf: {
      PlanCoverage cov;
      if (options.coverage_map) {
        cov = ComputePlanCoverage(scene, layout, options.occlusion);
      } else {
        cov.roi = coverage::SampleRoi(scene);
        cov.k = std::max(1, scene.requirements.k);
      }
      bytes = format == ExportFormat::kSvg
                  ? RenderPlanSvg(scene, layout, cov, options)
                  : RenderInstallerPdf(scene, layout, cov, options);
      break;
    }
    case ExportFormat::kHtml: {
      HtmlViewOptions html;
      html.title = options.title;
      html.layout_name = options.layout_name;
      bytes = RenderHtmlView(scene, layout,
                             options.coverage_map
                                 ? ComputeViewCoverage(scene, layout, options.occlusion)
                                 : PointsWithoutCoverage(scene),
                             html);
      break;
    }
  }
  layout::WriteFileAtomically(path, bytes);
}

}  // namespace vantage::report
