#include "vantage/coverage/ray_caster.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "test_scenes.hpp"

namespace vantage::coverage {
namespace {

using testing::MakeBox;

// Parameters of the segment o + t (q - o) against a triangle's plane: t and
// barycentrics (u, v, 1-u-v); false when (nearly) parallel.
bool PlaneHit(const geometry::TriangleMesh& m, const Eigen::Vector3i& tri,
              const Eigen::Vector3d& o, const Eigen::Vector3d& q, double* t, double* u,
              double* v) {
  const Eigen::Vector3d a = m.vertices[tri[0]].cast<double>();
  const Eigen::Vector3d e1 = m.vertices[tri[1]].cast<double>() - a;
  const Eigen::Vector3d e2 = m.vertices[tri[2]].cast<double>() - a;
  const Eigen::Vector3d d = q - o;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-12 * d.norm() * e1.norm() * e2.norm()) return false;
  const Eigen::Vector3d s = o - a;
  const Eigen::Vector3d qq = s.cross(e1);
  *u = s.dot(p) / det;
  *v = d.dot(qq) / det;
  *t = e2.dot(qq) / det;
  return true;
}

// True when float rounding could flip the answer: the segment passes near a
// triangle edge or ends near a triangle, or runs (almost) in its plane.
bool Grazing(const geometry::TriangleMesh& m, const Eigen::Vector3d& o,
             const Eigen::Vector3d& q, double margin) {
  const double eps = kSegmentEpsilon;
  for (const auto& tri : m.triangles) {
    double t, u, v;
    if (!PlaneHit(m, tri, o, q, &t, &u, &v)) return true;
    const bool in_span = t > eps - margin && t < 1 - eps + margin;
    const bool in_tri = u > -margin && v > -margin && u + v < 1 + margin;
    if (!(in_span && in_tri)) continue;
    if (std::min({std::abs(u), std::abs(v), std::abs(1 - u - v)}) < margin) return true;
    if (std::abs(t - eps) < margin || std::abs(t - (1 - eps)) < margin) return true;
  }
  return false;
}

void CompareOnRandomSegments(const geometry::TriangleMesh& mesh, std::mt19937& rng,
                             double lo, double hi, size_t* hits, size_t* checked) {
  std::vector<std::unique_ptr<EmbreeRayCaster>> embree;
  for (EmbreeQuery q :
       {EmbreeQuery::kPacket16, EmbreeQuery::kStream1M, EmbreeQuery::kSingle})
    for (bool robust : {true, false}) {
      EmbreeOptions opt;
      opt.query = q;
      opt.robust = robust;
      embree.push_back(std::make_unique<EmbreeRayCaster>(mesh, opt));
    }
  const NaiveRayCaster naive(mesh);
  std::uniform_real_distribution<double> u(lo, hi);
  for (int batch = 0; batch < 20; ++batch) {
    const Eigen::Vector3f o(u(rng), u(rng), u(rng));
    std::vector<float> x, y, z;
    while (x.size() < 101) {  // not a multiple of 16
      const Eigen::Vector3f q(u(rng), u(rng), u(rng));
      if (Grazing(mesh, o.cast<double>(), q.cast<double>(), 1e-4)) continue;
      x.push_back(q.x());
      y.push_back(q.y());
      z.push_back(q.z());
    }
    std::vector<uint8_t> b(x.size(), 7);
    naive.Occluded(o, x.data(), y.data(), z.data(), x.size(), b.data());
    for (size_t c = 0; c < embree.size(); ++c) {
      std::vector<uint8_t> a(x.size(), 7);
      embree[c]->Occluded(o, x.data(), y.data(), z.data(), x.size(), a.data());
      for (size_t i = 0; i < x.size(); ++i)
        ASSERT_EQ(a[i], b[i]) << "segment " << i << " of batch " << batch << " caster "
                              << c;
    }
    for (size_t i = 0; i < x.size(); ++i) *hits += b[i];
    *checked += x.size();
  }
}

TEST(RayCaster, EmbreeMatchesNaiveOnRandomTriangles) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(0.0f, 4.0f);
  for (int scene = 0; scene < 5; ++scene) {
    geometry::TriangleMesh mesh;
    for (int t = 0; t < 30; ++t) {
      const Eigen::Vector3f c(u(rng), u(rng), u(rng));
      for (int k = 0; k < 3; ++k)
        mesh.vertices.push_back(c + 0.5f * Eigen::Vector3f(u(rng), u(rng), u(rng)) -
                                Eigen::Vector3f::Constant(1.0f));
      mesh.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
    }
    size_t hits = 0, checked = 0;
    CompareOnRandomSegments(mesh, rng, -0.5, 4.5, &hits, &checked);
    EXPECT_GT(hits, checked / 50) << "scene " << scene;
    EXPECT_LT(hits, checked);
  }
}

TEST(RayCaster, EmbreeMatchesNaiveOnRandomBoxes) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0.0, 4.0), h(0.05, 0.6), yaw(-3.0, 3.0);
  for (int scene = 0; scene < 5; ++scene) {
    geometry::Room room;
    for (int b = 0; b < 8; ++b)
      room.boxes.push_back(
          MakeBox({u(rng), u(rng), u(rng)}, {h(rng), h(rng), h(rng)}, yaw(rng)));
    size_t hits = 0, checked = 0;
    CompareOnRandomSegments(room.Triangulate(), rng, -0.5, 4.5, &hits, &checked);
    EXPECT_GT(hits, checked / 20) << "scene " << scene;
    EXPECT_LT(hits, checked);
  }
}

