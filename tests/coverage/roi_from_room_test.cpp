// roi.from_room (roi_from_room.cpp, through SampleRoi) against a naive
// reference written independently: closed-form distances to segments and
// rotated rectangles, an even-odd crossing test.

#include "roi_from_room.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "vantage/coverage/roi.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"

namespace vantage::coverage {
namespace {

using Poly = std::vector<Eigen::Vector2d>;

double NaiveSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                    const Eigen::Vector2d& b) {
  // Closest point by the foot of the perpendicular, or an end.
  const double ux = b.x() - a.x(), uy = b.y() - a.y();
  const double t = ((p.x() - a.x()) * ux + (p.y() - a.y()) * uy) / (ux * ux + uy * uy);
  if (t <= 0) return std::hypot(p.x() - a.x(), p.y() - a.y());
  if (t >= 1) return std::hypot(p.x() - b.x(), p.y() - b.y());
  return std::abs((p.x() - a.x()) * uy - (p.y() - a.y()) * ux) / std::hypot(ux, uy);
}

bool NaiveInside(const Poly& poly, const Eigen::Vector2d& p) {
  int crossings = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    if ((a.y() <= p.y()) == (b.y() <= p.y())) continue;
    const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
    if (x > p.x()) ++crossings;
  }
  return crossings % 2 == 1;
}

