#include "vantage/coverage/volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "vantage/coverage/report.hpp"
#include "vantage/errors.hpp"

namespace vantage::coverage {
namespace {

using Triangle = CellOccluders::Triangle;
using Box3 = Eigen::AlignedBox3d;

constexpr int kAxes = 25;

// The shadow Sh(T) of one triangle from one origin, with its interval on every
// separating-axis candidate (see volume.hpp).
struct Shadow {
  Box3 bounds;
  std::array<Eigen::Vector3d, kAxes> axis;
  std::array<double, kAxes> lo, hi, tol;
};

Eigen::Vector3d Vec(const Eigen::Vector3f& v) { return v.cast<double>(); }

Triangle TriangleOf(const geometry::TriangleMesh& mesh, const Eigen::Vector3i& t) {
  return {Vec(mesh.vertices[t[0]]), Vec(mesh.vertices[t[1]]), Vec(mesh.vertices[t[2]])};
}

void AppendGeneral(const geometry::TriangleMesh& mesh, CellOccluders* out) {
  for (const auto& t : mesh.triangles) out->general.push_back(TriangleOf(mesh, t));
}

// A closed convex solid given by its triangulated surface; faces of zero area go
// to the general triangles (they cannot be oriented).
void AppendConvex(const geometry::TriangleMesh& mesh, CellOccluders* out) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) centroid += Vec(v);
  centroid /= static_cast<double>(std::max<size_t>(mesh.vertices.size(), 1));
  CellOccluders::ConvexSolid solid;
  for (const auto& t : mesh.triangles) {
    const Triangle tri = TriangleOf(mesh, t);
    Eigen::Vector3d n = (tri.b - tri.a).cross(tri.c - tri.a);
    if (n.norm() < 1e-12) {
      out->general.push_back(tri);
      continue;
    }
    n.normalize();
    if (n.dot(centroid - tri.a) > 0.0) n = -n;
    solid.faces.push_back(tri);
    solid.outward.push_back(n);
  }
  out->convex.push_back(std::move(solid));
}

bool ConvexPolygon(const std::vector<Eigen::Vector2d>& xy) {
  const size_t n = xy.size();
  int sign = 0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e0 = xy[(i + 1) % n] - xy[i];
    const Eigen::Vector2d e1 = xy[(i + 2) % n] - xy[(i + 1) % n];
    const double cross = e0.x() * e1.y() - e0.y() * e1.x();
    if (std::abs(cross) < 1e-12) continue;
    const int s = cross > 0.0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return true;
}

Box3 AxisAligned(const geometry::Box& b) {
  return Box3(b.center - b.half_extents, b.center + b.half_extents);
}

