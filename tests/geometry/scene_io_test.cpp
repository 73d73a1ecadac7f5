#include "vantage/geometry/scene_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "scene_text.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/limits.hpp"

namespace vantage::geometry {
namespace {

namespace fs = std::filesystem;

// A small valid scene; tests change one thing in it. Keys appear once each so
// that Replace() below is unambiguous.
constexpr const char* kBase = R"(version: 1
name: base
rails:
  - id: r1
    vertices: [[0, 0], [4, 0], [4, 3]]
    height: 2.5
    inward: left
camera:
  hfov_deg: 60
  vfov_deg: 40
  depth_min: 0.5
  depth_max: 4
roi:
  step: 0.1
  boxes:
    - {min: [0, 0, 0.5], max: [4, 3, 2]}
)";

using testing::LineOf;
using testing::Replace;

std::string TestDir() { return testing::FreshTestDir("vantage_scene_io"); }

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Parses `text` (as "t.yaml") expecting an InputError at `line` for `field`
// whose problem contains `part`.
void ExpectError(const std::string& text, const std::string& field, int line,
                 const std::string& part, const std::string& base_dir = ".") {
  try {
    ParseScene(text, "t.yaml", base_dir);
    ADD_FAILURE() << "no error; expected " << field << ": " << part;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.problem().find(part), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), "t.yaml");
    const std::string prefix =
        "t.yaml:" + std::to_string(line) + ": " + (field.empty() ? "" : field + ": ");
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

// Replaces `from` by `to` and expects the error on the line where `to` starts,
// or on the line of `line_marker` when given.
void ExpectErrorAt(const std::string& from, const std::string& to,
                   const std::string& field, const std::string& part,
                   const std::string& line_marker = "") {
  const std::string text = Replace(kBase, from, to);
  ExpectError(text, field, LineOf(text, line_marker.empty() ? to : line_marker), part);
}

// --- Valid scenes ----------------------------------------------------------

TEST(ParseScene, BaseSceneValuesAndDefaults) {
  const Scene s = ParseScene(kBase, "t.yaml");
  EXPECT_EQ(s.name, "base");
  EXPECT_EQ(s.source_path, "t.yaml");
  ASSERT_EQ(s.rails.size(), 1u);
  const Rail& r = s.rails[0];
  EXPECT_EQ(r.id(), "r1");
  EXPECT_DOUBLE_EQ(r.length(), 7.0);
  EXPECT_FALSE(r.closed());
  EXPECT_EQ(r.inward(), InwardSide::kLeft);
  EXPECT_DOUBLE_EQ(r.corner_zone_m(), 0.05);
  for (const auto& v : r.vertices()) EXPECT_DOUBLE_EQ(v.z(), 2.5);
  EXPECT_NEAR(s.camera.hfov_rad, 60.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(s.camera.vfov_rad, 40.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.camera.min_depth_m, 0.5);
  EXPECT_DOUBLE_EQ(s.camera.max_depth_m, 4.0);
  EXPECT_EQ(s.camera.width_px, 640);
  EXPECT_EQ(s.camera.height_px, 480);
  EXPECT_FALSE(s.camera.explicit_reduced.has_value());
  EXPECT_DOUBLE_EQ(s.camera.tolerances.angle_rad, 0.0);
  // Without tolerances the derived reduced FOV is the full one.
  EXPECT_NEAR(s.camera.ReducedFov().tan_half_h, std::tan(DegToRad(30)), 1e-12);
  EXPECT_TRUE(s.room.empty());
  EXPECT_DOUBLE_EQ(s.roi.step_m, 0.1);
  ASSERT_EQ(s.roi.boxes.size(), 1u);
  EXPECT_EQ(s.roi.boxes[0].min, Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(s.roi.boxes[0].max, Eigen::Vector3d(4, 3, 2));
  EXPECT_FALSE(s.roi.octomap_file.has_value());
  const StateBounds defaults;
  EXPECT_DOUBLE_EQ(s.bounds.pitch_min, defaults.pitch_min);
  EXPECT_DOUBLE_EQ(s.bounds.yaw_offset_max, defaults.yaw_offset_max);
  EXPECT_EQ(s.requirements.k, 1);
  EXPECT_TRUE(s.requirements.occlusion);
  EXPECT_FALSE(s.requirements.face.enabled);
}

TEST(ParseScene, NameDefaultsToTheFileStem) {
  const Scene s = ParseScene(Replace(kBase, "name: base\n", ""), "dir/my-room.yaml");
  EXPECT_EQ(s.name, "my-room");
}

TEST(ParseScene, AnglesAreConvertedToRadians) {
  std::string text = kBase;
  text += R"(bounds:
  pitch_deg: [-5, 45]
  yaw_offset_deg: [-90, 60]
  readjust: {s_m: 0.25, pitch_deg: 9, yaw_deg: 18}
requirements:
  k: 3
  occlusion: false
  face: {max_angle_deg: 45, direction_step_deg: 5, height: 1.7}
)";
  text =
      Replace(text, "    inward: left\n", "    inward: left\n    corner_zone_m: 0.2\n");
  text = Replace(text, "  depth_max: 4\n",
                 "  depth_max: 4\n  resolution: [320, 240]\n"
                 "  tolerances: {angle_deg: 1.5, roll_deg: 0.5, translation_m: 0.02}\n");
  const Scene s = ParseScene(text, "t.yaml");
  const double d = std::numbers::pi / 180.0;
  EXPECT_NEAR(s.bounds.pitch_min, -5 * d, 1e-15);
  EXPECT_NEAR(s.bounds.pitch_max, 45 * d, 1e-15);
  EXPECT_NEAR(s.bounds.yaw_offset_min, -90 * d, 1e-15);
  EXPECT_NEAR(s.bounds.yaw_offset_max, 60 * d, 1e-15);
  EXPECT_DOUBLE_EQ(s.bounds.readjust_s_m, 0.25);
  EXPECT_NEAR(s.bounds.readjust_pitch, 9 * d, 1e-15);
  EXPECT_NEAR(s.bounds.readjust_yaw, 18 * d, 1e-15);
  EXPECT_EQ(s.requirements.k, 3);
  EXPECT_FALSE(s.requirements.occlusion);
  EXPECT_TRUE(s.requirements.face.enabled);  // a face block switches it on
  EXPECT_NEAR(s.requirements.face.max_angle_rad, 45 * d, 1e-15);
  EXPECT_NEAR(s.requirements.face.direction_step_rad, 5 * d, 1e-15);
  EXPECT_DOUBLE_EQ(s.requirements.face.height_m, 1.7);
  EXPECT_DOUBLE_EQ(s.rails[0].corner_zone_m(), 0.2);
  EXPECT_EQ(s.camera.width_px, 320);
  EXPECT_EQ(s.camera.height_px, 240);
  EXPECT_NEAR(s.camera.tolerances.angle_rad, 1.5 * d, 1e-15);
  EXPECT_NEAR(s.camera.tolerances.roll_rad, 0.5 * d, 1e-15);
  EXPECT_DOUBLE_EQ(s.camera.tolerances.translation_m, 0.02);
  // The derived reduced FOV follows the tolerances (eq. 1): 30 - 1.5 - 0.5 deg.
  EXPECT_NEAR(s.camera.ReducedFov().tan_half_h, std::tan(28 * d), 1e-12);
  EXPECT_DOUBLE_EQ(s.camera.ReducedFov().margin_y, 0.02);
}

TEST(ParseScene, RailWithPerVertexHeightsClosedRight) {
  const Scene s = ParseScene(
      Replace(
          kBase,
          "    vertices: [[0, 0], [4, 0], [4, 3]]\n    height: 2.5\n    inward: left\n",
          "    vertices: [[0, 0, 2], [2, 0, 2.2], [2, 1, 2.4]]\n    closed: true\n"
          "    inward: right\n"),
      "t.yaml");
  const Rail& r = s.rails[0];
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.inward(), InwardSide::kRight);
  EXPECT_NEAR(r.length(), 2 + 1 + std::sqrt(5.0), 1e-12);  // closing edge included
  EXPECT_DOUBLE_EQ(r.vertices()[1].z(), 2.2);
  EXPECT_DOUBLE_EQ(r.vertices()[2].z(), 2.4);
}

TEST(ParseScene, ClosedRailMayRepeatItsFirstVertex) {
  const Scene s =
      ParseScene(Replace(kBase, "[[0, 0], [4, 0], [4, 3]]",
                         "[[0, 0], [4, 0], [4, 3], [0, 0]]\n    closed: true"),
                 "t.yaml");
  EXPECT_DOUBLE_EQ(s.rails[0].length(), 12.0);
}

TEST(ParseScene, RoomShapesAndRoiShapes) {
  const std::string dir = TestDir();
  WriteFile(dir + "/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 2 0\nf 1 2 3\n");
  WriteFile(dir + "/map.bt", "# Octomap OcTree binary file\nid OcTree\n");
  std::string text = kBase;
  text += R"(room:
  boxes:
    - {name: a, center: [1, 2, 0.5], size: [2, 1, 1], yaw_deg: 90}
    - {min: [0, 0, 0], max: [1, 2, 3]}
  prisms:
    - {name: p, xy: [[0, 0], [1, 0], [0, 1]], z: [0, 2]}
  meshes:
    - {file: tri.obj, scale: 2, translate: [10, 0, 1], yaw_deg: 90}
    - {name: m2, file: tri.obj, scale: [1, 1, 3]}
)";
  text = Replace(text, "    - {min: [0, 0, 0.5], max: [4, 3, 2]}\n",
                 "    - {min: [0, 0, 0.5], max: [4, 3, 2]}\n"
                 "  polygons:\n    - {xy: [[0, 0], [2, 0], [2, 2], [0, 2]], z: [1, 1]}\n"
                 "  exclude:\n    - {min: [0, 0, 0], max: [1, 1, 1]}\n"
                 "  octomap: {file: map.bt, cells: occupied}\n");
  const Scene s = ParseScene(text, "t.yaml", dir);
  ASSERT_EQ(s.room.boxes.size(), 2u);
  EXPECT_EQ(s.room.boxes[0].name, "a");
  EXPECT_EQ(s.room.boxes[0].center, Eigen::Vector3d(1, 2, 0.5));
  EXPECT_EQ(s.room.boxes[0].half_extents, Eigen::Vector3d(1, 0.5, 0.5));
  EXPECT_NEAR(s.room.boxes[0].yaw, std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(s.room.boxes[1].name, "room.boxes[1]");
  EXPECT_EQ(s.room.boxes[1].center, Eigen::Vector3d(0.5, 1, 1.5));
  EXPECT_EQ(s.room.boxes[1].half_extents, Eigen::Vector3d(0.5, 1, 1.5));
  ASSERT_EQ(s.room.prisms.size(), 1u);
  EXPECT_EQ(s.room.prisms[0].xy.size(), 3u);
  EXPECT_DOUBLE_EQ(s.room.prisms[0].z_max, 2.0);
  ASSERT_EQ(s.room.meshes.size(), 2u);
  // scale 2, then +90 deg about z, then translate: (1,0,0) -> (2,0,0) -> (0,2,0) ->
  // (10,2,1).
  EXPECT_TRUE(s.room.meshes[0].vertices[1].isApprox(Eigen::Vector3f(10, 2, 1), 1e-6f));
  EXPECT_TRUE(s.room.meshes[0].vertices[2].isApprox(Eigen::Vector3f(6, 0, 1), 1e-6f));
  EXPECT_EQ(s.room.meshes[0].name, "tri.obj");
  EXPECT_EQ(s.room.meshes[1].name, "m2");
  EXPECT_EQ(s.room.meshes[1].num_triangles(), 1u);
  ASSERT_EQ(s.roi.polygons.size(), 1u);
  EXPECT_DOUBLE_EQ(s.roi.polygons[0].z_min, 1.0);  // a flat slice is allowed
  ASSERT_EQ(s.roi.exclusions.size(), 1u);
  EXPECT_EQ(s.roi.exclusions[0].center, Eigen::Vector3d(0.5, 0.5, 0.5));
  ASSERT_TRUE(s.roi.octomap_file.has_value());
  EXPECT_TRUE(fs::path(*s.roi.octomap_file).is_absolute());
  EXPECT_TRUE(fs::equivalent(*s.roi.octomap_file, dir + "/map.bt"));
  EXPECT_EQ(s.roi.octomap_cells, OctomapCells::kOccupied);
}

TEST(ParseScene, PolygonMayRepeatItsFirstVertex) {
  const Scene s =
      ParseScene(Replace(kBase, "    - {min: [0, 0, 0.5], max: [4, 3, 2]}\n",
                         "    - {min: [0, 0, 0.5], max: [4, 3, 2]}\n  polygons:\n"
                         "    - {xy: [[0, 0], [2, 0], [2, 2], [0, 0]], z: [0, 1]}\n"),
                 "t.yaml");
  ASSERT_EQ(s.roi.polygons.size(), 1u);
  EXPECT_EQ(s.roi.polygons[0].xy.size(), 3u);
}

TEST(ParseScene, ExplicitReducedFovIsUsed) {
  const Scene s = ParseScene(
      Replace(kBase, "  depth_max: 4\n",
              "  depth_max: 4\n  reduced_fov: {x_min: 0.6, x_max: 3.5, half_h_deg: 25,"
              " half_v_deg: 15, margin_y: 0.02, margin_z: 0.01}\n"),
      "t.yaml");
  ASSERT_TRUE(s.camera.explicit_reduced.has_value());
  const FovLimits f = s.camera.ReducedFov();
  EXPECT_DOUBLE_EQ(f.x_min, 0.6);
  EXPECT_DOUBLE_EQ(f.x_max, 3.5);
  EXPECT_NEAR(f.tan_half_h, std::tan(DegToRad(25)), 1e-15);
  EXPECT_NEAR(f.tan_half_v, std::tan(DegToRad(15)), 1e-15);
  EXPECT_DOUBLE_EQ(f.margin_y, 0.02);
  EXPECT_DOUBLE_EQ(f.margin_z, 0.01);
}

// The paper's lab (issue "Foundation"): 12.73 m rail, eq. 5 limits, bounds.
TEST(LoadScene, SeedLab) {
  const Scene s =
      LoadScene(std::string(VANTAGE_SOURCE_DIR) + "/examples/seed-lab/scene.yaml");
  EXPECT_EQ(s.name, "seed-lab");
  ASSERT_EQ(s.rails.size(), 1u);
  const Rail& r = s.rails[0];
  EXPECT_NEAR(r.length(), 12.73, 1e-12);
  EXPECT_FALSE(r.closed());
  EXPECT_EQ(r.inward(), InwardSide::kLeft);
  ASSERT_EQ(r.vertices().size(), 5u);
  EXPECT_EQ(r.vertices().front(), Eigen::Vector3d(0, 0, 2.55));
  EXPECT_EQ(r.vertices().back(), Eigen::Vector3d(0, 0.27, 2.55));
  EXPECT_NEAR(r.BaseYawAt(1.5), DegToRad(90), 1e-12);  // inward = towards the area

  const FovLimits f = s.camera.ReducedFov();
  ASSERT_TRUE(s.camera.explicit_reduced.has_value());
  EXPECT_DOUBLE_EQ(f.x_min, 0.49);
  EXPECT_DOUBLE_EQ(f.x_max, 4.37);
  EXPECT_NEAR(f.tan_half_h, std::tan(25.0 * std::numbers::pi / 180), 1e-15);
  EXPECT_NEAR(f.tan_half_v, std::tan(18.0 * std::numbers::pi / 180), 1e-15);
  EXPECT_DOUBLE_EQ(f.margin_y, 0.03);
  EXPECT_DOUBLE_EQ(f.margin_z, 0.03);
  // Eq. 5 spot checks: y = tan25 x - 0.03 at x = 2 is on the face.
  EXPECT_TRUE(f.Contains(2.0, std::tan(DegToRad(25)) * 2 - 0.03 - 1e-9, 0));
  EXPECT_FALSE(f.Contains(2.0, std::tan(DegToRad(25)) * 2 - 0.03 + 1e-9, 0));
  EXPECT_FALSE(f.Contains(0.48, 0, 0));

  EXPECT_NEAR(s.camera.hfov_rad, DegToRad(57), 1e-15);
  EXPECT_NEAR(s.camera.vfov_rad, DegToRad(43), 1e-15);
  EXPECT_DOUBLE_EQ(s.camera.min_depth_m, 0.45);
  EXPECT_DOUBLE_EQ(s.camera.max_depth_m, 4.5);
  EXPECT_NEAR(s.camera.tolerances.angle_rad, DegToRad(2), 1e-15);
  EXPECT_NEAR(s.camera.tolerances.roll_rad, DegToRad(1), 1e-15);
  EXPECT_DOUBLE_EQ(s.camera.tolerances.translation_m, 0.03);

  EXPECT_NEAR(s.bounds.pitch_min, DegToRad(10), 1e-15);
  EXPECT_NEAR(s.bounds.pitch_max, DegToRad(30), 1e-15);
  EXPECT_NEAR(s.bounds.yaw_offset_min, DegToRad(-70), 1e-15);
  EXPECT_NEAR(s.bounds.yaw_offset_max, DegToRad(70), 1e-15);
  EXPECT_DOUBLE_EQ(s.bounds.readjust_s_m, 0.5);
  EXPECT_NEAR(s.bounds.readjust_pitch, DegToRad(15), 1e-15);
  EXPECT_NEAR(s.bounds.readjust_yaw, DegToRad(15), 1e-15);

  EXPECT_DOUBLE_EQ(s.roi.step_m, 0.1);
  ASSERT_EQ(s.roi.boxes.size(), 1u);
  EXPECT_TRUE(s.roi.polygons.empty());
  const Eigen::Vector3d extent = s.roi.boxes[0].max - s.roi.boxes[0].min;
  EXPECT_EQ(s.roi.boxes[0].min, Eigen::Vector3d(0, 0, 0.7));
  EXPECT_NEAR(extent.x(), 3.0, 1e-12);
  EXPECT_NEAR(extent.y(), 3.5, 1e-12);
  EXPECT_NEAR(extent.z(), 1.8, 1e-12);
  EXPECT_EQ(s.requirements.k, 1);
  EXPECT_FALSE(s.requirements.face.enabled);
  EXPECT_TRUE(s.room.empty());
}

TEST(LoadScene, Office) {
  const Scene s =
      LoadScene(std::string(VANTAGE_SOURCE_DIR) + "/examples/office/scene.yaml");
  ASSERT_EQ(s.rails.size(), 2u);
  const Rail* walls = s.FindRail("walls");
  const Rail* pillar = s.FindRail("pillar");
  ASSERT_NE(walls, nullptr);
  ASSERT_NE(pillar, nullptr);
  EXPECT_NEAR(walls->length(), 7.9 + 3.9 + 4.0 + 3.0 + 3.9, 1e-12);
  EXPECT_FALSE(walls->closed());
  EXPECT_TRUE(pillar->closed());
  EXPECT_EQ(pillar->inward(), InwardSide::kRight);
  EXPECT_NEAR(pillar->length(), 2.0, 1e-12);
  EXPECT_NEAR(pillar->BaseYawAt(0.25), DegToRad(-90), 1e-12);  // south face looks south
  EXPECT_EQ(s.room.boxes.size(), 8u);
  EXPECT_EQ(s.room.prisms.size(), 1u);
  ASSERT_EQ(s.room.meshes.size(), 1u);
  const TriangleMesh& table = s.room.meshes[0];
  EXPECT_EQ(table.num_triangles(), 60u);
  // Rotated 90 deg and moved to (2.2, 5.2): the 1.2 m side now runs along y.
  Eigen::Vector3f lo = table.vertices[0], hi = table.vertices[0];
  for (const auto& v : table.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3f(1.85f, 4.6f, 0.0f), 1e-5f)) << lo.transpose();
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3f(2.55f, 5.8f, 0.75f), 1e-5f)) << hi.transpose();
  ASSERT_EQ(s.roi.polygons.size(), 1u);
  EXPECT_EQ(s.roi.polygons[0].xy.size(), 6u);
  EXPECT_EQ(s.roi.exclusions.size(), 2u);  // the door swing, under the table
  EXPECT_TRUE(s.requirements.occlusion);
  EXPECT_FALSE(s.camera.explicit_reduced.has_value());
  EXPECT_EQ(s.camera.ReducedFov().validate(), "");
  // Nothing solid on the rails themselves (a camera inside a wall sees nothing).
  for (const Rail& r : s.rails)
    for (double t = 0; t <= r.length(); t += 0.05)
      EXPECT_FALSE(s.room.InsideSolid(r.PositionAt(t))) << r.id() << " s=" << t;
}

