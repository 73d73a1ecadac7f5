// Scene file (YAML, docs/scene-format.md) -> Scene, validating as it goes. Every
// problem is reported once, at the first place it is found, as
// `file:line: field.path: what is wrong (got X)`.

#include "vantage/geometry/scene_io.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mesh_io_detail.hpp"
#include "points_io.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/detail/yaml_reader.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/limits.hpp"

namespace vantage::geometry {
namespace {

namespace fs = std::filesystem;

constexpr int kFormatVersion = 1;
// Default triangle budget of a room mesh (`max_triangles`): larger scans are
// decimated, which keeps the ray-casting BVH and the exports small.
constexpr size_t kDefaultMaxMeshTriangles = 200000;

using detail::Map;
using detail::Num;
using detail::Quoted;
using detail::Source;
using detail::Value;

std::string Resolve(const Source& source, const std::string& file) {
  fs::path p(file);
  if (p.is_relative()) p = fs::path(source.base_dir) / p;
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  return (ec ? p : abs).lexically_normal().string();
}

// A file named by `v` that must exist; returns its resolved path.
std::string ExistingFile(const Value& v) {
  const std::string given = v.String();
  const std::string path = Resolve(*v.source(), given);
  std::error_code ec;
  if (!fs::exists(path, ec)) v.Fail("file not found (got " + Quoted(given) + ")");
  if (!fs::is_regular_file(path, ec))
    v.Fail("not a regular file (got " + Quoted(given) + ")");
  return path;
}

double SignedArea(const std::vector<Eigen::Vector2d>& xy) {
  double a = 0.0;
  for (size_t i = 0, n = xy.size(); i < n; ++i)
    a += xy[i].x() * xy[(i + 1) % n].y() - xy[(i + 1) % n].x() * xy[i].y();
  return 0.5 * a;
}

// A simple floor-plan polygon with >= 3 vertices and non-zero area.
std::vector<Eigen::Vector2d> ParsePolygon(const Value& v) {
  const std::vector<Value> items = v.List();
  if (items.size() < 3) v.FailGot("a polygon needs at least 3 vertices");
  std::vector<Eigen::Vector2d> xy;
  for (const Value& item : items) xy.push_back(item.Vec2());
  // Polygons are implicitly closed; a repeated first vertex at the end is allowed.
  if (xy.size() > 3 && xy.front() == xy.back()) xy.pop_back();
  if (!detail::IsSimplePolygon(xy))
    v.Fail("the polygon is not simple: edges cross, touch or repeat a vertex (got " +
           std::to_string(xy.size()) + " vertices)");
  if (std::abs(SignedArea(xy)) <= 0.0) v.Fail("the polygon has zero area");
  return xy;
}

// Room-style box: {name, center + size | min + max, yaw_deg}.
Box ParseBox(const Value& v, const std::string& default_name) {
  const Map m(v, {"name", "center", "size", "min", "max", "yaw_deg"});
  Box box;
  box.name = m.Has("name") ? m.Need("name").String() : default_name;
  const bool by_center = m.Has("center") || m.Has("size");
  const bool by_corners = m.Has("min") || m.Has("max");
  if (by_center && by_corners)
    v.Fail("give either center and size, or min and max, not both");
  if (by_center) {
    box.center = m.Need("center").Vec3();
    const Value size = m.Need("size");
    const Eigen::Vector3d s = size.Vec3();
    if (!(s.array() > 0.0).all())
      size.Fail("every size must be > 0 (got [" + Num(s.x()) + ", " + Num(s.y()) + ", " +
                Num(s.z()) + "])");
    box.half_extents = 0.5 * s;
  } else if (by_corners) {
    const Eigen::Vector3d lo = m.Need("min").Vec3();
    const Value max = m.Need("max");
    const Eigen::Vector3d hi = max.Vec3();
    for (int c = 0; c < 3; ++c)
      if (!(hi[c] > lo[c]))
        max.Fail(std::string("max.") + "xyz"[c] + " must exceed min." + "xyz"[c] +
                 " (got " + Num(hi[c]) + " <= " + Num(lo[c]) + ")");
    box.center = 0.5 * (lo + hi);
    box.half_extents = 0.5 * (hi - lo);
  } else {
    v.Fail("a box needs center and size, or min and max");
  }
  if (auto yaw = m.Get("yaw_deg")) box.yaw = DegToRad(yaw->Number());
  return box;
}

// `a` lies in `b`'s interior (their boundaries do not meet): true when a
// vertex of `a` does.
bool PolygonInside(const std::vector<Eigen::Vector2d>& a,
                   const std::vector<Eigen::Vector2d>& b) {
  return !detail::BoundariesMeet(a, b) && InPolygonXy(b, a.front(), 0.0);
}

// `room.shell`: floor polygon(s), holes, ceiling height (shell.hpp).
RoomShell ParseShell(const Value& v) {
  const Map m(v, {"floor", "holes", "ceiling"});
  RoomShell shell;
  const Value floor = m.Need("floor");
  const std::vector<Value> items = floor.List();
  // One polygon [[x, y], ...] or several [[[x, y], ...], ...].
  const bool several = !items.empty() && items[0].node().IsSequence() &&
                       items[0].node().size() > 0 && items[0].node()[0].IsSequence();
  std::vector<Value> floor_values = several ? items : std::vector<Value>{floor};
  for (const Value& f : floor_values) {
    shell.floors.push_back(ParsePolygon(f));
    for (size_t j = 0; j + 1 < shell.floors.size(); ++j) {
      const auto &a = shell.floors[j], &b = shell.floors.back();
      if (detail::BoundariesMeet(a, b) || PolygonInside(a, b) || PolygonInside(b, a))
        f.Fail("floor polygons overlap or touch: polygon " +
               std::to_string(shell.floors.size() - 1) + " meets polygon " +
               std::to_string(j) + " (got " + std::to_string(b.size()) + " vertices)");
    }
  }
  if (auto holes = m.Get("holes")) {
    for (const Value& h : holes->List()) {
      std::vector<Eigen::Vector2d> hole = ParsePolygon(h);
      if (std::none_of(shell.floors.begin(), shell.floors.end(),
                       [&](const auto& f) { return PolygonInside(hole, f); }))
        h.Fail(
            "a hole must lie inside a floor polygon without touching its edges (got "
            "first vertex [" +
            Num(hole[0].x()) + ", " + Num(hole[0].y()) + "])");
      for (const auto& other : shell.holes)
        if (detail::BoundariesMeet(hole, other) || PolygonInside(hole, other) ||
            PolygonInside(other, hole))
          h.Fail("holes overlap or touch (got first vertex [" + Num(hole[0].x()) + ", " +
                 Num(hole[0].y()) + "])");
      shell.holes.push_back(std::move(hole));
    }
  }
  shell.ceiling_m = m.Need("ceiling").Positive();
  return shell;
}

Room ParseRoom(const Value& v) {
  const Map m(v, {"boxes", "prisms", "meshes", "shell"});
  Room room;
  if (auto shell = m.Get("shell")) room.shell = ParseShell(*shell);
  if (auto boxes = m.Get("boxes")) {
    for (const Value& b : boxes->List()) room.boxes.push_back(ParseBox(b, b.path()));
  }
  if (auto prisms = m.Get("prisms")) {
    for (const Value& p : prisms->List()) {
      const Map pm(p, {"name", "xy", "z"});
      ExtrudedPolygon prism;
      prism.name = pm.Has("name") ? pm.Need("name").String() : p.path();
      prism.xy = ParsePolygon(pm.Need("xy"));
      std::tie(prism.z_min, prism.z_max) = pm.Need("z").Range(/*strict=*/true);
      room.prisms.push_back(std::move(prism));
    }
  }
  if (auto meshes = m.Get("meshes")) {
    for (const Value& item : meshes->List()) {
      const Map mm(item, {"name", "file", "up", "unit", "scale", "translate", "yaw_deg",
                          "max_triangles"});
      const Value file = mm.Need("file");
      const std::string path = ExistingFile(file);
      TriangleMesh mesh;
      try {
        mesh = LoadMesh(path);
      } catch (const InputError& e) {
        file.Fail(e.what());
      }
      // Scans come y-up and in millimetres as often as z-up in metres: the file's
      // axes and unit are stated, and converted first (a y-up file's -z is +y).
      double unit = 1.0;  // metres per file unit
      if (auto u = mm.Get("unit")) {
        const std::string name = u->OneOf({"m", "cm", "mm"});
        unit = name == "cm" ? 0.01 : name == "mm" ? 0.001 : 1.0;
      }
      const bool y_up = mm.Has("up") && mm.Need("up").OneOf({"z", "y"}) == "y";
      size_t max_triangles = kDefaultMaxMeshTriangles;
      if (auto t = mm.Get("max_triangles")) {
        const long long n = t->Integer();
        if (n < 4) t->FailGot("must be >= 4");
        max_triangles = static_cast<size_t>(n);
      }
      Eigen::Vector3d scale = Eigen::Vector3d::Ones();
      if (auto s = mm.Get("scale")) {
        if (s->node().IsSequence()) {
          scale = s->Vec3();
          if (!(scale.array() > 0.0).all()) s->FailGot("every scale factor must be > 0");
        } else {
          scale.setConstant(s->Positive());
        }
      }
      Eigen::Vector3d translate = Eigen::Vector3d::Zero();
      if (auto t = mm.Get("translate")) translate = t->Vec3();
      double yaw = 0.0;
      if (auto y = mm.Get("yaw_deg")) yaw = DegToRad(y->Number());
      const Eigen::Matrix3d r =
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (auto& p : mesh.vertices) {
        Eigen::Vector3d q = unit * p.cast<double>();
        if (y_up) q = Eigen::Vector3d(q.x(), -q.z(), q.y());
        p = (r * q.cwiseProduct(scale) + translate).cast<float>();
      }
      MeshFileInfo info{.file_triangles = mesh.num_triangles()};
      mesh.name = path;
      try {
        info.deviation_m = DecimateMesh(mesh, max_triangles);
      } catch (const InputError& e) {
        file.Fail(e.problem() + " (max_triangles " + std::to_string(max_triangles) + ")");
      }
      mesh.name = mm.Has("name") ? mm.Need("name").String() : file.String();
      room.meshes.push_back(std::move(mesh));
      room.mesh_files.push_back(info);
    }
  }
  return room;
}

// `defaults` supplies every key the map leaves out.
StateBounds ParseBounds(const Value& v, const StateBounds& defaults) {
  const Map m(v, {"pitch_deg", "yaw_offset_deg", "readjust"});
  StateBounds b = defaults;
  auto range_in = [](const Value& r, double lo, double hi) {
    const auto [a, c] = r.Range(/*strict=*/false);
    if (a < lo || c > hi)
      r.Fail("must lie within [" + Num(lo) + ", " + Num(hi) + "] deg (got [" + Num(a) +
             ", " + Num(c) + "])");
    return std::make_pair(DegToRad(a), DegToRad(c));
  };
  if (auto p = m.Get("pitch_deg"))
    std::tie(b.pitch_min, b.pitch_max) = range_in(*p, -90, 90);
  if (auto y = m.Get("yaw_offset_deg"))
    std::tie(b.yaw_offset_min, b.yaw_offset_max) = range_in(*y, -180, 180);
  if (auto r = m.Get("readjust")) {
    const Map rm(*r, {"s_m", "pitch_deg", "yaw_deg"});
    if (auto s = rm.Get("s_m")) b.readjust_s_m = s->NumberAtLeast(0.0);
    if (auto p = rm.Get("pitch_deg")) b.readjust_pitch = DegToRad(p->NumberAtLeast(0.0));
    if (auto y = rm.Get("yaw_deg")) b.readjust_yaw = DegToRad(y->NumberAtLeast(0.0));
  }
  return b;
}

Rail ParseRail(const Value& v, const StateBounds& global, StateBounds* bounds) {
  const Map m(
      v, {"id", "vertices", "height", "closed", "inward", "corner_zone_m", "bounds"});
  const std::string id = m.Need("id").String();
  *bounds = global;
  if (auto b = m.Get("bounds")) *bounds = ParseBounds(*b, global);
  const Value vertices = m.Need("vertices");
  const std::vector<Value> items = vertices.List();
  if (items.size() < 2) vertices.FailGot("a rail needs at least 2 vertices");
  const std::optional<Value> height = m.Get("height");
  const bool planar = items[0].node().IsSequence() && items[0].node().size() == 2;
  std::vector<Eigen::Vector3d> p;
  if (planar) {
    if (!height)
      vertices.Fail(
          "vertices are [x, y]: give the rail's `height`, or [x, y, z] vertices");
    const double z = height->Coordinate();
    for (const Value& item : items) {
      if (item.node().IsSequence() && item.node().size() == 3)
        item.Fail("mixes [x, y, z] with [x, y] vertices (got a list of 3 items)");
      const Eigen::Vector2d xy = item.Vec2();
      p.emplace_back(xy.x(), xy.y(), z);
    }
  } else {
    for (const Value& item : items) {
      if (item.node().IsSequence() && item.node().size() == 2)
        item.Fail("mixes [x, y] with [x, y, z] vertices (got a list of 2 items)");
      if (!(item.node().IsSequence() && item.node().size() == 3))
        item.FailGot("expected [x, y] or [x, y, z]");
      p.push_back(item.Vec3());
    }
    if (height)
      height->Fail(
          "`height` conflicts with per-vertex heights: give [x, y] vertices "
          "with `height`, or [x, y, z] vertices without it");
  }
  const bool closed = m.Has("closed") ? m.Need("closed").Bool() : false;
  const InwardSide inward = m.Need("inward").OneOf({"left", "right"}) == "left"
                                ? InwardSide::kLeft
                                : InwardSide::kRight;

  double total = 0.0;
  for (size_t i = 1; i < p.size(); ++i) total += (p[i] - p[i - 1]).head<2>().norm();
  if (closed) total += (p.front() - p.back()).head<2>().norm();
  if (!(total > 0.0))
    vertices.Fail("the rail has zero length (got " + std::to_string(p.size()) +
                  " vertices at the same xy)");
  // Zero-length edges have no direction, hence no inward normal. A closed rail
  // may repeat its first vertex at the end.
  double shortest = INFINITY;
  for (size_t i = 1; i < p.size(); ++i) {
    const double len = (p[i] - p[i - 1]).head<2>().norm();
    const bool closing_repeat = closed && i + 1 == p.size() && p[i] == p[0];
    if (len <= 0.0 && !closing_repeat)
      items[i].Fail("zero-length edge: same xy as vertex " + std::to_string(i - 1) +
                    " (got [" + Num(p[i].x()) + ", " + Num(p[i].y()) + "])");
    if (!closing_repeat) shortest = std::min(shortest, len);
  }
  if (closed) {
    const bool repeated = p.back() == p.front();
    const size_t distinct = p.size() - (repeated ? 1 : 0);
    if (distinct < 3)
      vertices.Fail("a closed rail needs at least 3 distinct vertices (got " +
                    std::to_string(distinct) + ")");
    if (!repeated) {
      const double len = (p.front() - p.back()).head<2>().norm();
      if (len <= 0.0)
        items.back().Fail(
            "same xy as vertex 0 but a different height: the closing "
            "edge has zero length");
      shortest = std::min(shortest, len);
    }
  }
  // An edge that turns back along the previous one (180 deg) has no inward side
  // between them: the rail would mount cameras over itself.
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    const Eigen::Vector2d a = (p[i] - p[i - 1]).head<2>(),
                          b = (p[i + 1] - p[i]).head<2>();
    if (a.norm() > 0.0 && b.norm() > 0.0 &&
        a.dot(b) <= -(1.0 - 1e-9) * a.norm() * b.norm())
      items[i + 1].Fail("the rail doubles back on itself at vertex " + std::to_string(i) +
                        " (edges " + std::to_string(i - 1) + " and " + std::to_string(i) +
                        " are opposite)");
  }
  double corner_zone = 0.05;
  std::optional<Value> corner_value = m.Get("corner_zone_m");
  if (corner_value) corner_zone = corner_value->NumberAtLeast(0.0);
  if (!(corner_zone < 0.5 * shortest)) {
    if (corner_value)
      corner_value->Fail(
          "must be < half the shortest edge, or corner zones overlap (got " +
          Num(corner_zone) + ", shortest edge " + Num(shortest) + " m)");
    // The default zone: the short edge is the problem.
    for (size_t i = 1; i <= p.size(); ++i) {
      const size_t j = i % p.size();
      if (j == 0 && !closed) break;
      const double len = (p[j] - p[i - 1]).head<2>().norm();
      if (len == shortest)
        items[j].Fail("edge " + std::to_string(i - 1) + " is " + Num(len) +
                      " m long, shorter than twice the corner zone (corner_zone_m " +
                      Num(corner_zone) + " m): corner zones would overlap");
    }
  }
  return Rail(id, std::move(p), closed, inward, corner_zone);
}

std::vector<Rail> ParseRails(const Value& v, const StateBounds& global,
                             std::vector<StateBounds>* bounds) {
  std::vector<Rail> rails;
  std::vector<int> lines;
  for (const Value& item : v.List(1)) {
    bounds->emplace_back();
    rails.push_back(ParseRail(item, global, &bounds->back()));
    for (size_t j = 0; j + 1 < rails.size(); ++j)
      if (rails[j].id() == rails.back().id())
        item.Fail("duplicate rail id (got " + Quoted(rails.back().id()) +
                  ", also used on line " + std::to_string(lines[j]) + ")");
    lines.push_back(item.line());
  }
  return rails;
}

// Largest distance of a corner from the plane through the corners (Newell's
// normal through their centroid), m.
double PlaneDeviation(const std::vector<Eigen::Vector3d>& c, Eigen::Vector3d* normal) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero(), centroid = Eigen::Vector3d::Zero();
  for (size_t i = 0, k = c.size(); i < k; ++i) {
    n += c[i].cross(c[(i + 1) % k]);
    centroid += c[i];
  }
  centroid /= static_cast<double>(c.size());
  *normal = n;
  if (!(n.norm() > 0.0)) return 0.0;
  n.normalize();
  double worst = 0.0;
  for (const Eigen::Vector3d& p : c)
    worst = std::max(worst, std::abs((p - centroid).dot(n)));
  return worst;
}

