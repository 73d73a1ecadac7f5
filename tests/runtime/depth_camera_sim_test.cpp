#include "vantage/runtime/depth_camera_sim.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vantage::runtime {
namespace {

using geometry::PinholeIntrinsics;
using geometry::Pose;

constexpr double kDeg = std::numbers::pi / 180.0;

geometry::Room RoomOfBox(const Eigen::Vector3d& center, const Eigen::Vector3d& half) {
  geometry::Room room;
  geometry::Box box;
  box.center = center;
  box.half_extents = half;
  room.boxes.push_back(box);
  return room;
}

Pose Translation(const Eigen::Vector3d& p) {
  Pose pose = Pose::Identity();
  pose.translation() = p;
  return pose;
}

// Unit-depth ray of pixel (u, v) in the world frame, derived by hand from the
// conventions: optical (x right, y down, z forward) -> body (x fwd, y left, z up).
Eigen::Vector3d PixelRay(const Pose& world_T_camera, const PinholeIntrinsics& k, int u,
                         int v) {
  const double right = (u - k.cx) / k.fx, down = (v - k.cy) / k.fy;
  const Eigen::Vector3d body(1.0, -right, -down);
  return world_T_camera.linear() * body;
}

TEST(DepthRenderer, PlaneFacingTheCameraHasConstantOpticalDepth) {
  const DepthRenderer renderer(RoomOfBox({3.5, 0, 0}, {0.5, 10, 10}));  // face at x = 3
  const auto k = PinholeIntrinsics::FromFov(57 * kDeg, 43 * kDeg, 64, 48);
  const RenderedView view = renderer.Render(Pose::Identity(), k, {}, true);
  ASSERT_EQ(view.depth.width, 64);
  ASSERT_EQ(view.depth.height, 48);
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      EXPECT_NEAR(view.depth.at(u, v), 3.0, 2e-5) << u << "," << v;
      EXPECT_EQ(view.labels[v * 64 + u], kLabelRoom);
      // cos incidence = the ray's angle to the optical axis.
      const Eigen::Vector3d ray = PixelRay(Pose::Identity(), k, u, v);
      EXPECT_NEAR(view.cos_incidence[v * 64 + u], 1.0 / ray.norm(), 1e-5);
    }
  }
}

TEST(DepthRenderer, FloorSeenFromAPitchedCameraMatchesTheAnalyticDepth) {
  const DepthRenderer renderer(RoomOfBox({0, 0, -0.5}, {50, 50, 0.5}));  // floor z = 0
  const auto k = PinholeIntrinsics::FromFov(57 * kDeg, 43 * kDeg, 80, 60);
  const Pose world_T_camera =
      geometry::MakeWorldTCamera({0.3, -0.2, 2.0}, {0.7, 30 * kDeg, 0});
  const RenderedView view = renderer.Render(world_T_camera, k, {}, true, 100.0);
  int hits = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray = PixelRay(world_T_camera, k, u, v);
      const double t = ray.z() < 0 ? -2.0 / ray.z() : 0.0;  // depth = t for unit depth
      if (t > 0 && t < 90.0) {
        EXPECT_NEAR(view.depth.at(u, v), t, 1e-5 * t) << u << "," << v;
        ++hits;
      } else if (t == 0.0) {
        EXPECT_EQ(view.depth.at(u, v), 0.0f);
        EXPECT_EQ(view.labels[v * k.width + u], kLabelNone);
      }
    }
  }
  EXPECT_GT(hits, 80 * 60 / 2);
  // The optical axis meets the floor 2 / sin(30 deg) = 4 m away.
  const auto k_odd = PinholeIntrinsics::FromFov(57 * kDeg, 43 * kDeg, 81, 61);
  const RenderedView centre = renderer.Render(world_T_camera, k_odd, {});
  EXPECT_NEAR(centre.depth.at(40, 30), 4.0, 1e-4);
}

