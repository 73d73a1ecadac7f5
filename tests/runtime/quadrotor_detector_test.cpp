#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>

#include "vantage/runtime/depth_camera_sim.hpp"
#include "vantage/runtime/detectors.hpp"
#include "vantage/runtime/person_script.hpp"

namespace vantage::runtime {
namespace {

using geometry::PinholeIntrinsics;
using geometry::Pose;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(MinDepthBackground, KeepsTheNearestValidDepthAndInfWhereNeverSeen) {
  MinDepthBackground bg;
  DepthImage a(3, 1), b(3, 1);
  a.depth = {2.0f, 0.0f, 0.0f};
  b.depth = {1.5f, 3.0f, 0.0f};
  bg.Add(a);
  bg.Add(b);
  a.depth = {1.8f, 0.0f, 0.0f};
  bg.Add(a);
  EXPECT_EQ(bg.frames(), 3);
  EXPECT_EQ(bg.at(0), 1.5f);
  EXPECT_EQ(bg.at(1), 3.0f);
  EXPECT_TRUE(std::isinf(bg.at(2)));
  // A new image size starts over.
  bg.Add(DepthImage(2, 2, 1.0f));
  EXPECT_EQ(bg.frames(), 1);
  EXPECT_EQ(bg.width(), 2);
}

TEST(ForegroundBlobs, SeparatesRegionsByAdjacencyAndDepthStep) {
  const auto k = PinholeIntrinsics::FromFov(1.0, 0.8, 40, 30);
  MinDepthBackground bg;
  DepthImage wall(40, 30, 4.0f);
  wall.at(39, 29) = 0.0f;  // never measured: anything there is foreground
  bg.Add(wall);
  DepthImage img = wall;
  for (int v = 5; v < 10; ++v)
    for (int u = 5; u < 12; ++u) img.at(u, v) = 2.0f;  // 7 x 5 px at 2 m
  for (int v = 5; v < 10; ++v)
    for (int u = 12; u < 15; ++u) img.at(u, v) = 1.0f;  // adjacent, 1 m nearer
  for (int v = 20; v < 22; ++v)
    for (int u = 30; u < 32; ++u) img.at(u, v) = 3.9f;  // within the threshold
  img.at(39, 29) = 4.2f;  // behind the (unknown) background: foreground
  img.at(0, 0) = 0.0f;    // missing: never foreground
  const std::vector<Blob> blobs = ForegroundBlobs(img, bg, k, {}, 1);
  ASSERT_EQ(blobs.size(), 3u);
  const Blob& big = blobs[0];  // largest first
  EXPECT_EQ(big.pixels.size(), 35u);
  EXPECT_EQ(big.u_min, 5);
  EXPECT_EQ(big.u_max, 11);
  EXPECT_EQ(big.v_min, 5);
  EXPECT_EQ(big.v_max, 9);
  EXPECT_NEAR(big.centroid_uv.x(), 8.0, 1e-12);
  EXPECT_NEAR(big.centroid_uv.y(), 7.0, 1e-12);
  EXPECT_EQ(big.median_depth_m, 2.0);
  EXPECT_NEAR(big.width_m, 7 * 2.0 / k.fx, 1e-12);
  EXPECT_NEAR(big.height_m, 5 * 2.0 / k.fy, 1e-12);
  EXPECT_FALSE(big.touches_border);
  EXPECT_EQ(blobs[1].pixels.size(), 15u);
  EXPECT_EQ(blobs[1].median_depth_m, 1.0);
  EXPECT_TRUE(blobs[2].touches_border);
  // min_pixels drops the single pixel; 4-connectivity splits a diagonal pair.
  EXPECT_EQ(ForegroundBlobs(img, bg, k, {}, 2).size(), 2u);
  DepthImage diag = wall;
  diag.at(20, 20) = 1.0f;
  diag.at(21, 21) = 1.0f;
  ForegroundOptions four;
  four.eight_connected = false;
  four.gap_px = 0;
  EXPECT_EQ(ForegroundBlobs(diag, bg, k, {}, 1).size(), 1u);
  EXPECT_EQ(ForegroundBlobs(diag, bg, k, four, 1).size(), 2u);
  // A one-pixel gap is bridged by default, not without gap_px.
  DepthImage gap = wall;
  gap.at(20, 20) = 1.0f;
  gap.at(22, 20) = 1.0f;
  ForegroundOptions no_gap;
  no_gap.gap_px = 0;
  EXPECT_EQ(ForegroundBlobs(gap, bg, k, {}, 1).size(), 1u);
  EXPECT_EQ(ForegroundBlobs(gap, bg, k, no_gap, 1).size(), 2u);
}

// The seed lab (3 x 3.5 m, rail at 2.55 m) inside walls, one camera on the
// rail's first edge looking into the area.
struct Lab {
  std::shared_ptr<DepthRenderer> renderer;
  DepthCameraOptions camera;
  Lab(int width, bool noise) {
    geometry::Room room;
    AddEnclosure({-0.5, -0.5}, {3.5, 4.0}, 0.0, 3.0, &room);
    renderer = std::make_shared<DepthRenderer>(room);
    camera.camera_id = 4;
    camera.world_T_camera =
        geometry::MakeWorldTCamera({1.5, 0.0, 2.55}, {90 * kDeg, 10 * kDeg, 0});
    camera.intrinsics =
        PinholeIntrinsics::FromFov(57 * kDeg, 43 * kDeg, width, width * 3 / 4);
    camera.noise.enabled = noise;
  }
  // Feeds `frames` frames of `scene` through `detector`; returns the last output.
  std::vector<Detection> Run(Detector* detector,
                             std::function<DynamicScene(double)> scene, int frames,
                             int64_t* frame_counter) {
    auto source = std::make_shared<FunctionSceneSource>(std::move(scene));
    DepthCameraOptions o = camera;
    o.phase_s = *frame_counter / o.rate_hz;  // continue the camera's clock
    o.noise.seed = 1000 + static_cast<uint64_t>(*frame_counter);
    SimulatedDepthCamera cam(renderer, source, o);
    std::vector<Detection> out;
    for (int i = 0; i < frames; ++i) out = detector->Detect(*cam.Next());
    *frame_counter += frames;
    return out;
  }
};

DynamicScene Empty(double) { return {}; }

Pose QuadrotorAt(const Eigen::Vector3d& p, double yaw = 0.3) {
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = p;
  return pose;
}

// A scene of the quadrotor alone at `p` (yaw as QuadrotorAt).
std::function<DynamicScene(double)> QuadrotorOnly(const Eigen::Vector3d& p,
                                                  double yaw = 0.3) {
  return [p, yaw](double) {
    DynamicScene s;
    AddQuadrotor(QuadrotorAt(p, yaw), {}, 0, &s);
    return s;
  };
}

// A scene of one cube of side `side` centred at `p` (yaw as QuadrotorAt).
std::function<DynamicScene(double)> CubeOnly(const Eigen::Vector3d& p, double side,
                                             double yaw = 0.3) {
  return [p, side, yaw](double) {
    DynamicScene s;
    AddBox(QuadrotorAt(p, yaw), Eigen::Vector3d::Constant(side / 2), "box", &s);
    return s;
  };
}

// In view of the lab camera (pitched 10 deg: 31.5 deg below the horizon at most).
const Eigen::Vector3d kQuadrotorSpots[] = {
    {1.5, 2.0, 2.2}, {1.0, 1.5, 1.8}, {2.2, 3.0, 2.0}, {1.2, 2.8, 1.6}, {0.8, 2.5, 2.4}};

class QuadrotorAccuracy : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(QuadrotorAccuracy, DetectedAtTheTruePosition) {
  const auto [width, noise] = GetParam();
  Lab lab(width, noise);
  QuadrotorDetectorOptions options;
  options.warmup_frames = noise ? 10 : 1;
  QuadrotorDetector detector(options);
  int64_t frames = 0;
  EXPECT_TRUE(lab.Run(&detector, Empty, options.warmup_frames, &frames).empty());
  ASSERT_TRUE(detector.warmed_up());
  const double tolerance = noise ? 0.05 : 0.02;
  for (const Eigen::Vector3d& spot : kQuadrotorSpots) {
    for (double yaw : {0.0, 0.7}) {
      const auto detections =
          lab.Run(&detector, QuadrotorOnly(spot, yaw), noise ? 3 : 1, &frames);
      ASSERT_EQ(detections.size(), 1u) << spot.transpose() << " yaw " << yaw;
      const Detection& d = detections[0];
      EXPECT_EQ(d.kind, ObjectKind::kQuadrotor);
      EXPECT_EQ(d.camera_id, 4);
      EXPECT_LT((d.position_world - spot).norm(), tolerance)
          << spot.transpose() << " got " << d.position_world.transpose();
      EXPECT_NEAR(d.depth_m, (spot - Eigen::Vector3d(1.5, 0, 2.55)).norm(), tolerance);
      EXPECT_FALSE(d.yaw.has_value());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ResolutionAndNoise, QuadrotorAccuracy,
                         ::testing::Combine(::testing::Values(320, 640),
                                            ::testing::Bool()));

TEST(QuadrotorDetector, WrongSizedObjectsAreNotQuadrotors) {
  Lab lab(640, true);
  QuadrotorDetectorOptions options;
  options.warmup_frames = 10;
  QuadrotorDetector detector(options);
  int64_t frames = 0;
  lab.Run(&detector, Empty, 10, &frames);
  for (double side : {0.30, 0.04, 0.16}) {
    const auto detections =
        lab.Run(&detector, CubeOnly({1.5, 2.0, 2.0}, side), 3, &frames);
    EXPECT_TRUE(detections.empty()) << side;
    ASSERT_EQ(detector.last_candidates().size(), 1u) << side;  // seen, but rejected
    EXPECT_FALSE(detector.last_candidates()[0].accepted);
  }
  // A 10 cm box seen face-on is the right size.
  const auto detections =
      lab.Run(&detector, CubeOnly({1.5, 2.0, 2.0}, 0.1, 0.0), 1, &frames);
  EXPECT_EQ(detections.size(), 1u);
}

TEST(QuadrotorDetector, PersonAloneGivesNoQuadrotor) {
  for (int width : {320, 640}) {
    Lab lab(width, true);
    QuadrotorDetectorOptions options;
    options.warmup_frames = 10;
    QuadrotorDetector detector(options);
    int64_t frames = 0;
    lab.Run(&detector, Empty, 10, &frames);
    for (double yaw = 0.0; yaw < 2 * std::numbers::pi; yaw += std::numbers::pi / 3) {
      for (double raise : {0.0, 1.6}) {
        const auto detections = lab.Run(
            &detector,
            [&](double) {
              DynamicScene s;
              PersonPose p;
              p.head_world = {1.4, 2.2, HeadCentreHeight(1.75)};
              p.yaw = yaw;
              p.left_arm_raise = raise;
              AddPerson(p, {}, 0, &s);
              PersonScriptSpec spec;
              spec.start_xy = {2.2, 3.0};
              spec.start_yaw = yaw;
              spec.actions.push_back(PersonAction::Stand(1.0));
              AddScriptedPerson(PersonScript(spec), 0.0, 1, &s);
              return s;
            },
            1, &frames);
        EXPECT_TRUE(detections.empty())
            << width << " px, yaw " << yaw << " raise " << raise;
      }
    }
  }
}

TEST(QuadrotorDetector, SeparatedFromThePersonBehindIt) {
  Lab lab(640, true);
  QuadrotorDetectorOptions options;
  options.warmup_frames = 10;
  QuadrotorDetector detector(options);
  int64_t frames = 0;
  lab.Run(&detector, Empty, 10, &frames);
  // The quadrotor hovers between camera and person, in front of the chest in
  // the image (the ray to the chest at (1.5, 2.85, 1.3) passes y = 2.2 at z = 1.59).
  const Eigen::Vector3d spot(1.5, 2.2, 1.6);
  const auto detections = lab.Run(
      &detector,
      [&](double) {
        DynamicScene s;
        PersonPose p;
        p.head_world = {1.5, 3.0, HeadCentreHeight(1.75)};
        p.yaw = -std::numbers::pi / 2;  // facing the camera
        AddPerson(p, {}, 0, &s);
        AddQuadrotor(QuadrotorAt(spot), {}, 1, &s);
        return s;
      },
      3, &frames);
  ASSERT_EQ(detections.size(), 1u);
  EXPECT_LT((detections[0].position_world - spot).norm(), 0.05);
}

TEST(QuadrotorDetector, ParkedDuringWarmUpThenFlying) {
  Lab lab(640, true);
  QuadrotorDetectorOptions options;
  options.warmup_frames = 10;
  QuadrotorDetector detector(options);
  int64_t frames = 0;
  const Eigen::Vector3d parked(1.5, 2.0, 0.02), flying(1.2, 2.0, 2.0);
  const auto warm = lab.Run(&detector, QuadrotorOnly(parked), 10, &frames);
  EXPECT_TRUE(warm.empty());
  const auto detections = lab.Run(&detector, QuadrotorOnly(flying), 3, &frames);
  ASSERT_EQ(detections.size(), 1u);
  EXPECT_LT((detections[0].position_world - flying).norm(), 0.05);
}

TEST(QuadrotorDetector, OutOfViewOrAtTheBorderIsNotDetected) {
  Lab lab(320, false);
  QuadrotorDetectorOptions options;
  options.warmup_frames = 1;
  QuadrotorDetector detector(options);
  int64_t frames = 0;
  lab.Run(&detector, Empty, 1, &frames);
  // Behind the camera, and straddling the left image border (57 deg wide view
  // from (1.5, 0): the border at 2 m ahead is at x = 1.5 - 2 tan(28.5 deg) = 0.41).
  for (const Eigen::Vector3d& spot :
       {Eigen::Vector3d(1.5, -0.3, 2.2), Eigen::Vector3d(0.41, 2.0, 2.2)}) {
    const auto detections = lab.Run(&detector, QuadrotorOnly(spot), 1, &frames);
    EXPECT_TRUE(detections.empty()) << spot.transpose();
  }
}

TEST(QuadrotorDetectorOptions, Validate) {
  EXPECT_EQ(QuadrotorDetectorOptions{}.validate(), "");
  QuadrotorDetectorOptions o;
  o.size_tolerance_m = 0.2;
  EXPECT_NE(o.validate(), "");
  o = {};
  o.foreground.threshold_m = 0;
  EXPECT_NE(o.validate().find("threshold"), std::string::npos);
  o = {};
  o.warmup_frames = 0;
  EXPECT_THROW(QuadrotorDetector{o}, std::invalid_argument);
}

// ---- accuracy table (docs/runtime.md) --------------------------------------------

// The lab camera, the quadrotor on a 0.3 m grid over the area at 1.4-2.4 m
// (positions inside 8 % of the image border), yaw varying; one frame each.
void QuadrotorGridTable(int width) {
  std::printf(
      "\n| image | noise | cases | detected | mean error (m) | max error (m) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (bool noise : {false, true}) {
    Lab lab(width, noise);
    QuadrotorDetectorOptions options;
    options.warmup_frames = 10;
    QuadrotorDetector detector(options);
    int64_t frames = 0;
    lab.Run(&detector, Empty, 10, &frames);
    const auto& k = lab.camera.intrinsics;
    int cases = 0, found = 0;
    double sum = 0.0, max = 0.0;
    for (double x = 0.6; x <= 2.41; x += 0.3) {
      for (double y = 1.0; y <= 3.31; y += 0.3) {
        for (double z = 1.4; z <= 2.41; z += 0.25) {
          const Eigen::Vector3d spot(x, y, z);
          const Eigen::Vector3d p_optical =
              geometry::CameraRotationFromOptical().transpose() *
              (lab.camera.world_T_camera.inverse() * spot);
          const Eigen::Vector2d uv = geometry::Project(k, p_optical);
          if (uv.x() < 0.08 * k.width || uv.x() > 0.92 * k.width ||
              uv.y() < 0.08 * k.height || uv.y() > 0.92 * k.height)
            continue;
          ++cases;
          const auto d = lab.Run(&detector, QuadrotorOnly(spot, 3.0 * x), 1, &frames);
          if (d.size() != 1) continue;
          ++found;
          const double e = (d[0].position_world - spot).norm();
          sum += e;
          max = std::max(max, e);
        }
      }
    }
    std::printf("| %d x %d | %s | %d | %d | %.3f | %.3f |\n", k.width, k.height,
                noise ? "on" : "off", cases, found, sum / found, max);
    EXPECT_GT(cases, 150);
    EXPECT_GE(found, noise ? cases - 3 : cases);
    EXPECT_LT(sum / found, noise ? 0.02 : 0.015);
    EXPECT_LT(max, noise ? 0.05 : 0.025);
  }
}

TEST(QuadrotorDetectorAccuracy, GridTable320) { QuadrotorGridTable(320); }

// At 640 x 480 (slower; --gtest_also_run_disabled_tests).
TEST(QuadrotorDetectorAccuracy, DISABLED_GridTable640) { QuadrotorGridTable(640); }

}  // namespace
}  // namespace vantage::runtime
