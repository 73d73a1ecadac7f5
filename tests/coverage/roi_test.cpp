#include "vantage/coverage/roi.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <tuple>

#include "test_scenes.hpp"
#include "vantage/errors.hpp"

namespace vantage::coverage {
namespace {

using testing::MakeBox;
using testing::SeedLab;

geometry::Scene EmptyScene(double step) {
  geometry::Scene s;
  s.source_path = "roi.yaml";
  s.roi.step_m = step;
  return s;
}

geometry::RoiPolygon Polygon(std::vector<Eigen::Vector2d> xy, double z0, double z1) {
  geometry::RoiPolygon p;
  p.xy = std::move(xy);
  p.z_min = z0;
  p.z_max = z1;
  return p;
}

TEST(SampleRoi, SeedLabHas21204PointsOnTheGrid) {
  const RoiSamples roi = SampleRoi(SeedLab());
  ASSERT_EQ(roi.size(), 21204u);  // 31 * 36 * 19, boundaries included
  EXPECT_EQ(roi.ijk.size(), roi.size());
  EXPECT_EQ(roi.padded_size() % kRoiPadding, 0u);
  EXPECT_GE(roi.padded_size(), roi.size());
  EXPECT_DOUBLE_EQ(roi.step_m, 0.1);
  EXPECT_TRUE(roi.origin.isApprox(Eigen::Vector3d(0, 0, 0.7)));
  std::set<std::tuple<int, int, int>> seen;
  for (size_t i = 0; i < roi.size(); ++i) {
    const Eigen::Vector3i& g = roi.ijk[i];
    ASSERT_TRUE(g.x() >= 0 && g.x() <= 30 && g.y() >= 0 && g.y() <= 35 && g.z() >= 0 &&
                g.z() <= 18);
    const Eigen::Vector3d expect = roi.origin + 0.1 * g.cast<double>();
    ASSERT_LT((roi.point(i) - expect).cwiseAbs().maxCoeff(), 1e-6) << i;
    seen.emplace(g.z(), g.y(), g.x());
    if (i > 0) {  // ordered by (k, j, i)
      const Eigen::Vector3i& p = roi.ijk[i - 1];
      ASSERT_LT(std::tie(p.z(), p.y(), p.x()), std::tie(g.z(), g.y(), g.x()));
    }
  }
  EXPECT_EQ(seen.size(), roi.size());
  // Both far corners are in.
  EXPECT_EQ(roi.ijk.back(), Eigen::Vector3i(30, 35, 18));
  EXPECT_FLOAT_EQ(roi.x[roi.size() - 1], 3.0f);
  EXPECT_FLOAT_EQ(roi.y[roi.size() - 1], 3.5f);
  EXPECT_FLOAT_EQ(roi.z[roi.size() - 1], 2.5f);
  // Padding is NaN.
  for (size_t i = roi.size(); i < roi.padded_size(); ++i)
    EXPECT_TRUE(std::isnan(roi.x[i]));
}

TEST(SampleRoi, GridIndicesTolerateRounding) {
  // (0.7 - 0.1) / 0.1 = 5.999999999999999 and 0.3 / 0.1 = 2.9999999999999996 in
  // double: both far boundaries must still be grid levels.
  geometry::Scene s = EmptyScene(0.1);
  geometry::RoiBox b;
  b.min = {0.0, 0.2, 0.1};
  b.max = {0.3, 2.3, 0.7};
  s.roi.boxes.push_back(b);
  const RoiSamples roi = SampleRoi(s);
  EXPECT_EQ(roi.size(), 4u * 22u * 7u);
  EXPECT_EQ(roi.ijk.back(), Eigen::Vector3i(3, 21, 6));
}

TEST(SampleRoi, TrianglePolygonIncludesTheHypotenuse) {
  geometry::Scene s = EmptyScene(0.1);
  s.roi.polygons.push_back(Polygon({{0, 0}, {1, 0}, {0, 1}}, 0.0, 0.2));
  const RoiSamples roi = SampleRoi(s);
  // i + j <= 10: 66 per layer (11 on the hypotenuse), 3 layers.
  EXPECT_EQ(roi.size(), 3u * 66u);
  for (size_t i = 0; i < roi.size(); ++i) EXPECT_LE(roi.ijk[i].x() + roi.ijk[i].y(), 10);
}

TEST(SampleRoi, ConcavePolygon) {
  geometry::Scene s = EmptyScene(0.5);
  s.roi.polygons.push_back(
      Polygon({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 0.0, 0.0));
  const RoiSamples roi = SampleRoi(s);
  EXPECT_EQ(roi.size(), 21u);  // 5 x 5 minus the 2 x 2 outside the notch
  for (size_t i = 0; i < roi.size(); ++i)
    EXPECT_FALSE(roi.x[i] > 1.01f && roi.y[i] > 1.01f) << roi.point(i).transpose();
}

TEST(SampleRoi, OriginIsTheMinCornerOfTheUnion) {
  geometry::Scene s = EmptyScene(0.1);
  geometry::RoiBox b;
  b.min = {0.05, 0.0, 0.0};
  b.max = {0.25, 0.0, 0.0};
  s.roi.boxes.push_back(b);
  EXPECT_EQ(SampleRoi(s).size(), 3u);  // 0.05, 0.15, 0.25
  s.roi.polygons.push_back(Polygon({{0, 5}, {0.01, 5}, {0, 5.01}}, 0.0, 0.0));
  const RoiSamples roi = SampleRoi(s);
  // Origin x = 0 now: the box holds 0.1 and 0.2, the polygon (0, 5).
  EXPECT_EQ(roi.size(), 3u);
  EXPECT_DOUBLE_EQ(roi.origin.x(), 0.0);
  EXPECT_NEAR(roi.x[0], 0.1f, 1e-6);
}

TEST(SampleRoi, ExclusionsAndRoomSolidsAreClosed) {
  geometry::Scene s = SeedLab();
  s.roi.exclusions.push_back(MakeBox({1.5, 1.5, 1.6}, {0.5, 0.5, 0.9}));
  EXPECT_EQ(SampleRoi(s).size(), 21204u - 11u * 11u * 19u);

  geometry::Scene t = SeedLab();
  geometry::ExtrudedPolygon prism;
  prism.xy = {{1, 1}, {2, 1}, {2, 2}, {1, 2}};
  prism.z_min = 0.0;
  prism.z_max = 1.0;
  t.room.prisms.push_back(prism);
  EXPECT_EQ(SampleRoi(t).size(), 21204u - 11u * 11u * 4u);  // z 0.7..1.0
}

TEST(SampleRoi, RotatedRoomBoxMatchesInsideSolid) {
  geometry::Scene s = SeedLab();
  // Faces at 0.3 * sqrt(2) off-grid: no grid point on them.
  s.room.boxes.push_back(
      MakeBox({1.5, 1.75, 1.0}, {0.3, 0.3, 2.0}, geometry::DegToRad(45)));
  geometry::ExtrudedPolygon prism;
  prism.xy = {{0.53, 0.57}, {1.27, 0.61}, {0.93, 1.33}};
  prism.z_min = 0.66;
  prism.z_max = 1.44;
  s.room.prisms.push_back(prism);
  const RoiSamples full = SampleRoi(SeedLab());
  size_t expect = 0;
  for (size_t i = 0; i < full.size(); ++i) {
    const Eigen::Vector3d p = full.origin + 0.1 * full.ijk[i].cast<double>();
    if (!s.room.InsideSolid(p)) ++expect;
  }
  EXPECT_LT(expect, full.size() - 100);  // the solids do remove points
  EXPECT_EQ(SampleRoi(s).size(), expect);
}

TEST(SampleRoi, EmptyResultThrowsInputError) {
  geometry::Scene s = SeedLab();
  s.roi.exclusions.push_back(MakeBox({1.5, 1.75, 1.6}, {2, 2, 2}));
  try {
    SampleRoi(s);
    FAIL() << "expected InputError";
  } catch (const vantage::InputError& e) {
    EXPECT_EQ(e.file(), "seed-lab.yaml");
    EXPECT_EQ(e.field(), "roi");
    EXPECT_NE(e.problem().find("no grid points"), std::string::npos);
  }
  EXPECT_THROW(SampleRoi(EmptyScene(0.1)), vantage::InputError);  // no shapes
  geometry::Scene bad = SeedLab();
  bad.roi.step_m = 0.0;
  EXPECT_THROW(SampleRoi(bad), vantage::InputError);
  bad.roi.step_m = 1e-5;  // 3e5 * 3.5e5 * 1.8e5 points
  EXPECT_THROW(SampleRoi(bad), vantage::InputError);
}

TEST(MakeSamples, PadsWithNaN) {
  const RoiSamples s = MakeSamples({{1, 2, 3}, {4, 5, 6}});
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s.padded_size(), kRoiPadding);
  EXPECT_FALSE(s.is_grid());
  EXPECT_EQ(s.point(1), Eigen::Vector3d(4, 5, 6));
  EXPECT_TRUE(std::isnan(s.z[2]));
  EXPECT_EQ(MakeSamples({}).padded_size(), 0u);
}

class OctomapRoi : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vantage_roi_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    octomap::OcTree tree(0.1);
    // A 2x2x2 block of free cells sharing one parent (pruned into one leaf).
    for (double x : {0.05, 0.15})
      for (double y : {0.05, 0.15})
        for (double z : {0.05, 0.15}) tree.updateNode(octomap::point3d(x, y, z), false);
    tree.updateNode(octomap::point3d(0.55f, 0.55f, 0.55f), true);
    tree.updateNode(octomap::point3d(0.85f, 0.15f, 0.25f), true);
    bt_ = (dir_ / "map.bt").string();
    ot_ = (dir_ / "map.ot").string();
    ASSERT_TRUE(tree.write(ot_));
    ASSERT_TRUE(tree.writeBinary(bt_));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  geometry::Scene Scene(const std::string& path, geometry::OctomapCells cells) {
    geometry::Scene s;
    s.source_path = "octo.yaml";
    s.roi.octomap_file = path;
    s.roi.octomap_cells = cells;
    return s;
  }