// Refuses, at `where`, a surface whose candidate grid is beyond the memory budget.
void CheckSurfaceGrid(const Surface& surface, const Value& where) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector2d& p : surface.polygon_uv()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2d cells = ((hi - lo) / surface.spacing_m()).array().floor() + 1.0;
  const double positions = cells.prod();
  const size_t limit = BudgetCount(kRoiPointBytes);
  if (positions > static_cast<double>(limit))
    where.Fail("the surface grid would have " + Num(positions) +
               " positions, over the limit of " + std::to_string(limit) +
               " for the memory budget (got spacing_m " + Num(surface.spacing_m()) +
               "): use a coarser spacing");
}

// Defaults of a ceiling's bounds: it looks down, any way round.
StateBounds CeilingDefaults(const StateBounds& global) {
  StateBounds b = global;
  b.pitch_min = DegToRad(60.0);
  b.pitch_max = DegToRad(90.0);
  b.yaw_offset_min = DegToRad(-180.0);
  b.yaw_offset_max = DegToRad(180.0);
  return b;
}

Surface ParseSurface(const Value& v, const StateBounds& global, StateBounds* bounds) {
  const Map m(v, {"id", "ceiling", "corners", "spacing_m", "yaw_ref_deg", "bounds"});
  const std::string id = m.Need("id").String();
  double spacing = 0.5;
  if (auto sp = m.Get("spacing_m")) spacing = sp->Positive();
  double yaw_ref = 0.0;
  if (auto y = m.Get("yaw_ref_deg"))
    yaw_ref = DegToRad(y->NumberIn(-360.0, 360.0, true, " deg"));
  const bool ceiling = m.Has("ceiling");
  if (ceiling == m.Has("corners"))
    v.Fail(ceiling ? "give either ceiling or corners, not both"
                   : "a surface needs `ceiling: {xy, z}` or `corners: [[x, y, z], ...]`");
  std::optional<Surface> surface;
  if (ceiling) {
    const Value c = m.Need("ceiling");
    const Map cm(c, {"xy", "z"});
    std::vector<Eigen::Vector2d> xy = ParsePolygon(cm.Need("xy"));
    surface =
        Surface::Ceiling(id, std::move(xy), cm.Need("z").Coordinate(), yaw_ref, spacing);
    *bounds = CeilingDefaults(global);
  } else {
    const Value corners = m.Need("corners");
    const std::vector<Value> items = corners.List();
    if (items.size() < 3) corners.FailGot("a patch needs at least 3 corners");
    std::vector<Eigen::Vector3d> c;
    for (const Value& item : items) c.push_back(item.Vec3());
    if (c.size() > 3 && c.front() == c.back()) c.pop_back();
    Eigen::Vector3d n;
    const double deviation = PlaneDeviation(c, &n);
    double extent = 0.0;
    for (const Eigen::Vector3d& p : c) extent = std::max(extent, (p - c[0]).norm());
    if (!(n.norm() > 1e-12 * std::max(1.0, extent * extent)))
      corners.Fail(
          "the corners span no area: collinear, or a loop that cancels itself (got " +
          std::to_string(c.size()) + " corners)");
    if (deviation > 1e-6 * std::max(1.0, extent))
      corners.Fail("the corners are not in one plane: a corner is " + Num(deviation) +
                   " m off the plane (got " + std::to_string(c.size()) + " corners)");
    if ((c[1] - c[0]).cross(n).norm() <= 0.0)
      items[1].Fail("same point as corner 0: the first edge gives the u axis");
    surface = Surface::Patch(id, std::move(c), yaw_ref, spacing);
    if (!detail::IsSimplePolygon(surface->polygon_uv()))
      corners.Fail(
          "the patch is not simple: edges cross, touch or repeat a corner (got " +
          std::to_string(surface->polygon_uv().size()) + " corners)");
    *bounds = global;
  }
  if (auto b = m.Get("bounds")) *bounds = ParseBounds(*b, *bounds);
  CheckSurfaceGrid(*surface, m.Has("spacing_m") ? m.Need("spacing_m") : v);
  return *surface;
}