// --- Bad input, one class per test -------------------------------------------

TEST(SceneErrors, MessageFormat) {
  try {
    ParseScene(Replace(kBase, "hfov_deg: 60", "hfov_deg: wide"), "lab.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lab.yaml:9: camera.hfov_deg: expected a number (got wide)");
  }
}

TEST(SceneErrors, UnknownKeysAnywhere) {
  ExpectErrorAt("rails:", "rail:", "rail", "did you mean \"rails\"");
  ExpectErrorAt("    height: 2.5", "    heigth: 2.5", "rails[0].heigth", "unknown key");
  ExpectErrorAt("  depth_max: 4", "  tolerances: {angel_deg: 2}\n  depth_max: 4",
                "camera.tolerances.angel_deg", "did you mean \"angle_deg\"");
  ExpectErrorAt("{min: [0, 0, 0.5], max: [4, 3, 2]}",
                "{min: [0, 0, 0.5], max: [4, 3, 2], colour: red}", "roi.boxes[0].colour",
                "expected one of: min, max");
  ExpectErrorAt("name: base", "whatever: 1\nname: base", "whatever", "unknown key");
}

TEST(SceneErrors, DuplicateKeys) {
  const std::string text =
      Replace(kBase, "  vfov_deg: 40\n", "  vfov_deg: 40\n  hfov_deg: 61\n");
  ExpectError(text, "camera.hfov_deg", LineOf(text, "hfov_deg: 61"), "duplicate key");
}

