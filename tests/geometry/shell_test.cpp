#include "vantage/geometry/shell.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "vantage/geometry/room.hpp"

namespace vantage::geometry {
namespace {

// An L: 6 x 3 plus 3 x 3, counter-clockwise; a square hole in the long wing.
RoomShell LShell() {
  RoomShell s;
  s.floors = {{{0, 0}, {6, 0}, {6, 3}, {3, 3}, {3, 6}, {0, 6}}};
  s.holes = {{{4, 1}, {5, 1}, {5, 2}, {4, 2}}};
  s.ceiling_m = 2.8;
  return s;
}

// Reference distance: the segment sampled at 20 001 points (exact to 1e-4 of
// its length), independent of SegmentDistance's projection formula.
double SampledDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 20000; ++i)
    d = std::min(d, (a + (b - a) * (i / 20000.0) - p).norm());
  return d;
}

TEST(RoomShell, WallsAreEveryEdgeOfFloorsAndHoles) {
  const RoomShell s = LShell();
  EXPECT_EQ(s.Walls().size(), 6u + 4u);
  const auto [lo, hi] = s.Bounds();
  EXPECT_EQ(lo, Eigen::Vector2d(0, 0));
  EXPECT_EQ(hi, Eigen::Vector2d(6, 6));
}

TEST(RoomShell, DistanceToWallsMatchesSampledSegments) {
  const RoomShell s = LShell();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 7.0);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector2d p(u(rng), u(rng));
    double ref = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : s.Walls()) ref = std::min(ref, SampledDistance(p, a, b));
    EXPECT_NEAR(s.DistanceToWalls(p), ref, 1e-3) << p.transpose();
    EXPECT_LE(s.DistanceToWalls(p), ref + 1e-12);
  }
}

TEST(RoomShell, ContainsXyKnowsTheNotchAndTheHole) {
  const RoomShell s = LShell();
  EXPECT_TRUE(s.ContainsXy({1, 1}, 0.0));
  EXPECT_TRUE(s.ContainsXy({1, 5}, 0.0));
  EXPECT_FALSE(s.ContainsXy({5, 5}, 0.0));      // the L's notch
  EXPECT_FALSE(s.ContainsXy({4.5, 1.5}, 0.0));  // the hole
  EXPECT_FALSE(s.ContainsXy({-0.1, 1}, 0.0));
  // Walls count as inside, the hole's too (within tol).
  EXPECT_TRUE(s.ContainsXy({0, 1}, 1e-9));
  EXPECT_TRUE(s.ContainsXy({4, 1.5}, 1e-9));
  EXPECT_TRUE(s.ContainsXy({3, 4}, 1e-9));
}

TEST(RoomShell, TriangulationHasFloorCeilingAndWalls) {
  const RoomShell s = LShell();
  const TriangleMesh m = Triangulate(s);
  // Per ring of n vertices: n - 2 cap triangles twice, 2 per wall.
  EXPECT_EQ(m.num_triangles(), (2u * 4u + 12u) + (2u * 2u + 8u));
  double floor_area = 0.0, wall_area = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(),
                          b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (std::abs(n.z()) > 0.0 && a.z() == 0.0) floor_area += 0.5 * n.norm();
    if (n.z() == 0.0) wall_area += 0.5 * n.norm();
  }
  EXPECT_NEAR(floor_area, 27.0 + 1.0, 1e-5);  // the hole is capped too
  EXPECT_NEAR(wall_area, (24.0 + 4.0) * 2.8, 1e-4);
  // The shell is part of the room's triangles.
  Room room;
  room.shell = s;
  EXPECT_FALSE(room.empty());
  EXPECT_EQ(room.Triangulate().num_triangles(), m.num_triangles());
}

TEST(InPolygonXy, BoundaryWithinTolAndEvenOdd) {
  const std::vector<Eigen::Vector2d> sq = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(InPolygonXy(sq, {0.5, 0.5}, 0.0));
  EXPECT_TRUE(InPolygonXy(sq, {1.0 + 1e-7, 0.5}, 1e-6));
  EXPECT_FALSE(InPolygonXy(sq, {1.0 + 1e-5, 0.5}, 1e-6));
  EXPECT_DOUBLE_EQ(SegmentDistance({2, 0}, {0, 0}, {1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(SegmentDistance({0.5, 2}, {0, 0}, {1, 0}), 2.0);
  EXPECT_DOUBLE_EQ(SegmentDistance({3, 4}, {0, 0}, {0, 0}), 5.0);
}

}  // namespace
}  // namespace vantage::geometry