void ParseSurfaces(const Value& v, const StateBounds& global,
                   const std::vector<Rail>& rails, Scene* scene) {
  std::vector<int> lines;
  for (const Value& item : v.List()) {
    scene->surface_bounds.emplace_back();
    scene->surfaces.push_back(ParseSurface(item, global, &scene->surface_bounds.back()));
    const std::string& id = scene->surfaces.back().id();
    for (size_t j = 0; j + 1 < scene->surfaces.size(); ++j)
      if (scene->surfaces[j].id() == id)
        item.Fail("duplicate surface id (got " + Quoted(id) + ", also used on line " +
                  std::to_string(lines[j]) + ")");
    for (const Rail& r : rails)
      if (r.id() == id)
        item.Fail("surface id " + Quoted(id) +
                  " is also a rail id: a layout names its mount by id");
    lines.push_back(item.line());
  }
}

CameraModel ParseCamera(const Value& v) {
  const Map m(v, {"name", "hfov_deg", "vfov_deg", "depth_min", "depth_max", "resolution",
                  "tolerances", "reduced_fov"});
  CameraModel cam;
  if (auto name = m.Get("name")) cam.name = name->String();
  cam.hfov_rad = DegToRad(m.Need("hfov_deg").NumberIn(0.0, 180.0, false, " deg"));
  cam.vfov_rad = DegToRad(m.Need("vfov_deg").NumberIn(0.0, 180.0, false, " deg"));
  cam.min_depth_m = m.Need("depth_min").NumberAtLeast(0.0);
  const Value depth_max = m.Need("depth_max");
  cam.max_depth_m = depth_max.Number();
  if (!(cam.max_depth_m > cam.min_depth_m))
    depth_max.Fail("must exceed depth_min (got " + Num(cam.max_depth_m) +
                   " <= " + Num(cam.min_depth_m) + ")");
  if (auto res = m.Get("resolution")) {
    if (!res->node().IsSequence() || res->node().size() != 2)
      res->FailGot("expected [width, height] in pixels");
    const std::vector<Value> wh = res->List();
    for (const Value& px : wh)
      if (px.Integer() <= 0 || px.Integer() > 1000000) px.FailGot("must be in [1, 1e6]");
    cam.width_px = static_cast<int>(wh[0].Integer());
    cam.height_px = static_cast<int>(wh[1].Integer());
  }
  if (auto tol = m.Get("tolerances")) {
    const Map t(*tol, {"angle_deg", "roll_deg", "translation_m"});
    if (auto a = t.Get("angle_deg")) {
      const double deg = a->NumberAtLeast(0.0);
      if (!(deg < 45.0)) a->FailGot("must be < 45 deg");
      cam.tolerances.angle_rad = DegToRad(deg);
    }
    if (auto r = t.Get("roll_deg"))
      cam.tolerances.roll_rad = DegToRad(r->NumberAtLeast(0.0));
    if (auto d = t.Get("translation_m"))
      cam.tolerances.translation_m = d->NumberAtLeast(0.0);
  }
  if (auto red = m.Get("reduced_fov")) {
    const Map r(*red,
                {"x_min", "x_max", "half_h_deg", "half_v_deg", "margin_y", "margin_z"});
    FovLimits f;
    const Value x_min = r.Need("x_min");
    f.x_min = x_min.NumberAtLeast(0.0);
    const Value x_max = r.Need("x_max");
    f.x_max = x_max.Number();
    if (!(f.x_max > f.x_min))
      x_max.Fail("must exceed x_min (got " + Num(f.x_max) + " <= " + Num(f.x_min) + ")");
    const Value half_h = r.Need("half_h_deg");
    const double h = half_h.NumberIn(0.0, 90.0, false, " deg");
    const Value half_v = r.Need("half_v_deg");
    const double vv = half_v.NumberIn(0.0, 90.0, false, " deg");
    f.tan_half_h = std::tan(DegToRad(h));
    f.tan_half_v = std::tan(DegToRad(vv));
    f.margin_y = r.Has("margin_y") ? r.Need("margin_y").NumberAtLeast(0.0) : 0.0;
    f.margin_z = r.Has("margin_z") ? r.Need("margin_z").NumberAtLeast(0.0) : 0.0;
    // The reduced field of view must lie inside the full one.
    if (f.x_min < cam.min_depth_m)
      x_min.Fail("must be >= camera.depth_min (got " + Num(f.x_min) + " < " +
                 Num(cam.min_depth_m) + ")");
    if (f.x_max > cam.max_depth_m)
      x_max.Fail("must be <= camera.depth_max (got " + Num(f.x_max) + " > " +
                 Num(cam.max_depth_m) + ")");
    if (DegToRad(h) > 0.5 * cam.hfov_rad)
      half_h.Fail("must be <= hfov_deg / 2 (got " + Num(h) + " > " +
                  Num(0.5 * RadToDeg(cam.hfov_rad)) + ")");
    if (DegToRad(vv) > 0.5 * cam.vfov_rad)
      half_v.Fail("must be <= vfov_deg / 2 (got " + Num(vv) + " > " +
                  Num(0.5 * RadToDeg(cam.vfov_rad)) + ")");
    cam.explicit_reduced = f;
  }
  if (const std::string problem = cam.validate(); !problem.empty())
    v.Fail(problem + (cam.explicit_reduced
                          ? ""
                          : " (in the reduced FOV derived from the tolerances)"));
  return cam;
}

