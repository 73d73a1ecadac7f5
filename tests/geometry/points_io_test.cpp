#include "points_io.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene_text.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"

namespace vantage::geometry {
namespace {

namespace fs = std::filesystem;

std::string TestDir() { return testing::FreshTestDir("vantage_points_io"); }

// A scene whose ROI is `file`.
std::string PointsScene(const std::string& file, const std::string& more = "") {
  return std::string("version: 1\n") + testing::kRailAndCamera + R"(roi:
  points_file: )" +
         file + "\n" + more;
}

void Write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Expects ParseScene(PointsScene(file)) to fail in `path` at `line` with `part`.
void ExpectPointsError(const std::string& dir, const std::string& file, int line,
                       const std::string& part) {
  try {
    ParseScene(PointsScene(file), "t.yaml", dir);
    ADD_FAILURE() << "no error; expected " << part;
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find(part), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), "roi.points_file") << e.what();
  }
}

TEST(ScenePoints, CsvWithHeaderAndWeights) {
  const std::string dir = TestDir();
  Write(dir + "/pts.csv", "# scan\nz, x, y, weights\n1.5, 1, 2, 0.5\n\n2, 3, 4, 1\n");
  const Scene s = ParseScene(PointsScene("pts.csv"), "t.yaml", dir);
  ASSERT_EQ(s.roi.points.size(), 2u);
  EXPECT_EQ(s.roi.points[0], Eigen::Vector3d(1, 2, 1.5));
  EXPECT_EQ(s.roi.points[1], Eigen::Vector3d(3, 4, 2));
  ASSERT_EQ(s.roi.weights.size(), 2u);
  EXPECT_DOUBLE_EQ(s.roi.weights[0], 0.5);
  EXPECT_TRUE(s.roi.points_file);
}

TEST(ScenePoints, CsvWithoutHeader) {
  const std::string dir = TestDir();
  Write(dir + "/pts.csv", "1,2,3\n4,5,6\n");
  const Scene s = ParseScene(PointsScene("pts.csv"), "t.yaml", dir);
  ASSERT_EQ(s.roi.points.size(), 2u);
  EXPECT_EQ(s.roi.points[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_TRUE(s.roi.weights.empty());
}

TEST(ScenePoints, PlyAsciiAndBinary) {
  const std::string dir = TestDir();
  Write(dir + "/a.ply",
        "ply\nformat ascii 1.0\ncomment hi\nelement vertex 2\nproperty float x\n"
        "property float y\nproperty float z\nproperty uchar red\nelement face 0\n"
        "property list uchar int vertex_indices\nend_header\n1 2 3 255\n4 5 6 0\n");
  Scene s = ParseScene(PointsScene("a.ply"), "t.yaml", dir);
  ASSERT_EQ(s.roi.points.size(), 2u);
  EXPECT_EQ(s.roi.points[1], Eigen::Vector3d(4, 5, 6));
  // Binary little-endian: double x, y, a float intensity between, float z.
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
      "property double y\nproperty float intensity\nproperty float z\nend_header\n";
  for (int i = 0; i < 2; ++i) {
    const double x = 0.25 + i, y = 1.5 + i;
    const float in = 9.0f, z = 0.75f + static_cast<float>(i);
    char rec[24];
    std::memcpy(rec, &x, 8);
    std::memcpy(rec + 8, &y, 8);
    std::memcpy(rec + 16, &in, 4);
    std::memcpy(rec + 20, &z, 4);
    bin.append(rec, 24);
  }
  Write(dir + "/b.ply", bin);
  s = ParseScene(PointsScene("b.ply"), "t.yaml", dir);
  ASSERT_EQ(s.roi.points.size(), 2u);
  EXPECT_EQ(s.roi.points[0], Eigen::Vector3d(0.25, 1.5, 0.75));
  EXPECT_EQ(s.roi.points[1], Eigen::Vector3d(1.25, 2.5, 1.75));
  // Truncated body.
  Write(dir + "/c.ply", bin.substr(0, bin.size() - 10));
  ExpectPointsError(dir, "c.ply", 0, "ends after 1 of 2 vertices");
}

TEST(ScenePointsErrors, BadFiles) {
  const std::string dir = TestDir();
  Write(dir + "/bad.csv", "x,y,z\n1,2,3\n1,2\n");
  ExpectPointsError(dir, "bad.csv", 3, "expected 3 columns");
  Write(dir + "/nan.csv", "1,2,3\n\n1,two,3\n");
  ExpectPointsError(dir, "nan.csv", 3, "column 2: expected a finite number");
  Write(dir + "/hdr.csv", "x,y,height\n1,2,3\n");
  ExpectPointsError(dir, "hdr.csv", 1, "no column \"z\"");
  Write(dir + "/wide.csv", "1,2,3,4,5\n");
  ExpectPointsError(dir, "wide.csv", 1, "expected 3 columns x,y,z or 4");
  Write(dir + "/be.ply", "ply\nformat binary_big_endian 1.0\nend_header\n");
  ExpectPointsError(dir, "be.ply", 2, "unsupported PLY format");
  Write(dir + "/noz.ply",
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "end_header\n1 2\n");
  ExpectPointsError(dir, "noz.ply", 6, "no z property");
  Write(dir + "/int.ply",
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty float y\n"
        "property float z\nend_header\n1 2 3\n");
  ExpectPointsError(dir, "int.ply", 4, "must be float or double");
  Write(dir + "/short.ply",
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n1 2 3\n1 2\n");
  ExpectPointsError(dir, "short.ply", 9, "expected 3 values");
  Write(dir + "/pts.txt", "1,2,3\n");
  ExpectPointsError(dir, "pts.txt", 0, "expected a .csv or .ply");
  Write(dir + "/empty.csv", "x,y,z\n");
  // Unreadable: a folder, and a missing file (reported in the scene file).
  fs::create_directories(dir + "/folder.csv");
  for (const char* name : {"missing.csv", "folder.csv", "empty.csv"}) {
    try {
      ParseScene(PointsScene(name), "t.yaml", dir);
      ADD_FAILURE() << name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "t.yaml") << e.what();
      EXPECT_EQ(e.field(), "roi.points_file") << e.what();
    }
  }
  // Points replace the shapes.
  Write(dir + "/ok.csv", "1,2,3\n");
  try {
    ParseScene(PointsScene("ok.csv", "  boxes: [{min: [0, 0, 0], max: [1, 1, 1]}]\n"),
               "t.yaml", dir);
    ADD_FAILURE() << "boxes with points_file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "roi.boxes") << e.what();
    EXPECT_EQ(e.line(), 10) << e.what();
    EXPECT_NE(e.problem().find("cannot be combined with points_file"), std::string::npos);
  }
}

TEST(LoadPointList, ReadsTheFileDirectly) {
  const std::string dir = TestDir();
  Write(dir + "/p.csv", "x,y,z\n0.5,1,2\n");
  const detail::PointList list = detail::LoadPointList(dir + "/p.csv", "f");
  ASSERT_EQ(list.points.size(), 1u);
  EXPECT_EQ(list.points[0], Eigen::Vector3d(0.5, 1, 2));
}

}  // namespace
}  // namespace vantage::geometry