TEST(SceneErrors, WrongTypes) {
  ExpectErrorAt("hfov_deg: 60", "hfov_deg: \"60\"", "camera.hfov_deg",
                "expected a number");
  ExpectErrorAt("depth_min: 0.5", "depth_min: [0.5]", "camera.depth_min",
                "expected a number (got a list of 1 item)");
  ExpectErrorAt("vertices: [[0, 0], [4, 0], [4, 3]]", "vertices: {a: 1}",
                "rails[0].vertices", "expected a list (got a map)");
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[0, 0], [4, x], [4, 3]]",
                "rails[0].vertices[1][1]", "expected a number (got x)");
  ExpectErrorAt("    inward: left", "    closed: maybe\n    inward: left",
                "rails[0].closed", "expected true or false");
  ExpectErrorAt("    inward: left", "    inward: inside", "rails[0].inward",
                "expected one of: left, right");
  ExpectErrorAt("version: 1", "version: 1.0", "version", "expected an integer");
  ExpectErrorAt("  depth_max: 4", "  resolution: [640.5, 480]\n  depth_max: 4",
                "camera.resolution[0]", "expected an integer");
  ExpectErrorAt("  step: 0.1", "  step:", "roi.step", "expected a number (got nothing)");
  ExpectErrorAt("camera:", "bounds: {pitch_deg: 10}\ncamera:", "bounds.pitch_deg",
                "expected a list of 2 numbers");
  ExpectErrorAt("roi:", "requirements: {k: 1.5}\nroi:", "requirements.k",
                "expected an integer");
  ExpectErrorAt("camera:", "room: []\ncamera:", "room", "expected a map");
  ExpectError("- just\n- a list\n", "", 1, "expected a map");
}