// OctoMap files start with a fixed comment line; checking it catches a wrong
// file early without linking OctoMap here (coverage/ reads the cells).
void CheckOctomapHeader(const Value& file, const std::string& path, bool binary) {
  std::ifstream in(path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  const std::string expected =
      binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  if (!in || first.rfind(expected, 0) != 0)
    file.Fail("not an OctoMap ." + std::string(binary ? "bt" : "ot") +
              " file: the first line must start with " + Quoted(expected) + " (got " +
              Quoted(first) + ")");
}

// Grid cells per axis of the box lo..hi at `step` (what SampleRoi walks).
Eigen::Vector3d GridCells(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          double step) {
  Eigen::Vector3d cells;
  for (int a = 0; a < 3; ++a) cells[a] = std::floor((hi[a] - lo[a]) / step + 1e-9) + 1.0;
  return cells;
}

// One ROI shape's extent and the field to blame when it makes the grid too big
// (the box corner or polygon vertex farthest from the origin).
struct ShapeExtent {
  Eigen::Vector3d lo, hi;
  Value field;
};

void Widen(const ShapeExtent& e, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = lo.cwiseMin(e.lo);
  hi = hi.cwiseMax(e.hi);
}

// Grid cells per axis of the shapes' bounding box; zero without shapes (an
// OctoMap-only ROI).
Eigen::Vector3d GridCells(const std::vector<ShapeExtent>& shapes, double step) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const ShapeExtent& e : shapes) Widen(e, lo, hi);
  if (!(lo.array() <= hi.array()).all()) return Eigen::Vector3d::Zero();
  return GridCells(lo, hi, step);
}

