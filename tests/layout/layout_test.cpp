#include "vantage/layout/layout.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "vantage/geometry/units.hpp"

namespace vantage::layout {
namespace {

using geometry::DegToRad;

geometry::Scene TwoRailScene() {
  geometry::Scene scene;
  scene.source_path = "rooms/two.yaml";
  scene.rails.emplace_back("south",
                           std::vector<Eigen::Vector3d>{{0, 0, 2.5}, {4, 0, 2.5}}, false,
                           geometry::InwardSide::kLeft);
  scene.rails.emplace_back(
      "loop",
      std::vector<Eigen::Vector3d>{{0, 0, 3.0}, {4, 0, 3.0}, {4, 3, 3.0}, {0, 3, 3.0}},
      true, geometry::InwardSide::kLeft);
  return scene;
}

TEST(Layout, FromRailStatesUsesTheRailPose) {
  const geometry::Scene scene = TwoRailScene();
  const std::vector<RailCameraState> states = {
      {"south", {1.0, DegToRad(20.0), DegToRad(10.0)}},
      {"loop", {4.0, DegToRad(15.0), DegToRad(-30.0)}},  // at a corner: bisector
      {"loop", {13.5, DegToRad(25.0), DegToRad(0.0)}}};  // wraps (length 14)
  const Layout layout = LayoutFromRailStates(scene, states);
  EXPECT_EQ(layout.scene, "rooms/two.yaml");
  ASSERT_EQ(layout.cameras.size(), 3u);
  const std::vector<geometry::Pose> poses = layout.Poses();
  for (size_t i = 0; i < states.size(); ++i) {
    SCOPED_TRACE(i);
    const PlacedCamera& c = layout.cameras[i];
    EXPECT_EQ(c.id, "cam" + std::to_string(i + 1));
    ASSERT_TRUE(c.rail.has_value());
    EXPECT_EQ(c.rail->rail_id, states[i].rail_id);
    const geometry::Pose expected =
        scene.FindRail(states[i].rail_id)->WorldTCamera(states[i].state);
    EXPECT_TRUE(c.world_T_camera().isApprox(expected, 1e-12));
    EXPECT_TRUE(poses[i].isApprox(expected, 1e-12));
  }
  // Hand-checked: south rail at s = 1 is (1, 0, 2.5), looking +y (inward) turned
  // 10 deg CCW, pitched 20 deg down.
  EXPECT_TRUE(layout.cameras[0].position.isApprox(Eigen::Vector3d(1, 0, 2.5)));
  EXPECT_NEAR(layout.cameras[0].orientation.yaw, DegToRad(100.0), 1e-12);
  EXPECT_NEAR(layout.cameras[0].orientation.pitch, DegToRad(20.0), 1e-12);
  // Closed loop of length 14: s = 13.5 is on the last edge (0,3) -> (0,0).
  EXPECT_TRUE(layout.cameras[2].position.isApprox(Eigen::Vector3d(0, 0.5, 3.0)));
  EXPECT_EQ(layout.Find("cam2"), &layout.cameras[1]);
  EXPECT_EQ(layout.Find("cam9"), nullptr);
}

TEST(Layout, UnknownRailIsAProgrammingError) {
  EXPECT_THROW(LayoutFromRailStates(TwoRailScene(), {{"north", {}}}),
               std::invalid_argument);
}

TEST(Layout, WorldTCameraMapsForwardAxis) {
  PlacedCamera c;
  c.position = {1, 2, 3};
  c.orientation = {DegToRad(90.0), DegToRad(30.0), 0.0};
  const geometry::Pose world_T_camera = c.world_T_camera();
  // Body x (forward) in the world: yaw 90 -> +y, pitch 30 down.
  const Eigen::Vector3d forward = world_T_camera.linear() * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(forward.isApprox(
      Eigen::Vector3d(0, std::cos(DegToRad(30.0)), -std::sin(DegToRad(30.0))), 1e-12));
  EXPECT_TRUE(world_T_camera.translation().isApprox(c.position));
}

}  // namespace
}  // namespace vantage::layout