TEST(RayCaster, WallBetweenEndsOccludesSurfaceEndsDoNot) {
  geometry::Room room;
  room.boxes.push_back(MakeBox({2, 0, 0}, {0.1, 1, 1}));  // slab x in [1.9, 2.1]
  const geometry::TriangleMesh mesh = room.Triangulate();
  const EmbreeRayCaster embree(mesh);
  const NaiveRayCaster naive(mesh);
  EXPECT_EQ(embree.num_triangles(), 12u);
  const Eigen::Vector3f o(0, 0, 0);
  // Through the slab; short of it; ending exactly on its near face; starting
  // on its far face going away; beside it.
  const std::vector<Eigen::Vector3f> ends = {
      {3, 0.2f, 0.1f}, {1.5f, 0, 0}, {1.9f, 0.3f, 0}, {0, 2, 0}, {3, 2.5f, 0}};
  const std::vector<uint8_t> expect = {1, 0, 0, 0, 0};
  std::vector<float> x, y, z;
  for (const auto& e : ends) {
    x.push_back(e.x());
    y.push_back(e.y());
    z.push_back(e.z());
  }
  std::vector<uint8_t> a(ends.size()), b(ends.size());
  embree.Occluded(o, x.data(), y.data(), z.data(), ends.size(), a.data());
  naive.Occluded(o, x.data(), y.data(), z.data(), ends.size(), b.data());
  EXPECT_EQ(a, expect);
  EXPECT_EQ(b, expect);
  // A camera on the far face looking away is not blocked by it.
  const Eigen::Vector3f on_face(2.1f, 0, 0);
  const float fx = 4, fy = 0.5f, fz = 0.2f;
  uint8_t r = 9;
  embree.Occluded(on_face, &fx, &fy, &fz, 1, &r);
  EXPECT_EQ(r, 0);
  naive.Occluded(on_face, &fx, &fy, &fz, 1, &r);
  EXPECT_EQ(r, 0);
}

TEST(RayCaster, EmptyMeshNeverOccludes) {
  const EmbreeRayCaster embree(geometry::TriangleMesh{});
  EXPECT_EQ(embree.num_triangles(), 0u);
  std::vector<float> x(40, 1.0f), y(40, 2.0f), z(40, 3.0f);
  std::vector<uint8_t> a(40, 1);
  embree.Occluded({0, 0, 0}, x.data(), y.data(), z.data(), 40, a.data());
  EXPECT_EQ(std::count(a.begin(), a.end(), 0), 40);
}

// A camera mounted on a wall of the room shell (exactly on the wall's plane) is
// not occluded by that wall: kSegmentEpsilon shortens every segment at its
// origin. The L is two rectangles A = [0, 6] x [0, 3] and B = [0, 3] x [0, 6];
// from a wall of A every point of A is in plain sight, and a point of B behind
// the inner corner is hidden by the wall x = 3.
TEST(ShellOcclusion, WallMountedCamerasSeeTheirOwnWing) {
  geometry::Room room;
  geometry::RoomShell shell;
  shell.floors = {{{0, 0}, {6, 0}, {6, 3}, {3, 3}, {3, 6}, {0, 6}}};
  shell.ceiling_m = 2.8;
  room.shell = shell;
  const geometry::TriangleMesh mesh = room.Triangulate();
  const EmbreeRayCaster embree(mesh);
  const NaiveRayCaster naive(mesh);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> ux(0.3f, 5.7f), uy(0.3f, 2.7f), uz(0.5f, 2.0f);
  std::vector<float> tx, ty, tz;
  for (int n = 0; n < 500; ++n) {
    tx.push_back(ux(rng));
    ty.push_back(uy(rng));
    tz.push_back(uz(rng));
  }
  // On the walls of A (and its corners, the L's inner corner included), just
  // below the ceiling and at mid height.
  const std::vector<Eigen::Vector2f> mounts = {
      {0, 0}, {2.5f, 0}, {6, 0}, {6, 1.7f}, {6, 3}, {4.4f, 3}, {3, 3}, {0, 1.3f}, {0, 3}};
  std::vector<uint8_t> hit(tx.size()), ref(tx.size());
  for (const auto& m : mounts)
    for (const float z : {2.6f, 1.2f}) {
      const Eigen::Vector3f o(m.x(), m.y(), z);
      embree.Occluded(o, tx.data(), ty.data(), tz.data(), tx.size(), hit.data());
      naive.Occluded(o, tx.data(), ty.data(), tz.data(), tx.size(), ref.data());
      for (size_t i = 0; i < tx.size(); ++i) {
        EXPECT_EQ(hit[i], 0) << "camera " << o.transpose() << " target " << tx[i] << " "
                             << ty[i] << " " << tz[i];
        EXPECT_EQ(ref[i], 0);
      }
    }
  // Behind the inner corner: hidden (both casters).
  const float bx = 1.5f, by = 5.5f, bz = 1.0f;
  uint8_t behind = 0;
  embree.Occluded({6, 1.5f, 2.6f}, &bx, &by, &bz, 1, &behind);
  EXPECT_EQ(behind, 1);
  naive.Occluded({6, 1.5f, 2.6f}, &bx, &by, &bz, 1, &behind);
  EXPECT_EQ(behind, 1);
  // Outside the room through a wall, and through the ceiling: hidden.
  const float ox = 7.0f, oy = 1.5f, oz = 1.0f, cz = 3.5f;
  embree.Occluded({3, 1.5f, 1.5f}, &ox, &oy, &oz, 1, &behind);
  EXPECT_EQ(behind, 1);
  embree.Occluded({3, 1.5f, 1.5f}, &ox, &oy, &cz, 1, &behind);
  EXPECT_EQ(behind, 1);
}

}  // namespace
}  // namespace vantage::coverage