// The bounding box of a ROI polygon's prism.
ShapeExtent PolygonExtent(const RoiPolygon& poly, Value field) {
  ShapeExtent e{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY),
                std::move(field)};
  for (const Eigen::Vector2d& xy : poly.xy) {
    e.lo.head<2>() = e.lo.head<2>().cwiseMin(xy);
    e.hi.head<2>() = e.hi.head<2>().cwiseMax(xy);
  }
  e.lo.z() = poly.z_min, e.hi.z() = poly.z_max;
  return e;
}

// Grid cells per axis of the ROI shapes' bounding box (what SampleRoi walks,
// from_room included); zero when the ROI has no shapes (an OctoMap only).
Eigen::Vector3d GridCells(const RoiSpec& roi, const Room& room) {
  Eigen::Vector3d lo, hi;
  if (!RoiShapeBounds(roi, room, &lo, &hi)) return Eigen::Vector3d::Zero();
  return GridCells(lo, hi, roi.step_m);
}

// `[1, 2, 3]` of a list of numbers (checked before).
std::string NumberList(const YAML::Node& list) {
  std::string out;
  for (const YAML::Node& n : list)
    out.append(out.empty() ? "[" : ", ").append(Num(n.as<double>()));
  return out + "]";
}

// The corner or vertex of `candidates` farthest from the origin (largest |x|).
Value Farthest(const std::vector<Value>& candidates) {
  size_t best = 0;
  double far = -1.0;
  for (size_t i = 0; i < candidates.size(); ++i)
    for (const YAML::Node& n : candidates[i].node())
      if (const double a = std::abs(n.as<double>()); a > far) far = a, best = i;
  return candidates[best];
}

