// DecimateMesh: CGAL edge-collapse simplification of a triangle soup to a
// triangle budget, with the deviation it costs. Its own translation unit: the
// simplification and distance headers are heavy, and only this file needs them.

#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"

namespace vantage::geometry {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

// A surface mesh of `mesh`'s triangles: the soup repaired (duplicate points and
// faces merged, degenerate faces dropped) and oriented consistently, with
// non-manifold vertices split, as the edge collapse needs a valid halfedge mesh.
SurfaceMesh ToSurfaceMesh(const TriangleMesh& mesh) {
  std::vector<Point3> points;
  points.reserve(mesh.vertices.size());
  for (const Eigen::Vector3f& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                     static_cast<std::size_t>(t[2])});
  PMP::repair_polygon_soup(points, faces);
  PMP::orient_polygon_soup(points, faces);
  SurfaceMesh sm;
  if (PMP::is_polygon_soup_a_polygon_mesh(faces))
    PMP::polygon_soup_to_polygon_mesh(points, faces, sm);
  return sm;
}

}  // namespace

double DecimateMesh(TriangleMesh& mesh, size_t max_triangles) {
  if (mesh.triangles.size() <= max_triangles) return 0.0;
  SurfaceMesh sm = ToSurfaceMesh(mesh);
  if (sm.is_empty())
    throw InputError(mesh.name, 0, "",
                     "has " + std::to_string(mesh.triangles.size()) +
                         " triangles, over the budget of " +
                         std::to_string(max_triangles) +
                         ", and is not a surface the decimation can work on "
                         "(non-manifold after repair): simplify it before");
  // The stop predicate counts edges; a triangle mesh has about 3/2 edges per
  // face, so aim there and tighten while the faces are still over the budget
  // (borders and constraints keep some edges from collapsing).
  double edges_per_face = 1.5;
  for (int attempt = 0; attempt < 4 && sm.number_of_faces() > max_triangles; ++attempt) {
    const auto target = static_cast<std::size_t>(edges_per_face * double(max_triangles));
    SMS::edge_collapse(sm, SMS::Count_stop_predicate<SurfaceMesh>(target));
    edges_per_face *= 0.9;
  }
  if (sm.number_of_faces() > max_triangles)
    throw InputError(mesh.name, 0, "",
                     "could be decimated to " + std::to_string(sm.number_of_faces()) +
                         " triangles only, over the budget of " +
                         std::to_string(max_triangles) + ": simplify it before");
  sm.collect_garbage();

  // Deviation: how far the file's vertices lie from the decimated surface.
  std::vector<Point3> original;
  original.reserve(mesh.vertices.size());
  for (const Eigen::Vector3f& v : mesh.vertices)
    original.emplace_back(v.x(), v.y(), v.z());
  const double deviation =
      PMP::max_distance_to_triangle_mesh<CGAL::Sequential_tag>(original, sm);

  TriangleMesh out;
  out.name = mesh.name;
  out.vertices.reserve(sm.number_of_vertices());
  for (const SurfaceMesh::Vertex_index v : sm.vertices()) {
    const Point3& p = sm.point(v);
    out.vertices.emplace_back(float(p.x()), float(p.y()), float(p.z()));
  }
  out.triangles.reserve(sm.number_of_faces());
  for (const SurfaceMesh::Face_index f : sm.faces()) {
    Eigen::Vector3i t;
    int k = 0;
    for (const SurfaceMesh::Vertex_index v : sm.vertices_around_face(sm.halfedge(f)))
      if (k < 3) t[k++] = static_cast<int>(v.idx());
    out.triangles.push_back(t);
  }
  mesh = std::move(out);
  return deviation;
}

}  // namespace vantage::geometry