TEST(SceneErrors, NanAndInf) {
  ExpectErrorAt("depth_max: 4", "depth_max: .nan", "camera.depth_max",
                "finite number (got .nan)");
  ExpectErrorAt("step: 0.1", "step: .inf", "roi.step", "finite number (got .inf)");
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[0, 0], [-.inf, 0], [4, 3]]",
                "rails[0].vertices[1][0]", "finite number");
  ExpectErrorAt("height: 2.5", "height: .NaN", "rails[0].height", "finite number");
  ExpectErrorAt("max: [4, 3, 2]", "max: [4, 3, .Inf]", "roi.boxes[0].max[2]",
                "finite number");
}

TEST(SceneErrors, StepNotPositive) {
  ExpectErrorAt("step: 0.1", "step: -0.1", "roi.step", "must be > 0 (got -0.1)");
  ExpectErrorAt("step: 0.1", "step: 0", "roi.step", "must be > 0 (got 0)");
  ExpectErrorAt("roi:", "requirements: {face: {direction_step_deg: 0}}\nroi:",
                "requirements.face.direction_step_deg", "must be in (0, 180]");
}

TEST(SceneErrors, EmptyRoi) {
  const std::string boxes = "  boxes:\n    - {min: [0, 0, 0.5], max: [4, 3, 2]}\n";
  std::string text = Replace(kBase, boxes, "");
  ExpectError(text, "roi", LineOf(text, "roi:"), "empty region of interest");
  text = Replace(
      kBase, boxes,
      "  boxes: []\n  polygons: []\n  exclude: [{min: [0, 0, 0], max: [1, 1, 1]}]\n");
  ExpectError(text, "roi", LineOf(text, "roi:"), "empty region of interest");
  ExpectErrorAt("max: [4, 3, 2]", "max: [4, 3, 0.4]", "roi.boxes[0].max",
                "max.z < min.z (got 0.4 < 0.5)");
  ExpectErrorAt("max: [4, 3, 2]", "max: [-1, 3, 2]", "roi.boxes[0].max", "max.x < min.x");
  text = Replace(kBase, boxes,
                 "  polygons:\n    - xy: [[0, 0], [1, 0], [1, 1]]\n      z: [2, 1]\n");
  ExpectError(text, "roi.polygons[0].z", LineOf(text, "z: [2, 1]"), "the range is empty");
}

TEST(SceneErrors, RailTooFewVerticesOrZeroLength) {
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[0, 0]]", "rails[0].vertices",
                "at least 2 vertices (got a list of 1 item)");
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[1, 1], [1, 1], [1, 1]]",
                "rails[0].vertices", "zero length");
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]\n    height: 2.5", "[[1, 1, 1], [1, 1, 2]]",
                "rails[0].vertices", "zero length");
  // A repeated vertex makes an edge with no direction.
  std::string text = Replace(kBase, "[[0, 0], [4, 0], [4, 3]]",
                             "[[0, 0], [4, 0],\n                [4, 0], [4, 3]]");
  ExpectError(text, "rails[0].vertices[2]", LineOf(text, "[4, 0], [4, 3]]"),
              "zero-length edge");
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[0, 0], [4, 0]]\n    closed: true",
                "rails[0].vertices", "at least 3 distinct vertices");
  const std::string rail =
      "  - id: r1\n    vertices: [[0, 0], [4, 0], [4, 3]]\n    height: 2.5\n    inward: "
      "left\n";
  text = Replace(kBase, rail, "");
  text = Replace(text, "rails:\n", "rails: []\n");
  ExpectError(text, "rails", LineOf(text, "rails:"), "at least 1 item");
  ExpectErrorAt("    inward: left", "    corner_zone_m: 1.6\n    inward: left",
                "rails[0].corner_zone_m", "half the shortest edge");
}

TEST(SceneErrors, RailShapeConflicts) {
  ExpectErrorAt("    height: 2.5\n", "", "rails[0].vertices", "give the rail's `height`",
                "vertices:");
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[0, 0], [4, 0, 1], [4, 3]]",
                "rails[0].vertices[1]", "mixes");
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]\n    height: 2.5",
                "[[0, 0, 1], [4, 0, 1]]\n    height: 2.5", "rails[0].height", "conflicts",
                "height:");
  ExpectErrorAt("    inward: left\n",
                "    inward: left\n  - id: r1\n    vertices: [[0, 0], [1, 0]]\n"
                "    height: 1\n    inward: right\n",
                "rails[1]", "duplicate rail id (got \"r1\", also used on line 4)",
                "  - id: r1\n    vertices: [[0, 0], [1, 0]]");
}

TEST(SceneErrors, FovOutOfRange) {
  ExpectErrorAt("hfov_deg: 60", "hfov_deg: 180", "camera.hfov_deg",
                "must be in (0, 180) deg (got 180)");
  ExpectErrorAt("hfov_deg: 60", "hfov_deg: 0", "camera.hfov_deg",
                "must be in (0, 180) deg");
  ExpectErrorAt("vfov_deg: 40", "vfov_deg: -5", "camera.vfov_deg",
                "must be in (0, 180) deg");
  ExpectErrorAt("vfov_deg: 40", "vfov_deg: 270", "camera.vfov_deg",
                "must be in (0, 180) deg");
  ExpectErrorAt("  depth_max: 4",
                "  reduced_fov: {x_min: 1, x_max: 3, "
                "half_h_deg: 90, half_v_deg: 10}\n  depth_max: 4",
                "camera.reduced_fov.half_h_deg", "must be in (0, 90) deg");
  // Explicit limits must lie inside the full FOV.
  ExpectErrorAt("  depth_max: 4",
                "  reduced_fov: {x_min: 1, x_max: 3, "
                "half_h_deg: 31, half_v_deg: 10}\n  depth_max: 4",
                "camera.reduced_fov.half_h_deg", "must be <= hfov_deg / 2 (got 31 > 30)");
}