// s0: where the shadow starts along the rays from o (1 / (1 - eps) for a loose
// triangle, 1 for a solid's face: see volume.hpp).
Shadow MakeShadow(const Triangle& t, const Eigen::Vector3d& o, double s0,
                  double reach_m) {
  const double eps = kSegmentEpsilon;
  const std::array<Eigen::Vector3d, 3> x = {t.a, t.b, t.c};
  const Eigen::Vector3d normal = (t.b - t.a).cross(t.c - t.a);
  // Points of the shadow within reach_m of o have s <= reach / dist(o, plane).
  const double plane =
      normal.norm() > 0.0 ? std::abs(normal.normalized().dot(o - t.a)) : 0.0;
  double s1 = 1.0 / eps;
  if (plane > 0.0) s1 = std::max(s0, std::min(s1, reach_m / plane));
  std::array<Eigen::Vector3d, 6> v;
  for (int i = 0; i < 3; ++i) {
    v[i] = o + s0 * (x[i] - o);
    v[i + 3] = o + s1 * (x[i] - o);
  }
  Shadow sh;
  sh.bounds = Box3(v[0], v[0]);
  for (const auto& p : v) sh.bounds.extend(p);
  std::array<Eigen::Vector3d, 6> edges;
  for (int i = 0; i < 3; ++i) {
    edges[i] = x[(i + 1) % 3] - x[i];
    edges[i + 3] = x[i] - o;
  }
  int a = 0;
  for (int k = 0; k < 3; ++k) sh.axis[a++] = Eigen::Vector3d::Unit(k);
  sh.axis[a++] = normal;
  for (int i = 0; i < 3; ++i) sh.axis[a++] = edges[i + 3].cross(edges[(i + 1) % 3 + 3]);
  for (int k = 0; k < 3; ++k)
    for (const auto& e : edges) sh.axis[a++] = Eigen::Vector3d::Unit(k).cross(e);
  double scale = 1.0;
  for (const auto& p : v) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  for (int i = 0; i < kAxes; ++i) {
    double lo = v[0].dot(sh.axis[i]), hi = lo;
    for (int j = 1; j < 6; ++j) {
      const double d = v[j].dot(sh.axis[i]);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    sh.lo[i] = lo;
    sh.hi[i] = hi;
    // Rounding of both intervals: far below any gap the rule relies on.
    sh.tol[i] = 1e-9 * sh.axis[i].lpNorm<1>() * scale;
  }
  return sh;
}

// No separating axis found: the box may meet the shadow.
bool Meets(const Shadow& sh, const Box3& box) {
  if (!sh.bounds.intersects(box)) return false;
  const Eigen::Vector3d c = box.center();
  const Eigen::Vector3d e = 0.5 * box.sizes();
  for (int i = 0; i < kAxes; ++i) {
    const Eigen::Vector3d& a = sh.axis[i];
    const double mid = a.dot(c);
    const double rad =
        std::abs(a.x()) * e.x() + std::abs(a.y()) * e.y() + std::abs(a.z()) * e.z();
    if (mid - rad > sh.hi[i] + sh.tol[i] || mid + rad < sh.lo[i] - sh.tol[i])
      return false;
  }
  return true;
}

// The triangles that count from origin o (general ones and the faces of convex
// solids with o on their inner side or plane), as shadows reaching `region`.
std::vector<Shadow> Shadows(const CellOccluders& occ, const Eigen::Vector3d& o,
                            const Box3& region, double reach_m) {
  std::vector<Shadow> out;
  auto add = [&](const Triangle& t, double s0) {
    // The shadow lies no nearer to o than the triangle: skip triangles beyond reach.
    Box3 bounds(t.a, t.a);
    bounds.extend(t.b);
    bounds.extend(t.c);
    if (bounds.squaredExteriorDistance(o) > reach_m * reach_m) return;
    Shadow sh = MakeShadow(t, o, s0, reach_m);
    if (sh.bounds.intersects(region)) out.push_back(std::move(sh));
  };
  for (const auto& t : occ.general) add(t, 1.0 / (1.0 - kSegmentEpsilon));
  for (const auto& solid : occ.convex)
    for (size_t f = 0; f < solid.faces.size(); ++f)
      if (solid.outward[f].dot(o - solid.faces[f].a) <= 1e-9) add(solid.faces[f], 1.0);
  return out;
}

// cell minus the removed boxes, as disjoint closed boxes (their union holds every
// point of the cell outside the removed boxes).
void CellPieces(const Box3& cell, const std::vector<const Box3*>& removed,
                std::vector<Box3>* pieces) {
  pieces->assign(1, cell);
  std::vector<Box3> next;
  for (const Box3* r : removed) {
    next.clear();
    for (Box3 p : *pieces) {
      const Box3 overlap = p.intersection(*r);
      if (!((overlap.sizes().array() > 0.0).all())) {
        next.push_back(p);
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        if (p.min()[k] < r->min()[k]) {
          Box3 q = p;
          q.max()[k] = r->min()[k];
          next.push_back(q);
          p.min()[k] = r->min()[k];
        }
        if (p.max()[k] > r->max()[k]) {
          Box3 q = p;
          q.min()[k] = r->max()[k];
          next.push_back(q);
          p.max()[k] = r->max()[k];
        }
      }
      // What is left of p lies inside r: nothing to certify there.
    }
    pieces->swap(next);
  }
}

bool PiecesMeet(const std::vector<Shadow>& shadows, const std::vector<Box3>& pieces) {
  for (const Box3& p : pieces)
    for (const Shadow& sh : shadows)
      if (Meets(sh, p)) return true;
  return false;
}

std::vector<const Box3*> RemovedNear(const CellOccluders& occ, const Box3& region) {
  std::vector<const Box3*> out;
  for (const Box3& r : occ.removed)
    if (r.intersects(region)) out.push_back(&r);
  return out;
}

Box3 CellBox(const Eigen::Vector3d& centre, double half_m) {
  return Box3(centre.array() - half_m, centre.array() + half_m);
}

}  // namespace

double CellBallRadius(double step_m) {
  return std::sqrt(3.0) * 0.5 * step_m + kCellSlack;
}

geometry::FovLimits ErodeFov(const geometry::FovLimits& fov, double r) {
  geometry::FovLimits out = fov;
  out.x_min = fov.x_min + r;
  out.x_max = fov.x_max - r;
  out.margin_y = fov.margin_y + r * std::sqrt(1.0 + fov.tan_half_h * fov.tan_half_h);
  out.margin_z = fov.margin_z + r * std::sqrt(1.0 + fov.tan_half_v * fov.tan_half_v);
  return out;
}

size_t CellOccluders::num_triangles() const {
  size_t n = general.size();
  for (const auto& s : convex) n += s.faces.size();
  return n;
}

CellOccluders MakeCellOccluders(const geometry::Room& room,
                                const std::vector<geometry::Box>& exclusions) {
  CellOccluders out;
  for (const auto& b : room.boxes) {
    AppendConvex(geometry::Triangulate(b), &out);
    if (b.yaw == 0.0) out.removed.push_back(AxisAligned(b));
  }
  for (const auto& p : room.prisms) {
    if (ConvexPolygon(p.xy))
      AppendConvex(geometry::Triangulate(p), &out);
    else
      AppendGeneral(geometry::Triangulate(p), &out);
  }
  for (const auto& m : room.meshes) AppendGeneral(m, &out);
  if (room.shell) AppendGeneral(geometry::Triangulate(*room.shell), &out);
  for (const auto& e : exclusions)
    if (e.yaw == 0.0) out.removed.push_back(AxisAligned(e));
  return out;
}