// The step a room-sized ROI is sampled at (the paper's): a grid that is too big
// even at this step is too big because of a shape's extent, not the step.
constexpr double kRoomStepM = 0.1;

// Refuses a grid with more points than the memory budget holds at kRoiPointBytes
// each: at `step` when a coarser step (kRoomStepM) would fit, else at the shape
// whose extent is at fault (the one reaching farthest from the origin), at its
// farthest corner.
void CheckRoiSize(const std::vector<ShapeExtent>& shapes, double step_m,
                  const Value& step) {
  const Eigen::Vector3d cells = GridCells(shapes, step_m);
  const double points = cells.prod();
  const size_t limit = BudgetCount(kRoiPointBytes);
  if (points <= static_cast<double>(limit)) return;
  const std::string size =
      "the ROI grid would have " + Num(points) + " points (" + Num(cells.x()) + " x " +
      Num(cells.y()) + " x " + Num(cells.z()) + " at step " + Num(step_m) +
      " m), over the limit of " + std::to_string(limit) + " for the memory budget " +
      FormatBytes(static_cast<double>(MemoryBudgetBytes())) + " at " +
      std::to_string(kRoiPointBytes) + " B per point";
  if (GridCells(shapes, std::max(step_m, kRoomStepM)).prod() <=
      static_cast<double>(limit))
    step.Fail(size + " (got step " + Num(step_m) + " m): use a coarser step");
  // Rooms lie near the origin: the shape reaching farthest from it is the odd one.
  size_t culprit = 0;
  double farthest = -1.0;
  for (size_t i = 0; i < shapes.size(); ++i) {
    const double reach =
        std::max(shapes[i].lo.cwiseAbs().maxCoeff(), shapes[i].hi.cwiseAbs().maxCoeff());
    if (reach > farthest) farthest = reach, culprit = i;
  }
  const ShapeExtent& e = shapes[culprit];
  const Eigen::Vector3d span = e.hi - e.lo;
  e.field.Fail(size + "; this shape spans " + Num(span.x()) + " x " + Num(span.y()) +
               " x " + Num(span.z()) + " m (got " + NumberList(e.field.node()) +
               "): the ROI is far larger than a room");
}