double NaivePolyDistance(const Poly& poly, const Eigen::Vector2d& p) {
  if (NaiveInside(poly, p)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poly.size(); ++i)
    d = std::min(d, NaiveSegment(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

// Distance to a rotated rectangle, in its own frame.
double NaiveBoxDistance(const Eigen::Vector2d& c, const Eigen::Vector2d& half, double yaw,
                        const Eigen::Vector2d& p) {
  const Eigen::Vector2d q = Eigen::Rotation2Dd(-yaw) * (p - c);
  return (q.cwiseAbs() - half).cwiseMax(0.0).norm();
}

// An L with a hole, a rotated box (pillar), a prism (shelf, against a wall),
// a box above the z range (a lamp: no footprint) and a thin vertical mesh
// wall-board reaching into the range.
std::string Scene(double clearance, double obstacle, const std::string& extra_roi = "") {
  return R"(version: 1
room:
  shell:
    floor: [[0, 0], [7.3, 0], [7.3, 3.1], [3.2, 3.1], [3.2, 6.7], [0, 6.7]]
    holes: [[[5.1, 1.1], [5.6, 1.2], [5.4, 1.9]]]
    ceiling: 2.8
  boxes:
    - {name: pillar, center: [1.6, 4.4, 1.4], size: [0.43, 0.31, 2.8], yaw_deg: 27}
    - {name: lamp, center: [2, 2, 2.6], size: [0.5, 0.5, 0.2]}
  prisms:
    - {name: shelf, xy: [[4, 0], [5.3, 0], [5.3, 0.45], [4, 0.45]], z: [0, 1.9]}
  meshes:
    - {file: board.obj}
rails: [{id: r1, vertices: [[0, 0], [7.3, 0], [7.3, 3.1]], height: 2.6, inward: left}]
camera: {hfov_deg: 60, vfov_deg: 40, depth_min: 0.5, depth_max: 4}
roi:
  step: 0.1
  from_room: {clearance_m: )" +
         std::to_string(clearance) +
         ", obstacle_clearance_m: " + std::to_string(obstacle) +
         R"(, z: [0.5, 2.2]}
)" + extra_roi;
}

std::string Dir() {
  const std::string dir = ::testing::TempDir() + "/vantage_roi_from_room";
  std::filesystem::create_directories(dir);
  // A vertical board from (1.0, 1.4) to (1.9, 1.4), z 0.3 to 1.2.
  std::ofstream(dir + "/board.obj") << "v 1 1.4 0.3\nv 1.9 1.4 0.3\nv 1.9 1.4 1.2\n"
                                       "v 1 1.4 1.2\nf 1 2 3\nf 1 3 4\n";
  return dir;
}

struct Naive {
  Poly floor = {{0, 0}, {7.3, 0}, {7.3, 3.1}, {3.2, 3.1}, {3.2, 6.7}, {0, 6.7}};
  Poly hole = {{5.1, 1.1}, {5.6, 1.2}, {5.4, 1.9}};
  Poly shelf = {{4, 0}, {5.3, 0}, {5.3, 0.45}, {4, 0.45}};
  Poly board = {{1, 1.4}, {1.9, 1.4}};
  // Signed margin of the decision: > 0 kept, < 0 removed (by that much, m).
  double Margin(const Eigen::Vector2d& p, double clearance, double obstacle) const {
    double walls = std::numeric_limits<double>::infinity();
    for (const Poly* ring : {&floor, &hole})
      for (size_t i = 0; i < ring->size(); ++i)
        walls =
            std::min(walls, NaiveSegment(p, (*ring)[i], (*ring)[(i + 1) % ring->size()]));
    if (walls < 1e-9) return 0.0;  // on a wall: a tie whatever the clearance
    if (!NaiveInside(floor, p) || NaiveInside(hole, p)) return -1.0;
    double m = walls - clearance;
    if (obstacle > 0) {
      const double pillar =
          NaiveBoxDistance({1.6, 4.4}, {0.215, 0.155}, 27 * M_PI / 180, p);
      const double board_d = NaiveSegment(p, board[0], board[1]);
      m = std::min({m, pillar - obstacle, NaivePolyDistance(shelf, p) - obstacle,
                    board_d - obstacle});
    }
    return m;
  }
};

TEST(FromRoom, GridMatchesTheNaiveDefinitionPointForPoint) {
  const std::string dir = Dir();
  for (const auto& [clearance, obstacle] :
       {std::pair{0.3, 0.2}, {0.45, 0.0}, {0.0, 0.35}, {0.27, 0.13}}) {
    const geometry::Scene scene = geometry::ParseScene(
        Scene(clearance, obstacle, "  origin: [0.013, 0.027, 0.5]\n"), "t.yaml", dir);
    const RoiSamples roi = SampleRoi(scene);
    ASSERT_TRUE(roi.is_grid());
    std::set<std::tuple<int, int, int>> got;
    for (const auto& ijk : roi.ijk) got.emplace(ijk.x(), ijk.y(), ijk.z());
    // A lattice off the walls' coordinates: few points tie with a boundary.
    EXPECT_EQ(roi.origin, Eigen::Vector3d(0.013, 0.027, 0.5));
    const Naive naive;
    size_t kept = 0, walls_removed = 0, ties = 0;
    for (int k = 0; k <= 17; ++k)
      for (int j = 0; j <= 67; ++j)
        for (int i = 0; i <= 73; ++i) {
          const Eigen::Vector3d p =
              Eigen::Vector3d(0.013, 0.027, 0.5) + 0.1 * Eigen::Vector3d(i, j, k);
          const double m = naive.Margin(p.head<2>(), clearance, obstacle);
          // The pillar's box is a solid: its points go whatever the clearance.
          const bool in_pillar = NaiveBoxDistance({1.6, 4.4}, {0.215, 0.155},
                                                  27 * M_PI / 180, p.head<2>()) == 0.0;
          const bool in_shelf =
              NaivePolyDistance(naive.shelf, p.head<2>()) == 0.0 && p.z() <= 1.9 + 1e-7;
          if (std::abs(m) < 1e-6) {
            ++ties;  // on the boundary: either answer is within tolerance
            continue;
          }
          const bool want = m > 0 && !in_pillar && !in_shelf;
          EXPECT_EQ(got.count({i, j, k}) == 1, want)
              << "c " << clearance << " o " << obstacle << " at " << p.transpose()
              << " margin " << m;
          kept += want;
          walls_removed += (m < 0 && NaiveInside(naive.floor, p.head<2>()));
        }
    EXPECT_GT(kept, 1000u);
    EXPECT_GT(walls_removed, 1000u);  // both outcomes occur
    EXPECT_LT(ties, kept / 100);
  }
}

TEST(FromRoom, RandomPointsMatchTheNaiveDistances) {
  const std::string dir = Dir();
  const geometry::Scene scene = geometry::ParseScene(Scene(0.3, 0.2), "t.yaml", dir);
  const detail::RoomClearance clearance(scene, 0.0);
  const Naive naive;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> ux(-0.5, 7.8), uy(-0.5, 7.2);
  int in = 0, out = 0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const double m = naive.Margin(p, 0.3, 0.2);
    if (std::abs(m) < 1e-9) continue;
    EXPECT_EQ(clearance.ContainsXy(p), m > 0) << p.transpose() << " margin " << m;
    (m > 0 ? in : out)++;
  }
  EXPECT_GT(in, 5000);
  EXPECT_GT(out, 5000);
}

TEST(FromRoom, FootprintsOnlyForObstaclesReachingTheRange) {
  const std::string dir = Dir();
  const geometry::Scene scene = geometry::ParseScene(Scene(0.3, 0.2), "t.yaml", dir);
  // Pillar, shelf and the two board triangles; not the lamp (z 2.5 - 2.7).
  EXPECT_EQ(detail::ObstacleFootprints(scene.room, 0.5, 2.2).size(), 4u);
  EXPECT_EQ(detail::ObstacleFootprints(scene.room, 2.0, 2.2).size(), 1u);  // pillar
  EXPECT_EQ(detail::ObstacleFootprints(scene.room, 2.0, 2.6).size(), 2u);  // + lamp
}

TEST(FromRoom, EverythingEatenIsAnInputError) {
  const std::string dir = Dir();
  const geometry::Scene scene = geometry::ParseScene(Scene(0.3, 3.0), "t.yaml", dir);
  try {
    SampleRoi(scene);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("from_room clearances"), std::string::npos) << e.what();
  }
}

