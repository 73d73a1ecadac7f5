#include "vantage/geometry/room.hpp"

#include <Eigen/Geometry>
#include <cassert>
#include <cmath>
#include <utility>

namespace vantage::geometry {
namespace {

double SignedArea(const std::vector<Eigen::Vector2d>& xy) {
  double a = 0.0;
  for (size_t i = 0, n = xy.size(); i < n; ++i) {
    const auto& p = xy[i];
    const auto& q = xy[(i + 1) % n];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

bool PointInPolygon(const std::vector<Eigen::Vector2d>& xy, const Eigen::Vector2d& p) {
  bool inside = false;
  for (size_t i = 0, j = xy.size() - 1; i < xy.size(); j = i++) {
    if ((xy[i].y() > p.y()) != (xy[j].y() > p.y()) &&
        p.x() < (xy[j].x() - xy[i].x()) * (p.y() - xy[i].y()) / (xy[j].y() - xy[i].y()) +
                    xy[i].x())
      inside = !inside;
  }
  return inside;
}

// Ear clipping of a simple polygon given CCW; returns index triples.
std::vector<Eigen::Vector3i> EarClip(const std::vector<Eigen::Vector2d>& xy) {
  std::vector<int> idx(xy.size());
  for (size_t i = 0; i < xy.size(); ++i) idx[i] = static_cast<int>(i);
  std::vector<Eigen::Vector3i> tris;
  size_t guard = 0;
  while (idx.size() > 3 && guard++ < 4 * xy.size() * xy.size()) {
    const size_t n = idx.size();
    bool clipped = false;
    for (size_t i = 0; i < n; ++i) {
      const int a = idx[(i + n - 1) % n], b = idx[i], c = idx[(i + 1) % n];
      if (Cross(xy[a], xy[b], xy[c]) <= 0.0) continue;  // reflex or flat
      bool contains = false;
      for (int k : idx) {
        if (k == a || k == b || k == c) continue;
        if (Cross(xy[a], xy[b], xy[k]) >= 0 && Cross(xy[b], xy[c], xy[k]) >= 0 &&
            Cross(xy[c], xy[a], xy[k]) >= 0) {
          contains = true;
          break;
        }
      }
      if (contains) continue;
      tris.emplace_back(a, b, c);
      idx.erase(idx.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // not simple; stop rather than loop forever
  }
  if (idx.size() == 3) tris.emplace_back(idx[0], idx[1], idx[2]);
  return tris;
}

}  // namespace

bool Box::Contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d local =
      Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * (p - center);
  return (local.cwiseAbs().array() <= half_extents.array()).all();
}

std::vector<Eigen::Vector2d> Box::FloorCorners() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double hx = half_extents.x(), hy = half_extents.y();
  std::vector<Eigen::Vector2d> out;
  for (const auto& [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const double lx = u * hx, ly = v * hy;
    out.emplace_back(center.x() + c * lx - s * ly, center.y() + s * lx + c * ly);
  }
  return out;
}

bool ExtrudedPolygon::Contains(const Eigen::Vector3d& p) const {
  return p.z() >= z_min && p.z() <= z_max && PointInPolygon(xy, p.head<2>());
}

void TriangleMesh::Append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles)
    triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

TriangleMesh Triangulate(const Box& box) {
  TriangleMesh m;
  m.name = box.name;
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    m.vertices.push_back(
        (box.center + r * corner.cwiseProduct(box.half_extents)).cast<float>());
  }
  // Two triangles per face, outward winding.
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[2], f[1]);
    m.triangles.emplace_back(f[0], f[3], f[2]);
  }
  return m;
}

TriangleMesh Triangulate(const ExtrudedPolygon& prism) {
  assert(prism.xy.size() >= 3);
  std::vector<Eigen::Vector2d> xy = prism.xy;
  if (SignedArea(xy) < 0.0) std::reverse(xy.begin(), xy.end());
  TriangleMesh m;
  m.name = prism.name;
  const int n = static_cast<int>(xy.size());
  for (const auto& p : xy)
    m.vertices.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                            static_cast<float>(prism.z_min));
  for (const auto& p : xy)
    m.vertices.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                            static_cast<float>(prism.z_max));
  for (const auto& t : EarClip(xy)) {
    m.triangles.emplace_back(t[0], t[2], t[1]);               // floor
    m.triangles.push_back(t + Eigen::Vector3i::Constant(n));  // top
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.emplace_back(i, j, j + n);
    m.triangles.emplace_back(i, j + n, i + n);
  }
  return m;
}

TriangleMesh Room::Triangulate() const {
  TriangleMesh all;
  all.name = "room";
  for (const auto& b : boxes) all.Append(geometry::Triangulate(b));
  for (const auto& p : prisms) all.Append(geometry::Triangulate(p));
  for (const auto& m : meshes) all.Append(m);
  if (shell) all.Append(geometry::Triangulate(*shell));
  return all;
}

bool Room::InsideSolid(const Eigen::Vector3d& p) const {
  for (const auto& b : boxes)
    if (b.Contains(p)) return true;
  for (const auto& q : prisms)
    if (q.Contains(p)) return true;
  return false;
}

}  // namespace vantage::geometry