// `roi.from_room` (RoiFromRoom in scene.hpp); the room must have a shell.
RoiFromRoom ParseFromRoom(const Value& v, const Room& room) {
  const Map m(v, {"clearance_m", "obstacle_clearance_m", "z"});
  if (!room.shell)
    v.Fail("needs room.shell: the ROI is the shell's floor minus clearances");
  RoiFromRoom f;
  std::tie(f.z_min, f.z_max) = m.Need("z").Range(/*strict=*/false);
  if (auto o = m.Get("obstacle_clearance_m"))
    f.obstacle_clearance_m = o->NumberAtLeast(0);
  const std::optional<Value> c = m.Get("clearance_m");
  if (c) f.clearance_m = c->NumberAtLeast(0.0);
  // The widest inscribed circle, estimated on a 256 x 256 grid over the floor:
  // a clearance beyond it leaves no floor at all.
  const auto [lo, hi] = room.shell->Bounds();
  double widest = 0.0;
  for (int j = 0; j <= 256; ++j)
    for (int i = 0; i <= 256; ++i) {
      const Eigen::Vector2d p = lo + (hi - lo).cwiseProduct(Eigen::Vector2d(i, j) / 256);
      if (room.shell->ContainsXy(p, 0.0))
        widest = std::max(widest, room.shell->DistanceToWalls(p));
    }
  // The estimate is low by at most half a sample cell's diagonal.
  widest += 0.5 * (hi - lo).norm() / 256;
  if (f.clearance_m > widest) {
    const std::string problem =
        "leaves no floor: no point of the floor is that far from every wall (the "
        "widest is about " +
        Num(widest) + " m; got " + Num(f.clearance_m) + ")";
    if (c) c->Fail(problem);
    v.Fail("clearance_m: " + problem);
  }
  return f;
}

// `roi.origin`: [x, y, z] or `cell_centred`.
void ParseOrigin(const Value& v, RoiSpec* roi) {
  if (v.node().IsScalar()) {
    v.OneOf({"cell_centred"});
    roi->origin_mode = GridOrigin::kCellCentred;
    return;
  }
  if (!v.node().IsSequence() || v.node().size() != 3)
    v.FailGot("expected [x, y, z] or cell_centred");
  roi->origin = v.Vec3();
  roi->origin_mode = GridOrigin::kExplicit;
}

// `roi.points_file`: read now, so its errors carry its own file and line.
void ParsePointsFile(const Value& file, RoiSpec* roi) {
  const std::string path = ExistingFile(file);
  detail::PointList list = detail::LoadPointList(path, file.path());
  if (list.points.empty())
    file.Fail("the points file has no points (got " + Quoted(file.String()) + ")");
  roi->points_file = path;
  roi->points = std::move(list.points);
  roi->weights = std::move(list.weights);
}

RoiSpec ParseRoi(const Value& v, const Room& room) {
  const Map m(v, {"step", "boxes", "polygons", "exclude", "octomap", "from_room",
                  "origin", "points_file"});
  RoiSpec roi;
  if (auto pf = m.Get("points_file")) {
    for (const char* other : {"boxes", "polygons", "octomap", "from_room", "origin"})
      if (m.Has(other))
        m.Need(other).Fail(std::string("cannot be combined with points_file: the "
                                       "points file is the whole ROI (got ") +
                           other + ")");
    ParsePointsFile(*pf, &roi);
    if (auto step = m.Get("step")) roi.step_m = step->Positive();
    if (auto ex = m.Get("exclude"))
      for (const Value& b : ex->List()) roi.exclusions.push_back(ParseBox(b, b.path()));
    return roi;
  }
  roi.step_m = m.Need("step").Positive();
  if (auto f = m.Get("from_room")) roi.from_room = ParseFromRoom(*f, room);
  if (auto o = m.Get("origin")) ParseOrigin(*o, &roi);
  std::vector<ShapeExtent> extents;
  if (auto boxes = m.Get("boxes")) {
    for (const Value& b : boxes->List()) {
      const Map bm(b, {"min", "max"});
      RoiBox box;
      box.min = bm.Need("min").Vec3();
      const Value max = bm.Need("max");
      extents.push_back({box.min, max.Vec3(), Farthest({bm.Need("min"), max})});
      box.max = max.Vec3();
      for (int c = 0; c < 3; ++c)
        if (box.max[c] < box.min[c])
          max.Fail(std::string("empty box: max.") + "xyz"[c] + " < min." + "xyz"[c] +
                   " (got " + Num(box.max[c]) + " < " + Num(box.min[c]) + ")");
      roi.boxes.push_back(box);
    }
  }
  if (auto polygons = m.Get("polygons")) {
    for (const Value& p : polygons->List()) {
      const Map pm(p, {"xy", "z"});
      RoiPolygon poly;
      poly.xy = ParsePolygon(pm.Need("xy"));
      std::tie(poly.z_min, poly.z_max) = pm.Need("z").Range(/*strict=*/false);
      extents.push_back(PolygonExtent(poly, Farthest(pm.Need("xy").List())));
      roi.polygons.push_back(std::move(poly));
    }
  }
  if (auto ex = m.Get("exclude")) {
    for (const Value& b : ex->List()) roi.exclusions.push_back(ParseBox(b, b.path()));
  }
  if (auto oct = m.Get("octomap")) {
    const Map om(*oct, {"file", "cells"});
    const Value file = om.Need("file");
    const std::string path = ExistingFile(file);
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".bt" && ext != ".ot")
      file.Fail("expected an OctoMap .bt or .ot file (got " + Quoted(file.String()) +
                ")");
    CheckOctomapHeader(file, path, ext == ".bt");
    roi.octomap_file = path;
    if (auto cells = om.Get("cells"))
      roi.octomap_cells = cells->OneOf({"free", "occupied"}) == "free"
                              ? OctomapCells::kFree
                              : OctomapCells::kOccupied;
  }
  if (roi.boxes.empty() && roi.polygons.empty() && !roi.octomap_file && !roi.from_room)
    v.Fail(
        "empty region of interest: give at least one of boxes, polygons, from_room, "
        "octomap or points_file");
  if (roi.from_room) {
    // The shell floor's bounds over the from_room heights.
    RoiSpec only;
    only.from_room = roi.from_room;
    Eigen::Vector3d lo, hi;
    if (RoiShapeBounds(only, room, &lo, &hi))
      extents.push_back({lo, hi, m.Need("from_room")});
  }
  CheckRoiSize(extents, roi.step_m, m.Need("step"));
  return roi;
}