TEST(SceneErrors, DepthRangeInvalid) {
  ExpectErrorAt("depth_max: 4", "depth_max: 0.5", "camera.depth_max",
                "must exceed depth_min (got 0.5 <= 0.5)");
  ExpectErrorAt("depth_min: 0.5", "depth_min: -0.1", "camera.depth_min", "must be >= 0");
  ExpectErrorAt("  depth_max: 4",
                "  reduced_fov: {x_min: 0.4, x_max: 3, "
                "half_h_deg: 20, half_v_deg: 10}\n  depth_max: 4",
                "camera.reduced_fov.x_min", "must be >= camera.depth_min");
  ExpectErrorAt("  depth_max: 4",
                "  reduced_fov: {x_min: 2, x_max: 1, "
                "half_h_deg: 20, half_v_deg: 10}\n  depth_max: 4",
                "camera.reduced_fov.x_max", "must exceed x_min");
}

TEST(SceneErrors, TolerancesInvalid) {
  ExpectErrorAt("  depth_max: 4", "  tolerances: {angle_deg: -1}\n  depth_max: 4",
                "camera.tolerances.angle_deg", "must be >= 0 (got -1)");
  ExpectErrorAt("  depth_max: 4", "  tolerances: {translation_m: -0.01}\n  depth_max: 4",
                "camera.tolerances.translation_m", "must be >= 0");
  ExpectErrorAt("  depth_max: 4", "  tolerances: {roll_deg: -2}\n  depth_max: 4",
                "camera.tolerances.roll_deg", "must be >= 0");
}

// CameraModel::validate() is consulted: tolerances that eat the whole FOV.
TEST(SceneErrors, CameraModelValidation) {
  std::string text =
      Replace(kBase, "  depth_max: 4\n",
              "  depth_max: 4\n  tolerances: {angle_deg: 20, roll_deg: 10}\n");
  ExpectError(text, "camera", LineOf(text, "camera:"), "half angles must be positive");
  text = Replace(kBase, "  depth_max: 4\n",
                 "  depth_max: 4\n  reduced_fov: {x_min: 1, x_max: 2, half_h_deg: 1, "
                 "half_v_deg: 1, margin_y: 1}\n");
  ExpectError(text, "camera", LineOf(text, "camera:"), "empty field of view");
}

TEST(SceneErrors, MissingMeshFile) {
  const std::string dir = TestDir();
  const std::string text =
      std::string(kBase) + "room:\n  meshes:\n    - {file: nowhere/chair.obj}\n";
  ExpectError(text, "room.meshes[0].file", LineOf(text, "{file: nowhere"),
              "file not found (got \"nowhere/chair.obj\")", dir);
}