TEST(DepthRenderer, NearerBodyWinsAndLabelsNameIt) {
  const DepthRenderer renderer(RoomOfBox({4.5, 0, 0}, {0.5, 10, 10}));  // wall at x = 4
  DynamicScene scene;
  AddBox(Translation({2.0, 0.0, 0.0}), {0.1, 0.3, 0.2}, "front", &scene);  // face x = 1.9
  AddBox(Translation({5.0, 0.0, 0.0}), {0.2, 0.2, 0.2}, "hidden",
         &scene);  // behind the wall
  const auto k = PinholeIntrinsics::FromFov(57 * kDeg, 43 * kDeg, 96, 72);
  const RenderedView view = renderer.Render(Pose::Identity(), k, scene, true);
  int box_pixels = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray = PixelRay(Pose::Identity(), k, u, v);
      const Eigen::Vector3d at_face = 1.9 * ray;  // ray has unit x (depth)
      const double my = std::abs(at_face.y()) - 0.3, mz = std::abs(at_face.z()) - 0.2;
      if (std::abs(my) < 0.01 || std::abs(mz) < 0.01) continue;  // edge pixels
      const bool on_box = my < 0 && mz < 0;
      const uint16_t label = view.labels[v * k.width + u];
      if (on_box) {
        ++box_pixels;
        EXPECT_NEAR(view.depth.at(u, v), 1.9, 2e-5);
        EXPECT_EQ(label, kLabelFirstBody + 0);
      } else {
        EXPECT_NEAR(view.depth.at(u, v), 4.0, 4e-5);
        EXPECT_EQ(label, kLabelRoom);
      }
    }
  }
  // 0.6 x 0.4 m at 1.9 m: (0.6 fx / 1.9) x (0.4 fy / 1.9) pixels.
  const double expected = (0.6 * k.fx / 1.9) * (0.4 * k.fy / 1.9);
  EXPECT_NEAR(box_pixels, expected, 0.15 * expected);
}

TEST(DepthRenderer, EmptyWorldRendersNothing) {
  const DepthRenderer renderer(geometry::TriangleMesh{});
  EXPECT_EQ(renderer.num_static_triangles(), 0u);
  const auto k = PinholeIntrinsics::FromFov(1.0, 0.8, 32, 24);
  const RenderedView view = renderer.Render(Pose::Identity(), k, {}, true);
  for (float z : view.depth.depth) EXPECT_EQ(z, 0.0f);
  for (uint16_t l : view.labels) EXPECT_EQ(l, kLabelNone);
  // A body alone is still rendered.
  DynamicScene scene;
  AddBox(Translation({2.0, 0.0, 0.0}), {0.5, 2, 2}, "wall", &scene);
  const RenderedView with_body = renderer.Render(Pose::Identity(), k, scene);
  EXPECT_NEAR(with_body.depth.at(16, 12), 1.5, 1e-5);
}

TEST(DepthRenderer, LowerResolutionSeesTheSameDepths) {
  const DepthRenderer renderer(RoomOfBox({0, 0, -0.5}, {50, 50, 0.5}));
  const Pose world_T_camera = geometry::MakeWorldTCamera({0, 0, 2.5}, {0, 20 * kDeg, 0});
  const auto k640 = PinholeIntrinsics::FromFov(57 * kDeg, 43 * kDeg, 640, 480);
  const auto k320 = PinholeIntrinsics::FromFov(57 * kDeg, 43 * kDeg, 320, 240);
  const RenderedView a = renderer.Render(world_T_camera, k640, {});
  const RenderedView b = renderer.Render(world_T_camera, k320, {});
  // Pixel (2u + 0.5, 2v + 0.5) of 640 x 480 is pixel (u, v) of 320 x 240: average
  // the four 640 pixels around it (depth is linear in the pixel on a plane up to
  // curvature of 1/z).
  for (int v = 100; v < 240; v += 20) {
    for (int u = 0; u < 320; u += 40) {
      const double mean =
          0.25 * (a.depth.at(2 * u, 2 * v) + a.depth.at(2 * u + 1, 2 * v) +
                  a.depth.at(2 * u, 2 * v + 1) + a.depth.at(2 * u + 1, 2 * v + 1));
      EXPECT_NEAR(b.depth.at(u, v), mean, 2e-3 * mean) << u << "," << v;
    }
  }
}

std::shared_ptr<DepthRenderer> WallRenderer() {
  return std::make_shared<DepthRenderer>(RoomOfBox({3.5, 0, 0}, {0.5, 10, 10}));
}

DepthCameraOptions SmallCamera(int id) {
  DepthCameraOptions o;
  o.camera_id = id;
  o.intrinsics = PinholeIntrinsics::FromFov(57 * kDeg, 43 * kDeg, 64, 48);
  return o;
}

TEST(SimulatedDepthCamera, FreeRunningTimestampsPerCamera) {
  auto renderer = WallRenderer();
  auto scene = std::make_shared<FunctionSceneSource>([](double t) {
    DynamicScene s;
    s.time_s = t;
    return s;
  });
  DepthCameraOptions a = SmallCamera(0), b = SmallCamera(1);
  a.phase_s = 0.010;
  b.phase_s = 0.027;
  b.rate_hz = 29.97;
  b.end_time_s = 0.2;
  SimulatedDepthCamera cam_a(renderer, scene, a), cam_b(renderer, scene, b);
  for (int k = 0; k < 10; ++k) {
    EXPECT_DOUBLE_EQ(cam_a.next_timestamp_s(), 0.010 + k / 30.0);
    const auto fa = cam_a.Next();
    ASSERT_TRUE(fa);
    EXPECT_DOUBLE_EQ(fa->timestamp_s, 0.010 + k / 30.0);
    EXPECT_EQ(fa->camera_id, 0);
    EXPECT_EQ(cam_a.last_scene().time_s, fa->timestamp_s);  // rendered at its own time
  }
  int frames_b = 0;
  while (const auto fb = cam_b.Next()) {
    EXPECT_DOUBLE_EQ(fb->timestamp_s, 0.027 + frames_b / 29.97);
    EXPECT_EQ(fb->camera_id, 1);
    ++frames_b;
  }
  EXPECT_EQ(frames_b, 6);  // 0.027 + 5 / 29.97 = 0.194 <= 0.2 < 0.027 + 6 / 29.97
  EXPECT_TRUE(std::isinf(cam_b.next_timestamp_s()));
}

