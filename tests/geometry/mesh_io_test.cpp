#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "scene_text.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"

namespace vantage::geometry {
namespace {

namespace fs = std::filesystem;

std::string TestDir() { return testing::FreshTestDir("vantage_mesh_io"); }

std::string Write(const std::string& dir, const std::string& name,
                  const std::string& text) {
  const std::string path = (fs::path(dir) / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Divergence theorem: the enclosed volume, exact for closed outward-wound meshes.
double Volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = m.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = m.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

double Area(const TriangleMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d p = m.vertices[t[0]].cast<double>();
    const Eigen::Vector3d q = m.vertices[t[1]].cast<double>();
    const Eigen::Vector3d r = m.vertices[t[2]].cast<double>();
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

// Unit cube [0,1]^3 with quad faces, outward winding (vertex i has x = bit 0,
// y = bit 1, z = bit 2).
const int kCubeQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                              {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

std::string CubeVertices(const char* prefix) {
  std::string s;
  for (int i = 0; i < 8; ++i)
    s += std::string(prefix) + std::to_string(i & 1) + " " +
         std::to_string((i >> 1) & 1) + " " + std::to_string((i >> 2) & 1) + "\n";
  return s;
}

std::string CubeObj() {
  std::string s = "# unit cube\no cube\n" + CubeVertices("v ");
  for (const auto& f : kCubeQuads)
    s += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
         std::to_string(f[2] + 1) + " " + std::to_string(f[3] + 1) + "\n";
  return s;
}

std::string CubeOff() {
  std::string s = "OFF\n8 6 0\n" + CubeVertices("");
  for (const auto& f : kCubeQuads)
    s += "4 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " +
         std::to_string(f[2]) + " " + std::to_string(f[3]) + "\n";
  return s;
}

std::string CubePly() {
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nelement face 6\nproperty list uchar int vertex_indices\n"
      "end_header\n" +
      CubeVertices("");
  for (const auto& f : kCubeQuads)
    s += "4 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " +
         std::to_string(f[2]) + " " + std::to_string(f[3]) + "\n";
  return s;
}

Eigen::Vector3d CubeCorner(int i) {
  return Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1);
}

std::string CubeStlAscii() {
  std::string s = "solid cube\n";
  for (const auto& f : kCubeQuads) {
    for (const auto& tri :
         {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
      s += " facet normal 0 0 0\n  outer loop\n";
      for (int k : tri) {
        const Eigen::Vector3d p = CubeCorner(k);
        s += "   vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
             std::to_string(p.z()) + "\n";
      }
      s += "  endloop\n endfacet\n";
    }
  }
  return s + "endsolid cube\n";
}

// Binary STL: 80-byte header, triangle count, then per triangle a normal, three
// vertices (float32) and a 2-byte attribute.
std::string BinaryStl(const std::vector<std::array<Eigen::Vector3f, 3>>& tris) {
  std::string s(80, ' ');
  s.replace(0, 10, "binary stl");
  const uint32_t n = static_cast<uint32_t>(tris.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    float data[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) data[3 + 3 * k + c] = t[k][c];
    s.append(reinterpret_cast<const char*>(data), sizeof(data));
    s.append(2, '\0');
  }
  return s;
}

void ExpectMeshError(const std::string& path, const std::string& problem_part) {
  try {
    LoadMesh(path);
    FAIL() << "expected an InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.problem().find(problem_part), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
  }
}

TEST(LoadMesh, QuadCubeFromEveryFormatHasUnitVolumeAndArea) {
  const std::string dir = TestDir();
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"cube.obj", CubeObj()},
        {"cube.off", CubeOff()},
        {"cube.ply", CubePly()},
        {"cube.stl", CubeStlAscii()},
        {"CUBE.OBJ", CubeObj()}}) {
    SCOPED_TRACE(name);
    const TriangleMesh m = LoadMesh(Write(dir, name, text));
    EXPECT_EQ(m.num_triangles(), 12u);  // each quad split in two
    EXPECT_NEAR(Volume(m), 1.0, 1e-6);  // winding kept: outward everywhere
    EXPECT_NEAR(Area(m), 6.0, 1e-6);
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(t[k], 0);
        ASSERT_LT(t[k], static_cast<int>(m.vertices.size()));
      }
  }
}

TEST(LoadMesh, BinaryStlIsRead) {
  const std::string dir = TestDir();
  std::vector<std::array<Eigen::Vector3f, 3>> tris;
  for (const auto& f : kCubeQuads) {
    tris.push_back({CubeCorner(f[0]).cast<float>(), CubeCorner(f[1]).cast<float>(),
                    CubeCorner(f[2]).cast<float>()});
    tris.push_back({CubeCorner(f[0]).cast<float>(), CubeCorner(f[2]).cast<float>(),
                    CubeCorner(f[3]).cast<float>()});
  }
  const TriangleMesh m = LoadMesh(Write(dir, "cube.stl", BinaryStl(tris)));
  EXPECT_EQ(m.num_triangles(), 12u);
  EXPECT_NEAR(Volume(m), 1.0, 1e-6);
}

TEST(LoadMesh, ConvexPolygonFanKeepsTheArea) {
  const std::string dir = TestDir();
  // A regular hexagon of circumradius 2 in the z = 1 plane: area 3*sqrt(3)/2 * r^2.
  std::string obj;
  for (int i = 0; i < 6; ++i)
    obj += "v " + std::to_string(2.0 * std::cos(i * std::numbers::pi / 3)) + " " +
           std::to_string(2.0 * std::sin(i * std::numbers::pi / 3)) + " 1\n";
  obj += "f 1 2 3 4 5 6\n";
  const TriangleMesh m = LoadMesh(Write(dir, "hex.obj", obj));
  EXPECT_EQ(m.num_triangles(), 4u);
  EXPECT_NEAR(Area(m), 1.5 * std::sqrt(3.0) * 4.0, 1e-5);
  for (const auto& v : m.vertices) EXPECT_FLOAT_EQ(v.z(), 1.0f);
}

TEST(LoadMesh, VerticesAreReadAsGiven) {
  const std::string dir = TestDir();
  const TriangleMesh m =
      LoadMesh(Write(dir, "t.obj", "v 1.5 -2 3.25\nv 4 5 6\nv 7 8 10\nf 1 2 3\n"));
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[0], Eigen::Vector3f(1.5f, -2.0f, 3.25f));
  EXPECT_EQ(m.vertices[2], Eigen::Vector3f(7.0f, 8.0f, 10.0f));
  ASSERT_EQ(m.num_triangles(), 1u);
  EXPECT_EQ(m.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(m.name, (fs::path(dir) / "t.obj").string());
}

TEST(LoadMesh, OfficeTableHasItsVolume) {
  const TriangleMesh m =
      LoadMesh(std::string(VANTAGE_SOURCE_DIR) + "/examples/office/table.obj");
  EXPECT_EQ(m.num_triangles(), 60u);  // 5 boxes x 6 quads x 2
  // Top 1.2 x 0.7 x 0.03 plus four legs 0.05 x 0.05 x 0.72.
  EXPECT_NEAR(Volume(m), 1.2 * 0.7 * 0.03 + 4 * 0.05 * 0.05 * 0.72, 1e-6);
}

TEST(LoadMesh, ZeroAreaTrianglesAreDroppedOthersKept) {
  const std::string dir = TestDir();
  const TriangleMesh m = LoadMesh(
      Write(dir, "mixed.off",
            "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n2 0 0\n3 0 0\n3 0 1 2\n3 0 3 4\n"));
  ASSERT_EQ(m.num_triangles(), 1u);
  EXPECT_EQ(m.triangles[0], Eigen::Vector3i(0, 1, 2));
}

TEST(LoadMesh, MissingFile) {
  ExpectMeshError(TestDir() + "/nothing_here.obj", "not found");
}

TEST(LoadMesh, UnsupportedExtension) {
  const std::string dir = TestDir();
  ExpectMeshError(Write(dir, "cube.xyz", CubeObj()), "unsupported mesh format");
  ExpectMeshError(Write(dir, "cube", CubeObj()), "unsupported mesh format");
}

TEST(LoadMesh, MalformedFile) {
  const std::string dir = TestDir();
  // A vertex that is not a number, on its line (not a face index out of range).
  const std::string bad = Write(dir, "bad.obj", "v 0 0 zero\nf 1 2 3\n");
  ExpectMeshError(bad, "cannot read vertex: expected three numbers (got \"v 0 0 zero\")");
  try {
    LoadMesh(bad);
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1);
  }
  ExpectMeshError(Write(dir, "garbage.off", "OFF\n3 1 0\n0 0\n"), "cannot read");
  ExpectMeshError(Write(dir, "empty.obj", ""), "");
}

TEST(LoadMesh, NoFaces) {
  const std::string dir = TestDir();
  ExpectMeshError(Write(dir, "verts.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "");
  ExpectMeshError(Write(dir, "verts.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "");
}

TEST(LoadMesh, AllZeroAreaIsDegenerate) {
  const std::string dir = TestDir();
  // Collinear triangle and a collapsed one.
  ExpectMeshError(Write(dir, "flat.off",
                        "OFF\n4 2 0\n0 0 0\n1 1 1\n2 2 2\n5 5 5\n3 0 1 2\n3 3 3 3\n"),
                  "degenerate mesh");
  // Every vertex at one point.
  ExpectMeshError(Write(dir, "point.obj", "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n"),
                  "degenerate mesh");
}

TEST(LoadMesh, NanVertexIsRejected) {
  const std::string dir = TestDir();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::string path = Write(
      dir, "nan.stl",
      BinaryStl(
          {{Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)},
           {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(nan, 0, 0),
            Eigen::Vector3f(0, 0, 1)}}));
  // CGAL merges STL vertices through a std::map, where NaN compares equal to
  // anything: binary STL is scanned before CGAL sees it.
  ExpectMeshError(path, "not a finite coordinate");
  const float inf = std::numeric_limits<float>::infinity();
  ExpectMeshError(Write(dir, "inf.stl",
                        BinaryStl({{Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, inf),
                                    Eigen::Vector3f(0, 1, 0)}})),
                  "not a finite coordinate");
}

TEST(LoadMesh, NanVertexInBinaryPlyIsRejected) {
  const std::string dir = TestDir();
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, 0, std::numeric_limits<float>::quiet_NaN(), 0, 1, 0};
  ply.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
  const unsigned char n = 3;
  const int32_t idx[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(&n), 1);
  ply.append(reinterpret_cast<const char*>(idx), sizeof(idx));
  ExpectMeshError(Write(dir, "nan.ply", ply), "vertex 1 is not a finite coordinate");
  // The same file with a finite value loads (the layout above is right).
  std::string good = ply;
  const float one = 1.0f;
  good.replace(good.size() - 13 - 16, 4, reinterpret_cast<const char*>(&one), 4);
  EXPECT_EQ(LoadMesh(Write(dir, "good.ply", good)).num_triangles(), 1u);
}

TEST(LoadMesh, FaceIndexOutOfRange) {
  const std::string dir = TestDir();
  // CGAL's OFF reader rejects this itself; the message differs, the error not.
  ExpectMeshError(Write(dir, "index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
                  "");
  // CGAL's OBJ reader lets the index one past the end through: caught here.
  ExpectMeshError(Write(dir, "index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
                  "face index 4 is out of range (3 vertices so far; 1-based)");
  // Far past the end, zero, or too far back: the index and its line, not "a face
  // with 2 vertices".
  for (const char* face : {"f 1 2 99\n", "f 0 1 2\n", "f 1 2 -4\n"}) {
    const std::string obj =
        Write(dir, "far.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n") + face);
    try {
      LoadMesh(obj);
      ADD_FAILURE() << face;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 4) << e.what();
      EXPECT_NE(e.problem().find("is out of range"), std::string::npos) << e.what();
    }
  }
  // Negative (relative) indices within range are fine.
  EXPECT_NO_THROW(
      LoadMesh(Write(dir, "rel.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n")));
}

}  // namespace
}  // namespace vantage::geometry