TEST(SceneErrors, DegenerateMesh) {
  const std::string dir = TestDir();
  WriteFile(dir + "/flat.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n");
  WriteFile(dir + "/good.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::string text = std::string(kBase) + "room:\n  meshes:\n    - {file: flat.obj}\n";
  ExpectError(text, "room.meshes[0].file", LineOf(text, "{file: flat"), "degenerate mesh",
              dir);
  text = std::string(kBase) + "room:\n  meshes:\n    - {file: good.obj, scale: 0}\n";
  ExpectError(text, "room.meshes[0].scale", LineOf(text, "{file: good"), "must be > 0",
              dir);
  text = std::string(kBase) +
         "room:\n  meshes:\n    - {file: good.obj, scale: [1, -1, 1]}\n";
  ExpectError(text, "room.meshes[0].scale", LineOf(text, "{file: good"), "must be > 0",
              dir);
}

TEST(SceneErrors, PolygonNotSimpleOrTooSmall) {
  const std::string boxes = "  boxes:\n    - {min: [0, 0, 0.5], max: [4, 3, 2]}\n";
  // A bow tie.
  std::string text = Replace(
      kBase, boxes,
      "  polygons:\n    - z: [0, 1]\n      xy: [[0, 0], [1, 1], [1, 0], [0, 1]]\n");
  ExpectError(text, "roi.polygons[0].xy", LineOf(text, "xy: [[0, 0], [1, 1]"),
              "not simple");
  text = Replace(kBase, boxes, "  polygons:\n    - {xy: [[0, 0], [1, 1]], z: [0, 1]}\n");
  ExpectError(text, "roi.polygons[0].xy", LineOf(text, "{xy:"), "at least 3 vertices");
  // Repeated vertex, all collinear.
  text =
      Replace(kBase, boxes,
              "  polygons:\n    - {xy: [[0, 0], [1, 0], [1, 0], [0, 1]], z: [0, 1]}\n");
  ExpectError(text, "roi.polygons[0].xy", LineOf(text, "{xy:"), "not simple");
  text = Replace(kBase, boxes,
                 "  polygons:\n    - {xy: [[0, 0], [1, 0], [2, 0]], z: [0, 1]}\n");
  ExpectError(text, "roi.polygons[0].xy", LineOf(text, "{xy:"), "not simple");
  // Room prisms use the same check, and need a positive height.
  text = std::string(kBase) +
         "room:\n  prisms:\n    - {xy: [[0, 0], [2, 2], [2, 0], [0, 2]], z: [0, 1]}\n";
  ExpectError(text, "room.prisms[0].xy", LineOf(text, "{xy:"), "not simple");
  text = std::string(kBase) +
         "room:\n  prisms:\n    - {xy: [[0, 0], [2, 0], [0, 2]], z: [1, 1]}\n";
  ExpectError(text, "room.prisms[0].z", LineOf(text, "{xy:"), "the range is empty");
}

TEST(SceneErrors, BadRoomBoxes) {
  std::string text = std::string(kBase) +
                     "room:\n  boxes:\n    - {center: [0, 0, 0], size: [1, 0, 1]}\n";
  ExpectError(text, "room.boxes[0].size", LineOf(text, "{center"),
              "every size must be > 0");
  text = std::string(kBase) +
         "room:\n  boxes:\n    - {center: [0, 0, 0], min: [0, 0, 0], max: [1, 1, 1]}\n";
  ExpectError(text, "room.boxes[0]", LineOf(text, "{center"), "not both");
  text = std::string(kBase) + "room:\n  boxes:\n    - {name: x}\n";
  ExpectError(text, "room.boxes[0]", LineOf(text, "{name"), "needs center and size");
  text = std::string(kBase) + "room:\n  boxes:\n    - {min: [0, 0, 0], max: [1, 1, 0]}\n";
  ExpectError(text, "room.boxes[0].max", LineOf(text, "{min: [0, 0, 0], max: [1, 1, 0]}"),
              "max.z must exceed min.z (got 0 <= 0)");
  text = std::string(kBase) + "room:\n  boxes:\n    - {center: [0, 0, 0]}\n";
  ExpectError(text, "room.boxes[0].size", LineOf(text, "{center"),
              "required key is missing");
}

TEST(SceneErrors, MissingRequiredSections) {
  const std::string camera =
      "camera:\n  hfov_deg: 60\n  vfov_deg: 40\n  depth_min: 0.5\n  depth_max: 4\n";
  ExpectError(Replace(kBase, camera, ""), "camera", 1, "required key is missing");
  ExpectError(Replace(kBase, "version: 1\n", ""), "version", 1,
              "required key is missing");
  const std::string text = Replace(kBase, "  hfov_deg: 60\n", "");
  ExpectError(text, "camera.hfov_deg", LineOf(text, "camera:"),
              "required key is missing");
  ExpectErrorAt("    inward: left", "    closed: false", "rails[0].inward",
                "required key is missing", "- id: r1");
  ExpectError("", "", 1, "empty");
  ExpectError("# only a comment\n", "", 1, "empty");
}

TEST(SceneErrors, Octomap) {
  const std::string dir = TestDir();
  WriteFile(dir + "/wrong.bt", "not an octree\n");
  WriteFile(dir + "/map.txt", "# Octomap OcTree binary file\n");
  const std::string boxes = "  boxes:\n    - {min: [0, 0, 0.5], max: [4, 3, 2]}\n";
  std::string text = Replace(kBase, boxes, "  octomap: {file: missing.bt}\n");
  ExpectError(text, "roi.octomap.file", LineOf(text, "octomap:"),
              "file not found (got \"missing.bt\")", dir);
  text = Replace(kBase, boxes, "  octomap: {file: wrong.bt}\n");
  ExpectError(text, "roi.octomap.file", LineOf(text, "octomap:"),
              "not an OctoMap .bt file", dir);
  text = Replace(kBase, boxes, "  octomap: {file: map.txt}\n");
  ExpectError(text, "roi.octomap.file", LineOf(text, "octomap:"),
              "expected an OctoMap .bt or .ot", dir);
  WriteFile(dir + "/map.ot", "# Octomap OcTree file\n");
  text = Replace(kBase, boxes, "  octomap: {file: map.ot, cells: solid}\n");
  ExpectError(text, "roi.octomap.cells", LineOf(text, "octomap:"),
              "expected one of: free, occupied", dir);
  // An octomap alone is a non-empty ROI; cells default to free.
  const Scene s =
      ParseScene(Replace(kBase, boxes, "  octomap: {file: map.ot}\n"), "t.yaml", dir);
  EXPECT_EQ(s.roi.octomap_cells, OctomapCells::kFree);
}

TEST(SceneErrors, VersionUnitsAndSyntax) {
  ExpectErrorAt("version: 1", "version: 2", "version",
                "unsupported scene format version, expected 1 (got 2)");
  ExpectErrorAt("name: base", "units: {length: cm}\nname: base", "units.length",
                "expected one of: m (got cm)");
  ExpectErrorAt("name: base", "units: {angle: rad}\nname: base", "units.angle",
                "expected one of: deg");
  const std::string text = Replace(kBase, "  vfov_deg: 40\n", "  vfov_deg: [40\n");
  try {
    ParseScene(text, "t.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("YAML syntax error"), std::string::npos) << e.what();
    EXPECT_GE(e.line(), LineOf(text, "vfov_deg: [40"));
  }
}

TEST(LoadScene, MissingFileAndRelativePaths) {
  const std::string dir = TestDir();
  try {
    LoadScene(dir + "/none.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir + "/none.yaml");
    EXPECT_NE(e.problem().find("cannot open"), std::string::npos);
  }
  // Mesh paths resolve against the scene file's folder, not the working directory.
  fs::create_directories(dir + "/scene/meshes");
  WriteFile(dir + "/scene/meshes/t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  WriteFile(dir + "/scene/s.yaml",
            std::string(kBase) + "room:\n  meshes:\n    - {file: meshes/t.obj}\n");
  const Scene s = LoadScene(dir + "/scene/s.yaml");
  ASSERT_EQ(s.room.meshes.size(), 1u);
  EXPECT_EQ(s.source_path, dir + "/scene/s.yaml");
  // Errors from a loaded file name that file.
  WriteFile(dir + "/scene/bad.yaml", Replace(kBase, "step: 0.1", "step: -1"));
  try {
    LoadScene(dir + "/scene/bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir + "/scene/bad.yaml");
    EXPECT_EQ(e.line(), LineOf(kBase, "step: 0.1"));
  }
}

// --- Per-rail bounds and mounting surfaces ---------------------------------

// kBase with a global bounds block, rail bounds and a ceiling and a wall patch.
std::string MountScene() {
  std::string text = Replace(kBase, "    inward: left\n", R"(    inward: left
    bounds: {pitch_deg: [20, 25]}
)");
  text += R"(bounds:
  pitch_deg: [5, 40]
  yaw_offset_deg: [-50, 50]
surfaces:
  - id: ceiling
    ceiling: {xy: [[0, 0], [4, 0], [4, 3], [0, 3]], z: 2.9}
    spacing_m: 0.5
    yaw_ref_deg: 90
  - id: patch
    corners: [[0, 1, 1], [0, 3, 1], [0, 3, 2.5], [0, 1, 2.5]]
    bounds:
      yaw_offset_deg: [-10, 10]
)";
  return text;
}

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(ParseScene, RailBoundsFallBackToTheGlobalOnes) {
  const Scene s = ParseScene(MountScene(), "t.yaml");
  ASSERT_EQ(s.rail_bounds.size(), 1u);
  EXPECT_NEAR(s.RailBounds(0).pitch_min, 20 * kDeg, 1e-15);
  EXPECT_NEAR(s.RailBounds(0).pitch_max, 25 * kDeg, 1e-15);
  // Not given on the rail: the global yaw range.
  EXPECT_NEAR(s.RailBounds(0).yaw_offset_min, -50 * kDeg, 1e-15);
  EXPECT_NEAR(s.RailBounds(0).yaw_offset_max, 50 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(s.RailBounds(0).readjust_s_m, s.bounds.readjust_s_m);
  // A rail without a block has exactly the global bounds.
  const Scene plain = ParseScene(kBase, "t.yaml");
  ASSERT_EQ(plain.rail_bounds.size(), 1u);
  EXPECT_DOUBLE_EQ(plain.RailBounds(0).pitch_max, plain.bounds.pitch_max);
  EXPECT_TRUE(plain.surfaces.empty());
}

TEST(ParseScene, SurfacesWithTheirDefaults) {
  const Scene s = ParseScene(MountScene(), "t.yaml");
  ASSERT_EQ(s.surfaces.size(), 2u);
  const Surface& c = s.surfaces[0];
  EXPECT_EQ(c.id(), "ceiling");
  EXPECT_EQ(c.kind(), SurfaceKind::kCeiling);
  EXPECT_DOUBLE_EQ(c.spacing_m(), 0.5);
  EXPECT_NEAR(c.base_yaw(), 90 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(c.origin().z(), 2.9);
  // A ceiling looks down by default: pitch 60-90, any yaw.
  EXPECT_NEAR(s.SurfaceBounds(0).pitch_min, 60 * kDeg, 1e-15);
  EXPECT_NEAR(s.SurfaceBounds(0).pitch_max, 90 * kDeg, 1e-15);
  EXPECT_NEAR(s.SurfaceBounds(0).yaw_offset_min, -180 * kDeg, 1e-15);
  const Surface& w = s.surfaces[1];
  EXPECT_EQ(w.kind(), SurfaceKind::kPatch);
  EXPECT_DOUBLE_EQ(w.spacing_m(), 0.5);  // the default
  EXPECT_TRUE(w.normal().isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  // A patch takes the global bounds, here with its own yaw range.
  EXPECT_NEAR(s.SurfaceBounds(1).pitch_min, 5 * kDeg, 1e-15);
  EXPECT_NEAR(s.SurfaceBounds(1).yaw_offset_max, 10 * kDeg, 1e-15);
  EXPECT_EQ(s.FindSurface("patch"), &s.surfaces[1]);
  EXPECT_EQ(s.SurfaceIndex("none"), -1);
}

// Replaces `from` in MountScene() and expects the error on the line of
// `line_marker` (default: where `to` starts).
void ExpectMountError(const std::string& from, const std::string& to,
                      const std::string& field, const std::string& part,
                      const std::string& line_marker = "") {
  const std::string text = Replace(MountScene(), from, to);
  ExpectError(text, field, LineOf(text, line_marker.empty() ? to : line_marker), part);
}

TEST(ParseSceneErrors, RailBounds) {
  ExpectMountError("bounds: {pitch_deg: [20, 25]}", "bounds: {pitch_deg: [25, 20]}",
                   "rails[0].bounds.pitch_deg", "the range is empty");
  ExpectMountError("bounds: {pitch_deg: [20, 25]}", "bounds: {pitch_deg: [20, 95]}",
                   "rails[0].bounds.pitch_deg", "must lie within [-90, 90]");
  ExpectMountError("bounds: {pitch_deg: [20, 25]}", "bounds: {pitch: [20, 25]}",
                   "rails[0].bounds.pitch", "unknown key");
  ExpectMountError("bounds: {pitch_deg: [20, 25]}", "bounds: [20, 25]", "rails[0].bounds",
                   "expected a map");
}

TEST(ParseSceneErrors, Surfaces) {
  // A wall patch whose fourth corner is off the plane of the others.
  ExpectMountError("[0, 1, 2.5]]", "[0.2, 1, 2.5]]", "surfaces[1].corners",
                   "not in one plane", "corners:");
  // Degenerate: collinear corners, too few corners, crossing edges.
  ExpectMountError("corners: [[0, 1, 1], [0, 3, 1], [0, 3, 2.5], [0, 1, 2.5]]",
                   "corners: [[0, 3, 1], [0, 2, 1], [0, 1, 1]]", "surfaces[1].corners",
                   "collinear");
  ExpectMountError("corners: [[0, 1, 1], [0, 3, 1], [0, 3, 2.5], [0, 1, 2.5]]",
                   "corners: [[0, 3, 1], [0, 1, 1]]", "surfaces[1].corners",
                   "at least 3 corners");
  ExpectMountError("corners: [[0, 1, 1], [0, 3, 1], [0, 3, 2.5], [0, 1, 2.5]]",
                   "corners: [[0, 0, 1], [0, 4, 1], [0, 1, 3], [0, 3, 3]]",
                   "surfaces[1].corners", "not simple");
  // A degenerate ceiling polygon: no area, or edges that cross.
  ExpectMountError("[[0, 0], [4, 0], [4, 3], [0, 3]], z: 2.9",
                   "[[0, 0], [4, 0], [8, 0]], z: 2.9", "surfaces[0].ceiling.xy", "",
                   "ceiling:");
  ExpectMountError("[[0, 0], [4, 0], [4, 3], [0, 3]], z: 2.9",
                   "[[0, 0], [4, 3], [4, 0], [0, 3]], z: 2.9", "surfaces[0].ceiling.xy",
                   "not simple", "ceiling:");
  // Spacing: zero, negative, too fine for the memory budget.
  ExpectMountError("spacing_m: 0.5", "spacing_m: 0", "surfaces[0].spacing_m",
                   "must be > 0");
  ExpectMountError("spacing_m: 0.5", "spacing_m: -1", "surfaces[0].spacing_m",
                   "must be > 0");
  ExpectMountError("spacing_m: 0.5", "spacing_m: 0.0000001", "surfaces[0].spacing_m",
                   "over the limit");
  // Bounds.
  ExpectMountError("      yaw_offset_deg: [-10, 10]", "      yaw_offset_deg: [10, -10]",
                   "surfaces[1].bounds.yaw_offset_deg", "the range is empty");
  ExpectMountError("      yaw_offset_deg: [-10, 10]", "      yaw_offset_deg: [-10, 200]",
                   "surfaces[1].bounds.yaw_offset_deg", "must lie within [-180, 180]");
  // Shape keys.
  ExpectMountError("    ceiling: {xy: [[0, 0], [4, 0], [4, 3], [0, 3]], z: 2.9}\n", "",
                   "surfaces[0]", "needs `ceiling: {xy, z}` or `corners",
                   "- id: ceiling");
  ExpectMountError("    spacing_m: 0.5\n",
                   "    spacing_m: 0.5\n    corners: [[0, 0, 1], [1, 0, 1], [1, 0, 2]]\n",
                   "surfaces[0]", "not both", "- id: ceiling");
  ExpectMountError("z: 2.9}", "z: 2.9, height: 3}", "surfaces[0].ceiling.height",
                   "unknown key", "ceiling:");
  ExpectMountError("xy: [[0, 0], [4, 0], [4, 3], [0, 3]], z: 2.9}",
                   "xy: [[0, 0], [4, 0], [4, 3], [0, 3]]}", "surfaces[0].ceiling.z",
                   "required key is missing", "ceiling:");
  ExpectMountError("    yaw_ref_deg: 90", "    yaw_ref: 90", "surfaces[0].yaw_ref",
                   "unknown key");
  // Ids: duplicate, or shared with a rail.
  ExpectMountError("  - id: patch", "  - id: ceiling", "surfaces[1]",
                   "duplicate surface id", "  - id: ceiling\n    corners");
  ExpectMountError("  - id: patch", "  - id: r1", "surfaces[1]", "also a rail id",
                   "  - id: r1\n    corners");
  const std::string not_a_list = std::string(kBase) + "surfaces: {id: x}\n";
  ExpectError(not_a_list, "surfaces", LineOf(not_a_list, "surfaces:"), "expected a list");
}

}  // namespace
// --- Resource limits (docs/resources.md) ---------------------------------------

TEST(SceneErrors, CoordinatesBeyondTheLimitAreRefusedWhereTheyAre) {
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[0, 0], [1e6, 0]]", "rails[0].vertices[1]",
                "must lie within +-10000 m (got [1e+06, 0])");
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[0, 0], [1e20, 0], [1e20, 1e20]]",
                "rails[0].vertices[1]", "must lie within +-10000 m (got [1e+20, 0])");
  ExpectErrorAt("height: 2.5", "height: -1e308", "rails[0].height",
                "must lie within +-10000 m (got [-1e+308])");
  ExpectErrorAt("max: [4, 3, 2]", "max: [1e308, 3, 2]", "roi.boxes[0].max",
                "must lie within +-10000 m");
}

TEST(SceneErrors, RailThatDoublesBackOrHasAnEdgeInsideItsCornerZones) {
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[0, 0], [4, 0], [1, 0]]",
                "rails[0].vertices[2]", "doubles back on itself at vertex 1");
  // The default corner zone (0.05 m) applies as a given one does.
  ExpectErrorAt("[[0, 0], [4, 0], [4, 3]]", "[[0, 0], [4, 0], [4, 1e-12]]",
                "rails[0].vertices[2]", "shorter than twice the corner zone");
}

