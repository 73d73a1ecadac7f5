// DecimateMesh (geometry/src/mesh_decimate.cpp): the triangle budget is met,
// the bounds stay, and the reported deviation equals a brute-force distance
// from every input vertex to every decimated triangle.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/errors.hpp"
#include "vantage/geometry/room.hpp"
#include "vantage/geometry/scene_io.hpp"

namespace vantage::geometry {
namespace {

// A height field z = 0.1 sin(2x) cos(3y) over [0, 4] x [0, 3] m, `nx` x `ny`
// cells, two triangles each: a scan-like open surface.
TriangleMesh WavyFloor(int nx, int ny) {
  TriangleMesh m;
  m.name = "wavy";
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = 4.0 * i / nx, y = 3.0 * j / ny;
      m.vertices.emplace_back(x, y, 0.1 * std::sin(2 * x) * std::cos(3 * y));
    }
  auto at = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  return m;
}

// Distance from p to triangle abc (closest point by regions, Ericson 5.1.5).
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * vb * denom + ac * vc * denom)).norm();
}

// max over `points` of the distance to the nearest triangle of `mesh`.
double BruteForceDeviation(const std::vector<Eigen::Vector3f>& points,
                           const TriangleMesh& mesh) {
  double worst = 0.0;
  for (const Eigen::Vector3f& pf : points) {
    const Eigen::Vector3d p = pf.cast<double>();
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3i& t : mesh.triangles)
      best = std::min(best, PointTriangleDistance(p, mesh.vertices[t[0]].cast<double>(),
                                                  mesh.vertices[t[1]].cast<double>(),
                                                  mesh.vertices[t[2]].cast<double>()));
    worst = std::max(worst, best);
  }
  return worst;
}

void Bounds(const TriangleMesh& m, Eigen::Vector3f& lo, Eigen::Vector3f& hi) {
  lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(m.vertices[t[k]]);
      hi = hi.cwiseMax(m.vertices[t[k]]);
    }
}

TEST(DecimateMesh, MeetsTheBudgetKeepsTheBoundsAndReportsTheDeviation) {
  const TriangleMesh original = WavyFloor(120, 90);  // 21 600 triangles
  ASSERT_EQ(original.num_triangles(), 21600u);
  TriangleMesh mesh = original;
  const double deviation = DecimateMesh(mesh, 2000);
  EXPECT_LE(mesh.num_triangles(), 2000u);
  EXPECT_GT(mesh.num_triangles(), 1000u);  // not collapsed far past the budget
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], static_cast<int>(mesh.vertices.size()));
    }
  // The outline stays: bounds within 2 cm of the 4 x 3 m original.
  Eigen::Vector3f lo0, hi0, lo, hi;
  Bounds(original, lo0, hi0);
  Bounds(mesh, lo, hi);
  EXPECT_LT((lo - lo0).cwiseAbs().maxCoeff(), 0.02f) << lo.transpose();
  EXPECT_LT((hi - hi0).cwiseAbs().maxCoeff(), 0.02f) << hi.transpose();
  // The reported deviation is the brute-force one (float vertices: 1e-5 m), and
  // small against the 0.1 m waves.
  EXPECT_NEAR(deviation, BruteForceDeviation(original.vertices, mesh), 1e-5);
  EXPECT_GT(deviation, 0.0);
  EXPECT_LT(deviation, 0.02);
}

// Steps of 5 cm between neighbouring vertices (a noisy scan): the deviation
// is centimetres, and again the brute-force one.
TEST(DecimateMesh, RoughSurfaceDeviationIsTheBruteForceOne) {
  TriangleMesh mesh;
  mesh.name = "rough";
  for (int j = 0; j <= 20; ++j)
    for (int i = 0; i <= 20; ++i)
      mesh.vertices.emplace_back(
          0.1 * i, 0.1 * j, 1.0 + 0.05 * ((i * i * 31 + j * j * 17 + i * j * 7) % 5));
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      const int a = j * 21 + i;
      mesh.triangles.emplace_back(a, a + 1, a + 22);
      mesh.triangles.emplace_back(a, a + 22, a + 21);
    }
  const TriangleMesh original = mesh;
  const double deviation = DecimateMesh(mesh, 100);
  EXPECT_LE(mesh.num_triangles(), 100u);
  EXPECT_NEAR(deviation, BruteForceDeviation(original.vertices, mesh), 1e-5);
  EXPECT_GT(deviation, 0.01);
}

TEST(DecimateMesh, AMeshWithinTheBudgetIsLeftAsItIs) {
  TriangleMesh mesh = WavyFloor(10, 10);
  const TriangleMesh before = mesh;
  EXPECT_EQ(DecimateMesh(mesh, 200), 0.0);
  EXPECT_EQ(mesh.vertices, before.vertices);
  EXPECT_EQ(mesh.triangles.size(), before.triangles.size());
}

TEST(DecimateMesh, ANonManifoldSoupThatCannotBeDecimatedIsAnInputError) {
  // Many triangles sharing one edge (a fan of fins): no halfedge mesh, even
  // after repair, can hold it without splitting into pieces that cannot shrink.
  TriangleMesh mesh;
  mesh.name = "fins.obj";
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}};
  for (int i = 0; i < 40; ++i) {
    const double a = 2 * 3.14159265358979 * i / 40;
    mesh.vertices.emplace_back(0.5, std::cos(a), std::sin(a));
    mesh.triangles.emplace_back(0, 1, 2 + i);
  }
  try {
    DecimateMesh(mesh, 4);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "fins.obj");
    EXPECT_NE(e.problem().find("over the budget of 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vantage::geometry