// --- grid origin ----------------------------------------------------------

std::string BoxScene(const std::string& box, const std::string& origin) {
  return R"(version: 1
rails:
  - {id: r1, vertices: [[0, 0], [4, 0]], height: 2.5, inward: left}
camera: {hfov_deg: 60, vfov_deg: 40, depth_min: 0.5, depth_max: 4}
roi:
  step: 0.1
  boxes: [)" +
         box + "]\n" + origin;
}

TEST(GridOrigin, ExplicitOriginPutsTheLatticeThere) {
  const geometry::Scene scene = geometry::ParseScene(
      BoxScene("{min: [0, 0, 0.5], max: [1, 0.5, 0.5]}", "  origin: [0.05, 0.05, 0.5]\n"),
      "t.yaml");
  const RoiSamples roi = SampleRoi(scene);
  EXPECT_EQ(roi.size(), 10u * 5u);
  EXPECT_NEAR(roi.origin.x(), 0.05, 1e-12);
  EXPECT_NEAR(roi.x[0], 0.05f, 1e-7);
  EXPECT_NEAR(roi.x[9], 0.95f, 1e-6);
  EXPECT_NEAR(roi.y[49], 0.45f, 1e-6);
  // A far-away origin on the same lattice gives the same points.
  const geometry::Scene far =
      geometry::ParseScene(BoxScene("{min: [0, 0, 0.5], max: [1, 0.5, 0.5]}",
                                    "  origin: [-9.95, 20.05, 0.5]\n"),
                           "t.yaml");
  const RoiSamples far_roi = SampleRoi(far);
  ASSERT_EQ(far_roi.size(), roi.size());
  for (size_t i = 0; i < roi.size(); ++i) {
    EXPECT_NEAR(far_roi.x[i], roi.x[i], 1e-5);
    EXPECT_NEAR(far_roi.y[i], roi.y[i], 1e-5);
  }
}