TEST(SceneErrors, RoiGridBeyondTheMemoryBudgetIsRefusedAtTheStep) {
  SetMemoryBudgetBytes(size_t{64} << 20);  // 524 288 points at 128 B
  const std::string text = Replace(kBase, "step: 0.1", "step: 0.01");
  ExpectError(text, "roi.step", LineOf(text, "step: 0.01"),
              "the ROI grid would have 1.82259e+07 points (401 x 301 x 151 at step "
              "0.01 m), over the limit of 524288 for the memory budget 64.0 MiB");
  EXPECT_NO_THROW(ParseScene(kBase, "t.yaml"));  // 41 x 31 x 16 points fit
  const std::string face =
      std::string(kBase) + "requirements:\n  face:\n    direction_step_deg: 1e-6\n";
  ExpectError(face, "requirements.face.direction_step_deg",
              LineOf(face, "direction_step_deg"),
              "face elements (3.6e+08 directions x 1271 columns), over the limit of "
              "2097152");
  SetMemoryBudgetBytes(DefaultMemoryBudgetBytes());
}

// A grid too big even at the paper's 0.1 m step is the fault of a shape's
// extent: the error names the corner (or vertex) that spans it, on its line.
TEST(SceneErrors, RoiGridTooBigBecauseOfAShapeBlamesItsCorner) {
  SetMemoryBudgetBytes(size_t{64} << 20);  // 524 288 points at 128 B
  // A second box 9 km away: without it the grid fits.
  const std::string far = Replace(kBase, "    - {min: [0, 0, 0.5], max: [4, 3, 2]}\n",
                                  "    - {min: [0, 0, 0.5], max: [4, 3, 2]}\n    - {min: "
                                  "[9000, 0, 0.5], max: [9001, 1, "
                                  "2]}\n");
  ExpectError(far, "roi.boxes[1].max", LineOf(far, "9000"),
              "the ROI grid would have 4.46455e+07 points (90011 x 31 x 16 at step 0.1 "
              "m), over the limit of 524288 for the memory budget 64.0 MiB at 128 B per "
              "point; this shape spans 1 x 1 x 1.5 m (got [9001, 1, 2]): the ROI is far "
              "larger than a room");
  // One box whose corner is far out: the corner, not the step.
  ExpectErrorAt(
      "max: [4, 3, 2]", "max: [4, 3, 2]}\n    - {min: [-5000, 0, 0], max: [0, 1, 1]",
      "roi.boxes[1].min", "this shape spans 5000 x 1 x 1 m (got [-5000, 0, 0])", "-5000");
  // A polygon vertex far out is blamed at the vertex.
  const std::string poly = std::string(kBase) +
                           "  polygons:\n    - xy: [[0, 0], [1, 0], [8000, 1]]\n"
                           "      z: [0.5, 1]\n";
  ExpectError(poly, "roi.polygons[0].xy[2]", LineOf(poly, "[[0, 0], [1, 0]"),
              "this shape spans 8000 x 1 x 0.5 m (got [8000, 1])");
  SetMemoryBudgetBytes(DefaultMemoryBudgetBytes());
}