Requirements ParseRequirements(const Value& v, const RoiSpec& roi, const Room& room) {
  const Map m(v, {"k", "occlusion", "face"});
  Requirements r;
  if (auto k = m.Get("k")) {
    const long long kk = k->Integer();
    if (kk < 1 || kk > 1000) k->FailGot("must be in [1, 1000]");
    r.k = static_cast<int>(kk);
  }
  if (auto o = m.Get("occlusion")) r.occlusion = o->Bool();
  if (auto f = m.Get("face")) {
    const Map fm(*f, {"enabled", "max_angle_deg", "direction_step_deg", "height"});
    r.face.enabled = fm.Has("enabled") ? fm.Need("enabled").Bool() : true;
    if (auto a = fm.Get("max_angle_deg"))
      r.face.max_angle_rad = DegToRad(a->NumberIn(0.0, 90.0, true, " deg"));
    if (auto s = fm.Get("direction_step_deg")) {
      const double step_deg = s->NumberIn(0.0, 180.0, true, " deg");
      r.face.direction_step_rad = DegToRad(step_deg);
      // Face elements: (at most) every grid column x every direction.
      const Eigen::Vector3d cells = GridCells(roi, room);
      const double elements = std::ceil(360.0 / step_deg) * cells.x() * cells.y();
      const size_t limit = BudgetCount(kFaceElementBytes);
      if (elements > static_cast<double>(limit))
        s->Fail("gives up to " + Num(elements) + " face elements (" +
                Num(std::ceil(360.0 / step_deg)) + " directions x " +
                Num(cells.x() * cells.y()) + " columns), over the limit of " +
                std::to_string(limit) + " for the memory budget " +
                FormatBytes(static_cast<double>(MemoryBudgetBytes())) + " (got " +
                Num(step_deg) + " deg): use a coarser step");
    }
    if (auto h = fm.Get("height")) r.face.height_m = h->Coordinate();
  }
  return r;
}

void ParseUnits(const Value& v) {
  const Map m(v, {"length", "angle"});
  if (auto l = m.Get("length")) l->OneOf({"m"});
  if (auto a = m.Get("angle")) a->OneOf({"deg"});
}

Scene ParseRoot(const Source& source, const YAML::Node& root) {
  if (root.IsNull()) throw InputError(source.file, 1, "", "the scene file is empty");
  const Value top(&source, root, "", 1);
  const Map m(top, {"version", "name", "units", "room", "rails", "surfaces", "camera",
                    "bounds", "roi", "requirements"});
  const Value version = m.Need("version");
  if (version.Integer() != kFormatVersion)
    version.FailGot("unsupported scene format version, expected " +
                    std::to_string(kFormatVersion));
  Scene scene;
  scene.source_path = source.file;
  scene.name =
      m.Has("name") ? m.Need("name").String() : fs::path(source.file).stem().string();
  if (auto u = m.Get("units")) ParseUnits(*u);
  if (auto room = m.Get("room")) scene.room = ParseRoom(*room);
  // The global bounds first: they are the defaults of every rail's and surface's.
  if (auto b = m.Get("bounds")) scene.bounds = ParseBounds(*b, scene.bounds);
  scene.rails = ParseRails(m.Need("rails"), scene.bounds, &scene.rail_bounds);
  if (auto surfaces = m.Get("surfaces"))
    ParseSurfaces(*surfaces, scene.bounds, scene.rails, &scene);
  scene.camera = ParseCamera(m.Need("camera"));
  scene.roi = ParseRoi(m.Need("roi"), scene.room);
  if (auto r = m.Get("requirements"))
    scene.requirements = ParseRequirements(*r, scene.roi, scene.room);
  return scene;
}

}  // namespace

Scene ParseScene(const std::string& yaml_text, const std::string& name_for_messages,
                 const std::string& base_dir) {
  const Source source{name_for_messages, base_dir.empty() ? "." : base_dir};
  const YAML::Node root = detail::LoadYaml(yaml_text, source.file,
                                           "YAML syntax error: ", "cannot read YAML: ");
  return ParseRoot(source, root);
}

Scene LoadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || fs::is_directory(path, ec))
    throw InputError(path, 0, "", "cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "cannot read the scene file");
  fs::path dir = fs::path(path).parent_path();
  return ParseScene(text.str(), path, dir.empty() ? "." : dir.string());
}

}  // namespace vantage::geometry
