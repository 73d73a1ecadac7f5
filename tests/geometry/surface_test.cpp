#include "vantage/geometry/surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vantage/geometry/units.hpp"

namespace vantage::geometry {
namespace {

// A ceiling's surface coordinates are world x, y; its cameras look down at
// pitch 90 deg, and yaw offsets count from its reference yaw.
TEST(Surface, CeilingMapsXyAndLooksDown) {
  const Surface s =
      Surface::Ceiling("c", {{0, 0}, {4, 0}, {4, 3}, {0, 3}}, 2.8, DegToRad(30), 0.5);
  EXPECT_EQ(s.kind(), SurfaceKind::kCeiling);
  EXPECT_TRUE(s.PositionAt(1.5, 2.0).isApprox(Eigen::Vector3d(1.5, 2.0, 2.8)));
  EXPECT_DOUBLE_EQ(s.base_yaw(), DegToRad(30));
  const Pose pose = s.WorldTCamera({1.0, 1.0, DegToRad(90), DegToRad(15)});
  const Eigen::Vector3d axis = pose.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(axis.z(), -1.0, 1e-12);  // straight down
  EXPECT_NEAR(s.Orientation({0, 0, 0, DegToRad(15)}).yaw, DegToRad(45), 1e-15);
  // Tilted less than 90 deg, the axis leans towards the reference yaw + offset.
  const Eigen::Vector3d lean =
      s.WorldTCamera({1, 1, DegToRad(60), 0}).linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(lean.y(), lean.x()), DegToRad(30), 1e-12);
}

// A vertical patch with corners counter-clockwise seen from the room: u along
// the wall, v up, the normal (and the reference yaw) into the room.
TEST(Surface, WallPatchLooksAwayFromTheWall) {
  // The wall x = 0 seen from +x (the room): +y is to the right, so
  // (0, 1, 1) -> (0, 3, 1) -> up -> back is counter-clockwise.
  const Surface s =
      Surface::Patch("w", {{0, 1, 1}, {0, 3, 1}, {0, 3, 2.5}, {0, 1, 2.5}}, 0.0, 0.5);
  EXPECT_EQ(s.kind(), SurfaceKind::kPatch);
  EXPECT_TRUE(s.normal().isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(s.u_axis().isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(s.v_axis().isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(s.base_yaw(), 0.0, 1e-12);
  EXPECT_TRUE(s.PositionAt(0.5, 1.0).isApprox(Eigen::Vector3d(0, 1.5, 2.0), 1e-12));
  ASSERT_EQ(s.polygon_uv().size(), 4u);
  EXPECT_TRUE(s.polygon_uv()[2].isApprox(Eigen::Vector2d(2.0, 1.5), 1e-12));
  // The corners come back in the world frame.
  EXPECT_TRUE(s.CornersWorld()[2].isApprox(Eigen::Vector3d(0, 3, 2.5), 1e-12));
  // The same corners the other way round look the other way.
  const Surface back =
      Surface::Patch("b", {{0, 1, 2.5}, {0, 3, 2.5}, {0, 3, 1}, {0, 1, 1}}, 0.0, 0.5);
  EXPECT_TRUE(back.normal().isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_NEAR(std::abs(back.base_yaw()), DegToRad(180), 1e-12);
}

// Contains against a brute-force reference: a point is inside a convex polygon
// iff it is on the inner side of every edge.
TEST(Surface, ContainsMatchesTheEdgeTestOnAConvexPolygon) {
  const std::vector<Eigen::Vector2d> xy = {{0, 0}, {3, 0}, {4, 2}, {1, 3}};
  const Surface s = Surface::Ceiling("c", xy, 2.5, 0.0, 0.5);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 5.0);
  int inside = 0, outside = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d p(u(rng), u(rng));
    bool in = true;
    for (size_t k = 0; k < xy.size(); ++k) {
      const Eigen::Vector2d a = xy[k], b = xy[(k + 1) % xy.size()];
      const Eigen::Vector2d d = b - a, q = p - a;
      if (d.x() * q.y() - d.y() * q.x() < 0.0) in = false;  // CCW polygon
    }
    EXPECT_EQ(s.Contains(p.x(), p.y(), 0.0), in) << p.transpose();
    (in ? inside : outside)++;
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside, 500);
  // Boundary points count as inside.
  EXPECT_TRUE(s.Contains(1.5, 0.0));
  EXPECT_TRUE(s.Contains(4.0, 2.0));
}

TEST(Surface, GridStepsFromTheMinimumCornerAndStaysInside) {
  // An L-shaped ceiling: the notch's grid points are left out.
  const Surface s = Surface::Ceiling(
      "l", {{1, 1}, {3, 1}, {3, 2}, {2, 2}, {2, 3}, {1, 3}}, 2.5, 0.0, 0.5);
  const std::vector<Eigen::Vector2d> g = SurfaceGrid(s, 0.5);
  // 5 x 5 bounding grid minus the 2 x 2 notch points strictly beyond x, y > 2.
  EXPECT_EQ(g.size(), 25u - 4u);
  for (const Eigen::Vector2d& p : g) {
    EXPECT_TRUE(s.Contains(p.x(), p.y()));
    EXPECT_NEAR(std::fmod(p.x() - 1.0 + 1e-12, 0.5), 0.0, 1e-9);
  }
  EXPECT_TRUE(g.front().isApprox(Eigen::Vector2d(1, 1)));
}

}  // namespace
}  // namespace vantage::geometry