TEST(SimulatedDepthCamera, JitterIsBoundedOrderedAndSeeded) {
  auto renderer = WallRenderer();
  auto scene =
      std::make_shared<FunctionSceneSource>([](double) { return DynamicScene{}; });
  DepthCameraOptions o = SmallCamera(2);
  o.timestamp_jitter_s = 0.004;
  SimulatedDepthCamera c1(renderer, scene, o), c2(renderer, scene, o);
  double previous = -1.0, max_offset = 0.0;
  for (int k = 0; k < 40; ++k) {
    const auto f1 = c1.Next(), f2 = c2.Next();
    EXPECT_EQ(f1->timestamp_s, f2->timestamp_s);
    const double offset = f1->timestamp_s - k / 30.0;
    EXPECT_LE(std::abs(offset), 0.4 / 30.0 + 1e-12);
    max_offset = std::max(max_offset, std::abs(offset));
    EXPECT_GT(f1->timestamp_s, previous);
    previous = f1->timestamp_s;
  }
  EXPECT_GT(max_offset, 0.001);
}

TEST(SimulatedDepthCamera, NoiseIsDeterministicPerSeedAndVariesPerFrame) {
  auto renderer = WallRenderer();
  auto scene =
      std::make_shared<FunctionSceneSource>([](double) { return DynamicScene{}; });
  DepthCameraOptions o = SmallCamera(0);
  SimulatedDepthCamera c1(renderer, scene, o), c2(renderer, scene, o);
  o.noise.seed = 99;
  SimulatedDepthCamera c3(renderer, scene, o);
  const auto a0 = c1.Next(), a1 = c1.Next();
  const auto b0 = c2.Next(), d0 = c3.Next();
  EXPECT_EQ(a0->image.depth, b0->image.depth);
  EXPECT_NE(a0->image.depth, a1->image.depth);
  EXPECT_NE(a0->image.depth, d0->image.depth);
  // Another camera id is another noise realisation.
  DepthCameraOptions other = SmallCamera(5);
  SimulatedDepthCamera c5(renderer, scene, other);
  EXPECT_NE(c5.Next()->image.depth, a0->image.depth);
}

TEST(SimulatedDepthCamera, FrameCarriesPoseIntrinsicsAndLabels) {
  auto renderer = WallRenderer();
  auto scene =
      std::make_shared<FunctionSceneSource>([](double) { return DynamicScene{}; });
  DepthCameraOptions o = SmallCamera(3);
  o.world_T_camera = geometry::MakeWorldTCamera({0, 0, 0}, {0.2, 0.1, 0});
  o.with_labels = true;
  o.noise.enabled = false;
  SimulatedDepthCamera cam(renderer, scene, o);
  const auto f = cam.Next();
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->world_T_camera.isApprox(o.world_T_camera));
  EXPECT_EQ(f->intrinsics.width, 64);
  ASSERT_EQ(cam.last_labels().size(), f->image.depth.size());
  for (size_t i = 0; i < f->image.depth.size(); ++i) {
    EXPECT_EQ(cam.last_labels()[i], kLabelRoom);
    // The wall at x = 3 seen 0.2 rad to the left and 0.1 rad down.
    EXPECT_GT(f->image.depth[i], 2.5f);
    EXPECT_LT(f->image.depth[i], 4.0f);
  }
}

TEST(DepthCameraOptions, ValidateNamesTheProblem) {
  EXPECT_EQ(DepthCameraOptions{}.validate(), "");
  DepthCameraOptions o;
  o.rate_hz = 0.0;
  EXPECT_NE(o.validate().find("rate_hz"), std::string::npos);
  o = {};
  o.max_depth_m = 0.2;
  EXPECT_NE(o.validate().find("depth range"), std::string::npos);
  o = {};
  o.noise.edge_radius_px = -1;
  EXPECT_NE(o.validate().find("edge_radius_px"), std::string::npos);
  auto scene =
      std::make_shared<FunctionSceneSource>([](double) { return DynamicScene{}; });
  o = {};
  o.rate_hz = -1;
  EXPECT_THROW(SimulatedDepthCamera(WallRenderer(), scene, o), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::runtime