  std::filesystem::path dir_;
  std::string bt_, ot_;
};

TEST_F(OctomapRoi, FreeCellsExpandPrunedLeaves) {
  for (const std::string& path : {bt_, ot_}) {
    const RoiSamples roi = SampleRoi(Scene(path, geometry::OctomapCells::kFree));
    ASSERT_EQ(roi.size(), 8u) << path;
    EXPECT_DOUBLE_EQ(roi.step_m, 0.1);
    EXPECT_NEAR(roi.origin.x(), 0.05, 1e-9);
    EXPECT_NEAR(roi.origin.z(), 0.05, 1e-9);
    std::set<std::tuple<int, int, int>> cells;
    for (size_t i = 0; i < roi.size(); ++i) {
      const Eigen::Vector3i& g = roi.ijk[i];
      ASSERT_TRUE((g.array() >= 0).all() && (g.array() <= 1).all());
      cells.emplace(g.x(), g.y(), g.z());
      EXPECT_LT((roi.point(i) - (roi.origin + 0.1 * g.cast<double>())).norm(), 1e-6);
    }
    EXPECT_EQ(cells.size(), 8u);
  }
}

TEST_F(OctomapRoi, OccupiedCellsAndExclusions) {
  geometry::Scene s = Scene(bt_, geometry::OctomapCells::kOccupied);
  const RoiSamples roi = SampleRoi(s);
  ASSERT_EQ(roi.size(), 2u);
  EXPECT_TRUE(roi.origin.isApprox(Eigen::Vector3d(0.55, 0.15, 0.25), 1e-6));
  // Sorted by (k, j, i): (0.85, 0.15, 0.25) first.
  EXPECT_EQ(roi.ijk[0], Eigen::Vector3i(3, 0, 0));
  EXPECT_EQ(roi.ijk[1], Eigen::Vector3i(0, 4, 3));
  EXPECT_NEAR(roi.x[1], 0.55f, 1e-6);
  s.roi.exclusions.push_back(MakeBox({0.85, 0.15, 0.25}, {0.01, 0.01, 0.01}));
  EXPECT_EQ(SampleRoi(s).size(), 1u);
  // Boxes clip the cells.
  geometry::RoiBox clip;
  clip.min = {0.0, 0.0, 0.0};
  clip.max = {0.1, 0.1, 0.1};
  geometry::Scene f = Scene(ot_, geometry::OctomapCells::kFree);
  f.roi.boxes.push_back(clip);
  EXPECT_EQ(SampleRoi(f).size(), 1u);
}

// OctoMap's own WARNING/ERROR lines go into the InputError, not onto stderr.
TEST_F(OctomapRoi, LibraryMessagesAreCapturedInTheError) {
  const std::string bad = (dir_ / "bad.ot").string();
  std::ofstream(bad) << "# Octomap OcTree file\nid Nonsense\nsize 3\nres 0.1\ndata\nxx";
  ::testing::internal::CaptureStderr();
  std::string message;
  try {
    SampleRoi(Scene(bad, geometry::OctomapCells::kFree));
  } catch (const vantage::InputError& e) {
    message = e.what();
  }
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(message.find("roi.octomap: cannot read OctoMap file"), std::string::npos)
      << message;
  EXPECT_NE(message.find("OctoMap says:"), std::string::npos) << message;
  EXPECT_EQ(printed, "");
}

// A garbled binary file that OctoMap reads as an empty tree, and a map without
// the cells asked for: the OctoMap is blamed, not the ROI shapes.
TEST_F(OctomapRoi, AMapWithoutTheCellsAskedForNamesTheMap) {
  const std::string garbled = (dir_ / "garbled.bt").string();
  std::ofstream(garbled, std::ios::binary)
      << "# Octomap OcTree binary file\nid OcTree\nres 0.1\ndata\n\x01\x02";
  try {
    SampleRoi(Scene(garbled, geometry::OctomapCells::kFree));
    ADD_FAILURE() << "no error for " << garbled;
  } catch (const vantage::InputError& e) {
    EXPECT_EQ(e.file(), "octo.yaml");
    EXPECT_EQ(e.field(), "roi.octomap");
    EXPECT_EQ(e.problem().rfind("the OctoMap has no free cells (got " + garbled, 0), 0u)
        << e.what();
  }
  // An all-free map asked for occupied cells.
  octomap::OcTree free_only(0.1);
  free_only.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), false);
  const std::string path = (dir_ / "free.bt").string();
  ASSERT_TRUE(free_only.writeBinary(path));
  try {
    SampleRoi(Scene(path, geometry::OctomapCells::kOccupied));
    ADD_FAILURE() << "no error";
  } catch (const vantage::InputError& e) {
    EXPECT_EQ(e.problem(),
              "the OctoMap has no occupied cells (got " + path + ", 1 leaf nodes)");
  }
}

