// Mesh file reading (LoadMesh) and the CGAL-based polygon check. All CGAL
// includes of the geometry module live in this file (see mesh_io_detail.hpp).

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Intersections_2/Segment_2_Segment_2.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mesh_io_detail.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"

namespace vantage::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string Str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// OBJ vertices and face indices, checked with their line before CGAL reads the
// file (its reader drops an index past the end, leaving a face that seems to
// have too few vertices): 3 numbers per vertex; indices 1-based, or negative
// counting back from the last vertex.
void CheckObjFaceIndices(const std::string& path) {
  std::ifstream in(path);
  long long vertices = 0;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    if (tag == "v") {
      double x, y, z;
      if (!(words >> x >> y >> z))
        throw InputError(
            path, line_no, "",
            "cannot read vertex: expected three numbers (got \"" + line + "\")");
      ++vertices;
    }
    if (tag != "f") continue;
    for (std::string item; words >> item;) {
      long long index = 0;
      try {
        index = std::stoll(item.substr(0, item.find('/')));
      } catch (const std::exception&) {
        throw InputError(path, line_no, "",
                         "face index is not a number (got " + item + ")");
      }
      if (index == 0 || index > vertices || index < -vertices)
        throw InputError(path, line_no, "",
                         "face index " + std::to_string(index) + " is out of range (" +
                             std::to_string(vertices) + " vertices so far; 1-based)");
    }
  }
}

// CGAL's STL reader merges equal vertices through a std::map, where a NaN
// compares equal to anything and vanishes into another vertex: scan binary STL
// (84-byte header + 50 bytes per triangle) before CGAL sees it. ASCII files
// cannot carry NaN through `>>` and fail to parse instead.
void CheckBinaryStlFinite(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84];
  if (!in.read(header, sizeof(header))) return;
  uint32_t count = 0;
  std::memcpy(&count, header + 80, 4);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size != 84 + 50 * static_cast<std::uintmax_t>(count)) return;  // not binary
  char record[50];
  for (uint32_t t = 0; t < count && in.read(record, sizeof(record)); ++t) {
    for (int k = 0; k < 9; ++k) {  // skip the normal (3 floats)
      float value = 0.0f;
      std::memcpy(&value, record + 12 + 4 * k, 4);
      if (!std::isfinite(value))
        throw InputError(path, 0, "",
                         "triangle " + std::to_string(t) + " vertex " +
                             std::to_string(k / 3) + " is not a finite coordinate (got " +
                             Str(value) + ")");
    }
  }
}

}  // namespace

namespace detail {

bool IsSimplePolygon(const std::vector<Eigen::Vector2d>& xy) {
  if (xy.size() < 3) return false;
  std::vector<Kernel::Point_2> points;
  points.reserve(xy.size());
  for (const auto& p : xy) points.emplace_back(p.x(), p.y());
  const Kernel traits{};
  return CGAL::is_simple_2(points.begin(), points.end(), traits);
}

bool BoundariesMeet(const std::vector<Eigen::Vector2d>& a,
                    const std::vector<Eigen::Vector2d>& b) {
  const auto segment = [](const std::vector<Eigen::Vector2d>& r, size_t i) {
    const Eigen::Vector2d &p = r[i], &q = r[(i + 1) % r.size()];
    return Kernel::Segment_2({p.x(), p.y()}, {q.x(), q.y()});
  };
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j)
      if (CGAL::do_intersect(segment(a, i), segment(b, j))) return true;
  return false;
}

}  // namespace detail

// Faces with more than three vertices are split as a fan from their first vertex:
// exact for convex (planar) faces, which is what OBJ/PLY/OFF exporters write for
// quads and n-gons in practice. Zero-area triangles (fan slivers, collapsed
// faces) are dropped; they cannot block a ray.
TriangleMesh LoadMesh(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, 0, "", "mesh file not found");
  if (!fs::is_regular_file(path, ec))
    throw InputError(path, 0, "", "mesh path is not a regular file");
  const std::string ext = LowerExtension(path);
  if (ext != "obj" && ext != "ply" && ext != "off" && ext != "stl")
    throw InputError(path, 0, "",
                     "unsupported mesh format (got \"." + ext +
                         "\", expected .obj, .ply, .off or .stl)");

  if (ext == "stl") CheckBinaryStlFinite(path);
  if (ext == "obj") CheckObjFaceIndices(path);

  std::vector<Point3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, polygons,
                                     CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {  // CGAL's PLY/STL readers may throw
    throw InputError(path, 0, "", std::string("cannot read the mesh: ") + e.what());
  }
  if (!ok)
    throw InputError(
        path, 0, "",
        "cannot read the mesh as ." + ext + " (malformed file, or no vertices or faces)");
  if (points.empty()) throw InputError(path, 0, "", "mesh has no vertices");
  if (polygons.empty()) throw InputError(path, 0, "", "mesh has no faces");

  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point3& p = points[i];
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(p[c]) || std::abs(p[c]) > 1e30)
        throw InputError(path, 0, "",
                         "vertex " + std::to_string(i) +
                             " is not a finite coordinate (got " + Str(p[c]) + ")");
  }

  // Relative area threshold: a triangle counts as degenerate when its doubled
  // area is below 1e-12 of the squared bounding-box diagonal (about float noise).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-INFINITY);
  std::vector<Eigen::Vector3d> v(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    v[i] = Eigen::Vector3d(points[i].x(), points[i].y(), points[i].z());
    lo = lo.cwiseMin(v[i]);
    hi = hi.cwiseMax(v[i]);
  }
  const double min_double_area = 1e-12 * (hi - lo).squaredNorm();

  TriangleMesh mesh;
  mesh.name = path;
  mesh.vertices.reserve(v.size());
  for (const auto& p : v) mesh.vertices.push_back(p.cast<float>());
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const auto& face = polygons[f];
    if (face.size() < 3)
      throw InputError(path, 0, "",
                       "face " + std::to_string(f) + " has " +
                           std::to_string(face.size()) +
                           " vertices (expected at least 3)");
    for (std::size_t idx : face)
      if (idx >= v.size())
        throw InputError(path, 0, "",
                         "face " + std::to_string(f) + " refers to vertex " +
                             std::to_string(idx) + " (got " + std::to_string(v.size()) +
                             " vertices)");
    for (std::size_t k = 1; k + 1 < face.size(); ++k) {
      const Eigen::Vector3d& a = v[face[0]];
      const Eigen::Vector3d& b = v[face[k]];
      const Eigen::Vector3d& c = v[face[k + 1]];
      if ((b - a).cross(c - a).norm() <= min_double_area || min_double_area == 0.0)
        continue;
      mesh.triangles.emplace_back(static_cast<int>(face[0]), static_cast<int>(face[k]),
                                  static_cast<int>(face[k + 1]));
    }
  }
  if (mesh.triangles.empty())
    throw InputError(path, 0, "",
                     "degenerate mesh: no triangle has a non-zero area (got " +
                         std::to_string(polygons.size()) + " faces)");
  return mesh;
}

}  // namespace vantage::geometry