bool CellMayBeOccluded(const CellOccluders& occ, const Eigen::Vector3d& o,
                       const Eigen::Vector3d& centre, double half_m) {
  const Box3 cell = CellBox(centre, half_m);
  const double reach = (centre - o).norm() + std::sqrt(3.0) * half_m + 1.0;
  std::vector<Box3> pieces;
  CellPieces(cell, RemovedNear(occ, cell), &pieces);
  return PiecesMeet(Shadows(occ, o, cell, reach), pieces);
}

CellRayCaster::CellRayCaster(std::shared_ptr<const CellOccluders> occluders,
                             double half_m)
    : occluders_(std::move(occluders)), half_m_(half_m) {
  if (!occluders_) throw std::invalid_argument("CellRayCaster: no occluders");
  if (!(half_m > 0.0)) throw std::invalid_argument("CellRayCaster: half side <= 0");
}

size_t CellRayCaster::num_triangles() const { return occluders_->num_triangles(); }

void CellRayCaster::Occluded(const Eigen::Vector3f& origin, const float* tx,
                             const float* ty, const float* tz, size_t n,
                             uint8_t* occluded) const {
  if (n == 0) return;
  const Eigen::Vector3d o = Vec(origin);
  Box3 region;
  double reach = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c(tx[i], ty[i], tz[i]);
    region.extend(CellBox(c, half_m_));
    reach = std::max(reach, (c - o).norm());
  }
  reach += std::sqrt(3.0) * half_m_ + 1.0;
  const std::vector<Shadow> shadows = Shadows(*occluders_, o, region, reach);
  const std::vector<const Box3*> removed = RemovedNear(*occluders_, region);
  std::vector<Box3> pieces;
  std::vector<const Box3*> near;
  for (size_t i = 0; i < n; ++i) {
    const Box3 cell = CellBox(Eigen::Vector3d(tx[i], ty[i], tz[i]), half_m_);
    near.clear();
    for (const Box3* r : removed)
      if (r->intersects(cell)) near.push_back(r);
    CellPieces(cell, near, &pieces);
    occluded[i] = PiecesMeet(shadows, pieces) ? 1 : 0;
  }
}

CoverageEngine MakeCellEngine(const RoiSamples& roi, const geometry::FovLimits& fov,
                              std::shared_ptr<const CellOccluders> occluders,
                              const CoverageOptions& options, const std::string& source) {
  if (!(roi.step_m > 0.0))
    throw vantage::InputError(source, 0, "roi.step",
                              "volume coverage needs a grid ROI (cells of one step)");
  const geometry::FovLimits eroded = ErodeFov(fov, CellBallRadius(roi.step_m));
  if (const std::string why = eroded.validate(); !why.empty()) {
    char step[32];
    std::snprintf(step, sizeof step, "%g", roi.step_m);
    throw vantage::InputError(source, 0, "roi.step",
                              std::string("cells of ") + step +
                                  " m do not fit in the camera's field of view (got an "
                                  "empty eroded FOV: " +
                                  why + ")");
  }
  std::shared_ptr<const RayCaster> caster;
  if (occluders && options.occlusion)
    caster = std::make_shared<CellRayCaster>(std::move(occluders), 0.5 * roi.step_m);
  return CoverageEngine(roi, eroded, std::move(caster), options);
}

CoverageEngine MakeVolumeEngine(const geometry::Scene& scene,
                                const CoverageOptions& options) {
  std::shared_ptr<const CellOccluders> occluders;
  if (options.occlusion && scene.requirements.occlusion && !scene.room.empty())
    occluders = std::make_shared<CellOccluders>(
        MakeCellOccluders(scene.room, scene.roi.exclusions));
  return MakeCellEngine(SampleRoi(scene), scene.camera.ReducedFov(), std::move(occluders),
                        options, scene.source_path);
}

VolumeCounts CountVolume(const std::vector<Bitset>& sample_sets,
                         const std::vector<Bitset>& cell_sets, size_t cells, int k,
                         Bitset* uncertain) {
  const Bitset sampled = AtLeastK(sample_sets, cells, k);
  const Bitset certified = AtLeastK(cell_sets, cells, k);
  Bitset unsure = sampled;
  unsure.AndNot(certified);
  VolumeCounts out;
  out.cells = cells;
  out.covered = certified.Count();
  out.uncertain = unsure.Count();
  out.uncovered = cells - out.covered - out.uncertain;
  if (uncertain != nullptr) *uncertain = std::move(unsure);
  return out;
}

}  // namespace vantage::coverage
