// scene_io.cpp's room keys: room.shell, roi.from_room, roi.origin and
// roi.points_file (the rest of the format is in scene_io_test.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "scene_text.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"

namespace vantage::geometry {
namespace {

// An L-shaped room with a shell and a from_room ROI; keys appear once each.
const std::string kShellScene = std::string(R"(version: 1
room:
  shell:
    floor: [[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]
    ceiling: 2.8
)") + testing::kRailAndCamera + R"(roi:
  step: 0.1
  from_room: {clearance_m: 0.3, obstacle_clearance_m: 0.2, z: [0.5, 2]}
)";

using testing::LineOf;
using testing::Replace;

// Replaces `from` by `to` in kShellScene and expects an InputError for `field`
// on the line of `line_marker` (default: `to`) whose problem contains `part`.
void ExpectError(const std::string& from, const std::string& to, const std::string& field,
                 const std::string& part, const std::string& line_marker = "",
                 const std::string& dir = ".") {
  const std::string text = Replace(kShellScene, from, to);
  try {
    ParseScene(text, "t.yaml", dir);
    ADD_FAILURE() << "no error; expected " << field << ": " << part;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.line(), LineOf(text, line_marker.empty() ? to : line_marker)) << e.what();
    EXPECT_NE(e.problem().find(part), std::string::npos) << e.what();
  }
}

TEST(SceneShell, ParsesFloorCeilingAndFromRoom) {
  const Scene s = ParseScene(kShellScene, "t.yaml");
  ASSERT_TRUE(s.room.shell);
  EXPECT_EQ(s.room.shell->floors.size(), 1u);
  EXPECT_EQ(s.room.shell->floors[0].size(), 6u);
  EXPECT_DOUBLE_EQ(s.room.shell->ceiling_m, 2.8);
  EXPECT_FALSE(s.room.empty());
  ASSERT_TRUE(s.roi.from_room);
  EXPECT_DOUBLE_EQ(s.roi.from_room->clearance_m, 0.3);
  EXPECT_DOUBLE_EQ(s.roi.from_room->obstacle_clearance_m, 0.2);
  EXPECT_DOUBLE_EQ(s.roi.from_room->z_min, 0.5);
  EXPECT_DOUBLE_EQ(s.roi.from_room->z_max, 2.0);
  EXPECT_EQ(s.roi.origin_mode, GridOrigin::kMinCorner);
  Eigen::Vector3d lo, hi;
  ASSERT_TRUE(RoiShapeBounds(s.roi, s.room, &lo, &hi));
  EXPECT_EQ(lo, Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(hi, Eigen::Vector3d(6, 6, 2));
}

TEST(SceneShell, SeveralFloorsAndHoles) {
  const Scene s = ParseScene(
      Replace(kShellScene,
              "    floor: [[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]\n",
              "    floor: [[[0, 0], [6, 0], [6, 3], [0, 3]], [[7, 0], [9, 0], [9, 2]]]\n"
              "    holes: [[[1, 1], [2, 1], [2, 2], [1, 2]]]\n"),
      "t.yaml");
  ASSERT_TRUE(s.room.shell);
  EXPECT_EQ(s.room.shell->floors.size(), 2u);
  EXPECT_EQ(s.room.shell->holes.size(), 1u);
  EXPECT_FALSE(s.room.shell->ContainsXy({1.5, 1.5}, 0.0));
  EXPECT_TRUE(s.room.shell->ContainsXy({8.5, 0.5}, 0.0));
}

TEST(SceneShell, OriginExplicitOrCellCentred) {
  Scene s = ParseScene(
      Replace(kShellScene, "  step: 0.1\n", "  step: 0.1\n  origin: [0.05, 0.05, 0.5]\n"),
      "t.yaml");
  EXPECT_EQ(s.roi.origin_mode, GridOrigin::kExplicit);
  EXPECT_EQ(s.roi.origin, Eigen::Vector3d(0.05, 0.05, 0.5));
  s = ParseScene(
      Replace(kShellScene, "  step: 0.1\n", "  step: 0.1\n  origin: cell_centred\n"),
      "t.yaml");
  EXPECT_EQ(s.roi.origin_mode, GridOrigin::kCellCentred);
}

TEST(SceneShellErrors, ShellKeys) {
  ExpectError("    ceiling: 2.8\n", "", "room.shell.ceiling", "required key is missing",
              "  shell:");
  ExpectError("    ceiling: 2.8\n", "    ceiling: 0\n", "room.shell.ceiling",
              "must be > 0");
  ExpectError("    ceiling: 2.8\n", "    ceiling: -1\n", "room.shell.ceiling",
              "must be > 0");
  ExpectError("    ceiling: 2.8\n", "    ceiling: 2.8\n    wall: 1\n", "room.shell.wall",
              "unknown key", "    wall:");
  ExpectError("    floor: [[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]\n", "",
              "room.shell.floor", "required key is missing", "  shell:");
  // A bow tie: self-intersecting.
  ExpectError("[[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]",
              "[[0, 0], [6, 6], [6, 0], [0, 6]]", "room.shell.floor", "not simple",
              "    floor:");
  ExpectError("[[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]", "[[0, 0], [6, 0]]",
              "room.shell.floor", "at least 3 vertices", "    floor:");
  // Overlapping floors, a hole outside the floor, overlapping holes.
  ExpectError("[[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]",
              "[[[0, 0], [6, 0], [6, 3], [0, 3]], [[5, 1], [9, 1], [9, 2]]]",
              "room.shell.floor[1]", "overlap", "    floor:");
  ExpectError("    ceiling: 2.8\n",
              "    ceiling: 2.8\n    holes: [[[5, 5], [5.5, 5], [5.5, 5.5]]]\n",
              "room.shell.holes[0]", "inside a floor polygon", "    holes:");
  ExpectError(
      "    ceiling: 2.8\n",
      "    ceiling: 2.8\n    holes: [[[1, 1], [2, 1], [2, 2]], [[1.5, 1.1], [3, 1.1], "
      "[3, 2]]]\n",
      "room.shell.holes[1]", "overlap", "    holes:");
}

TEST(SceneShellErrors, FromRoomKeys) {
  ExpectError("clearance_m: 0.3,", "clearance_m: -0.1,", "roi.from_room.clearance_m",
              "must be >= 0", "  from_room:");
  ExpectError("obstacle_clearance_m: 0.2,", "obstacle_clearance_m: -1,",
              "roi.from_room.obstacle_clearance_m", "must be >= 0", "  from_room:");
  // The L's wings are 3 m wide; at their junction the widest point is ~1.7 m
  // from every wall: 2 m leaves nothing.
  ExpectError("clearance_m: 0.3,", "clearance_m: 2,", "roi.from_room.clearance_m",
              "leaves no floor", "  from_room:");
  ExpectError(", z: [0.5, 2]}", "}", "roi.from_room.z", "required key is missing",
              "  from_room:");
  ExpectError("z: [0.5, 2]}", "z: [2, 0.5]}", "roi.from_room.z", "", "  from_room:");
  ExpectError("z: [0.5, 2]}", "z: [0.5, 2], margin: 1}", "roi.from_room.margin",
              "unknown key", "  from_room:");
  ExpectError(
      "room:\n  shell:\n    floor: [[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]\n"
      "    ceiling: 2.8\n",
      "", "roi.from_room", "needs room.shell", "  from_room:");
  ExpectError("  step: 0.1\n", "  step: 0.1\n  origin: [1, 2]\n", "roi.origin",
              "expected [x, y, z] or cell_centred", "  origin:");
  ExpectError("  step: 0.1\n", "  step: 0.1\n  origin: centre\n", "roi.origin",
              "cell_centred", "  origin:");
}

}  // namespace
}  // namespace vantage::geometry