// --- Scan meshes: up axis, unit, triangle budget ---------------------------

// kBase with `room: {meshes: [<entry>]}`.
std::string WithMesh(const std::string& entry) {
  return Replace(kBase, "camera:", "room:\n  meshes:\n    - " + entry + "\ncamera:");
}

// An OBJ of a bumpy 2 x 1.5 m patch at z 0.5-0.7 m, `n` x `n` cells, written
// z-up in metres or y-up in millimetres (the same surface).
std::string PatchObj(int n, bool y_up_mm) {
  std::string obj;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = 0.3 + 2.0 * i / n, y = 0.2 + 1.5 * j / n;
      const double z = 0.6 + 0.1 * std::sin(3 * x) * std::cos(4 * y);
      char line[96];
      if (y_up_mm)
        std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", 1000 * x, 1000 * z,
                      -1000 * y);
      else
        std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", x, y, z);
      obj += line;
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = 1 + j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " +
             std::to_string(c) + " " + std::to_string(d) + "\n";
    }
  return obj;
}

TEST(ParseScene, YUpMillimetreMeshEqualsTheZUpMetreOne) {
  const std::string dir = TestDir();
  WriteFile(dir + "/zup.obj", PatchObj(8, false));
  WriteFile(dir + "/yup.obj", PatchObj(8, true));
  const Scene z = ParseScene(WithMesh("{file: zup.obj}"), "t.yaml", dir);
  const Scene y = ParseScene(WithMesh("{file: yup.obj, up: y, unit: mm}"), "t.yaml", dir);
  const TriangleMesh& a = z.room.meshes[0];
  const TriangleMesh& b = y.room.meshes[0];
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles, b.triangles);
  for (size_t i = 0; i < a.vertices.size(); ++i)
    EXPECT_LT((a.vertices[i] - b.vertices[i]).norm(), 1e-6f)
        << i << ": " << a.vertices[i].transpose() << " vs " << b.vertices[i].transpose();
  // Centimetres, and the placement after the conversion (world frame, metres).
  WriteFile(dir + "/cm.obj", "v 0 0 0\nv 100 0 0\nv 0 0 50\nf 1 2 3\n");
  const Scene cm = ParseScene(
      WithMesh("{file: cm.obj, up: y, unit: cm, translate: [1, 2, 3]}"), "t.yaml", dir);
  const auto& v = cm.room.meshes[0].vertices;
  EXPECT_EQ(v[1], Eigen::Vector3f(2, 2, 3));
  EXPECT_EQ(v[2], Eigen::Vector3f(1, 1.5, 3));  // file +z is world -y
  ASSERT_EQ(cm.room.mesh_files.size(), 1u);
  EXPECT_EQ(cm.room.mesh_files[0].file_triangles, 1u);
  EXPECT_EQ(cm.room.mesh_files[0].deviation_m, 0.0);
}

TEST(ParseScene, HugeMeshIsDecimatedToItsBudget) {
  const std::string dir = TestDir();
  WriteFile(dir + "/scan.obj", PatchObj(60, true));  // 7 200 triangles
  const Scene s = ParseScene(
      WithMesh("{file: scan.obj, up: y, unit: mm, max_triangles: 500}"), "t.yaml", dir);
  const TriangleMesh& m = s.room.meshes[0];
  EXPECT_LE(m.num_triangles(), 500u);
  ASSERT_EQ(s.room.mesh_files.size(), 1u);
  EXPECT_EQ(s.room.mesh_files[0].file_triangles, 7200u);
  EXPECT_GT(s.room.mesh_files[0].deviation_m, 0.0);
  EXPECT_LT(s.room.mesh_files[0].deviation_m, 0.02);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (const auto& p : m.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  EXPECT_LT((lo - Eigen::Vector3f(0.3f, 0.2f, lo.z())).norm(), 0.01f) << lo.transpose();
  EXPECT_LT((hi - Eigen::Vector3f(2.3f, 1.7f, hi.z())).norm(), 0.01f) << hi.transpose();
  EXPECT_GT(lo.z(), 0.49f);
  EXPECT_LT(hi.z(), 0.71f);
  // Under the default budget (200 000) the same file is kept whole.
  const Scene whole = ParseScene(WithMesh("{file: scan.obj}"), "t.yaml", dir);
  EXPECT_EQ(whole.room.meshes[0].num_triangles(), 7200u);
}

TEST(SceneErrors, MeshUpUnitAndBudgetKeys) {
  const std::string dir = TestDir();
  WriteFile(dir + "/m.obj", PatchObj(2, false));
  auto expect = [&](const std::string& entry, const std::string& field,
                    const std::string& part) {
    const std::string text = WithMesh(entry);
    ExpectError(text, field, LineOf(text, "    - {file"), part, dir);
  };
  expect("{file: m.obj, up: x}", "room.meshes[0].up", "expected one of: z, y (got x)");
  expect("{file: m.obj, unit: inch}", "room.meshes[0].unit",
         "expected one of: m, cm, mm (got inch)");
  expect("{file: m.obj, max_triangles: 3}", "room.meshes[0].max_triangles",
         "must be >= 4 (got 3)");
  expect("{file: m.obj, max_triangles: 1.5}", "room.meshes[0].max_triangles",
         "expected an integer");
  expect("{file: m.obj, upp: y}", "room.meshes[0].upp", "did you mean \"up\"");
}

}  // namespace vantage::geometry