TEST(GridOrigin, CellCentredAndSharedLatticeIsBitIdentical) {
  const geometry::Scene a = geometry::ParseScene(
      BoxScene("{min: [0, 0, 0.5], max: [1, 1, 1]}", "  origin: cell_centred\n"),
      "t.yaml");
  const RoiSamples ra = SampleRoi(a);
  EXPECT_EQ(ra.size(), 10u * 10u * 5u);  // 0.05 .. 0.95 in x and y, 0.55 .. 0.95 in z
  EXPECT_NEAR(ra.point(0).x(), 0.05, 1e-7);
  EXPECT_NEAR(ra.point(0).z(), 0.55, 1e-7);
  // A smaller box on the same lattice: every point is one of the first's, bit
  // for bit.
  const geometry::Scene b =
      geometry::ParseScene(BoxScene("{min: [0.3, 0.3, 0.5], max: [1, 1, 1]}",
                                    "  origin: [0.05, 0.05, 0.55]\n"),
                           "t.yaml");
  const RoiSamples rb = SampleRoi(b);
  std::set<std::tuple<float, float, float>> in_a;
  for (size_t i = 0; i < ra.size(); ++i) in_a.emplace(ra.x[i], ra.y[i], ra.z[i]);
  EXPECT_EQ(rb.size(), 7u * 7u * 5u);
  for (size_t i = 0; i < rb.size(); ++i)
    EXPECT_EQ(in_a.count({rb.x[i], rb.y[i], rb.z[i]}), 1u) << rb.point(i).transpose();
}

TEST(PointsFile, PointsMinusExclusionsAreNotAGrid) {
  const std::string dir = Dir();
  std::ofstream(dir + "/p.csv") << "x,y,z\n1,1,1\n2,2,1\n3,3,1\n";
  const geometry::Scene scene = geometry::ParseScene(
      R"(version: 1
rails:
  - {id: r1, vertices: [[0, 0], [4, 0]], height: 2.5, inward: left}
camera: {hfov_deg: 60, vfov_deg: 40, depth_min: 0.5, depth_max: 4}
roi:
  points_file: p.csv
  exclude: [{min: [1.5, 1.5, 0], max: [2.5, 2.5, 2]}]
)",
      "t.yaml", dir);
  const RoiSamples roi = SampleRoi(scene);
  ASSERT_EQ(roi.size(), 2u);
  EXPECT_FALSE(roi.is_grid());
  EXPECT_EQ(roi.point(1), Eigen::Vector3d(3, 3, 1));
}

// Acceptance (issue 12): the L office written with room.shell + from_room and
// the same room written by hand (wall boxes, a polygon, exclusion boxes) give
// the same ROI, point for point and bit for bit.
TEST(LOffice, ShellRoiEqualsTheHandWrittenRoi) {
  const std::string src = VANTAGE_SOURCE_DIR;
  const geometry::Scene shell =
      geometry::LoadScene(src + "/examples/l-office/scene.yaml");
  const geometry::Scene hand =
      geometry::LoadScene(src + "/tests/data/l-office-by-hand.yaml");
  ASSERT_TRUE(shell.room.shell);
  EXPECT_TRUE(shell.room.boxes.size() == 3u && shell.roi.polygons.empty() &&
              shell.roi.exclusions.empty());
  const RoiSamples a = SampleRoi(shell), b = SampleRoi(hand);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), 30000u);
  size_t differ = 0;
  for (size_t i = 0; i < a.size(); ++i)
    differ += a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.z[i] != b.z[i];
  EXPECT_EQ(differ, 0u);
  // Both on the lattice 0.05 + 0.1 i in x and y.
  EXPECT_FLOAT_EQ(a.x[0], 0.35f);
  EXPECT_FLOAT_EQ(a.z[0], 0.5f);
}

}  // namespace
}  // namespace vantage::coverage