TEST_F(OctomapRoi, MissingFileThrows) {
  EXPECT_THROW(
      SampleRoi(Scene((dir_ / "none.bt").string(), geometry::OctomapCells::kFree)),
      vantage::InputError);
  EXPECT_THROW(
      SampleRoi(Scene((dir_ / "none.ot").string(), geometry::OctomapCells::kFree)),
      vantage::InputError);
}

}  // namespace
// The solids' grid index removes exactly what testing every solid removes:
// many small yawed boxes and prisms (a cluttered room) against the brute force
// of geometry::Box/ExtrudedPolygon::Contains, with points inside both seen.
TEST(SampleRoi, IndexedSolidsAgreeWithTestingEverySolid) {
  geometry::Scene s = EmptyScene(0.1);
  s.roi.boxes.push_back({Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(6, 5, 1.5)});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    geometry::Box b;
    b.center = {u(rng) * 6.0 + 0.013, u(rng) * 5.0 + 0.017, 0.5 + u(rng) * 0.5};
    b.half_extents = {0.02 + 0.1 * u(rng), 0.02 + 0.1 * u(rng), 0.3};
    b.yaw = u(rng) * 3.0;
    s.room.boxes.push_back(b);
  }
  geometry::Box wide;  // one solid over many cells
  wide.center = {3.013, 2.517, 0.75};
  wide.half_extents = {2.5, 0.031, 0.1};
  s.room.boxes.push_back(wide);
  geometry::ExtrudedPolygon prism;
  prism.xy = {{4.013, 4.017}, {5.513, 4.017}, {4.713, 4.917}};
  prism.z_min = 0.5;
  prism.z_max = 1.6;
  s.room.prisms.push_back(prism);
  const RoiSamples roi = SampleRoi(s);
  size_t expected = 0;
  for (int k = 0; k <= 10; ++k)
    for (int j = 0; j <= 50; ++j)
      for (int i = 0; i <= 60; ++i) {
        const Eigen::Vector3d p(0.1 * i, 0.1 * j, 0.5 + 0.1 * k);
        bool solid = prism.Contains(p);
        for (const geometry::Box& b : s.room.boxes) solid = solid || b.Contains(p);
        expected += solid ? 0 : 1;
      }
  EXPECT_EQ(roi.size(), expected);
  EXPECT_LT(expected, size_t{61 * 51 * 11});  // the solids removed some points
  EXPECT_GT(expected, size_t{0});
}

}  // namespace vantage::coverage
