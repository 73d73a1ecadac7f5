#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "vantage/runtime/depth_camera_sim.hpp"
#include "vantage/runtime/detectors.hpp"
#include "vantage/runtime/person_script.hpp"

namespace vantage::runtime {
namespace {

using geometry::PinholeIntrinsics;
using geometry::Pose;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double AngleDiff(double a, double b) { return std::remainder(a - b, 2 * kPi); }

// Difference of two undirected lines (mod pi), in [0, pi/2].
double AxisDiff(double a, double b) { return std::abs(std::remainder(a - b, kPi)); }

enum class Body { kScript, kDetailed };

// A standing person; PersonScript's body (what the simulator renders) or the
// detailed body of dynamic_scene.hpp.
DynamicScene PersonScene(const Eigen::Vector2d& xy, double yaw,
                         Body body = Body::kScript) {
  DynamicScene scene;
  if (body == Body::kScript) {
    PersonScriptSpec spec;
    spec.start_xy = xy;
    spec.start_yaw = yaw;
    spec.actions.push_back(PersonAction::Stand(1.0));
    AddScriptedPerson(PersonScript(spec), 0.0, 0, &scene);
  } else {
    PersonPose pose;
    pose.head_world = {xy.x(), xy.y(), HeadCentreHeight(1.75)};
    pose.yaw = yaw;
    AddPerson(pose, {}, 0, &scene);
  }
  return scene;
}

// The seed lab of paper 001 (3 x 3.5 m area, Kinects on the 2.55 m rail, pitched
// 25 deg down) inside walls: a camera in the middle of each side and one in a
// corner.
struct SeedLab {
  std::shared_ptr<DepthRenderer> renderer;
  std::vector<DepthCameraOptions> cameras;
  std::vector<MinDepthBackground> backgrounds;

  SeedLab(int width, bool noise) {
    geometry::Room room;
    AddEnclosure({-0.5, -0.5}, {3.5, 4.0}, 0.0, 3.0, &room);
    renderer = std::make_shared<DepthRenderer>(room);
    const double poses[5][3] = {{1.5, 0.0, 90},
                                {3.0, 1.75, 180},
                                {1.5, 3.5, -90},
                                {0.0, 1.75, 0},
                                {3.0, 3.5, -135}};
    for (int i = 0; i < 5; ++i) {
      DepthCameraOptions o;
      o.camera_id = i;
      o.world_T_camera = geometry::MakeWorldTCamera({poses[i][0], poses[i][1], 2.55},
                                                    {poses[i][2] * kDeg, 25 * kDeg, 0});
      o.intrinsics =
          PinholeIntrinsics::FromFov(57 * kDeg, 43 * kDeg, width, width * 3 / 4);
      o.noise.enabled = noise;
      cameras.push_back(o);
      // Warm-up: the empty room, 10 frames.
      MinDepthBackground bg;
      for (int k = 0; k < (noise ? 10 : 1); ++k) bg.Add(Render(i, {}, 100 + k).image);
      backgrounds.push_back(bg);
    }
  }

  DepthFrame Render(int camera, const DynamicScene& scene, uint64_t seed,
                    double time_s = 0.0) const {
    DepthCameraOptions o = cameras[camera];
    o.noise.seed = seed;
    o.phase_s = time_s;
    auto source =
        std::make_shared<FunctionSceneSource>([scene](double) { return scene; });
    return *SimulatedDepthCamera(renderer, source, o).Next();
  }

  Eigen::Vector2d camera_xy(int camera) const {
    return cameras[camera].world_T_camera.translation().head<2>();
  }

  // Angle between the facing and the direction to the camera: 0 = the camera
  // sees the face, pi = the back.
  double ViewAngle(int camera, const Eigen::Vector2d& xy, double yaw) const {
    const Eigen::Vector2d to_camera = camera_xy(camera) - xy;
    return AngleDiff(yaw, std::atan2(to_camera.y(), to_camera.x()));
  }

  // Head and shoulders inside the image with a margin.
  bool UpperBodyInView(int camera, const Eigen::Vector3d& head) const {
    const auto& o = cameras[camera];
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(head + Eigen::Vector3d(0, 0, 0.15)),
          Eigen::Vector3d(head - Eigen::Vector3d(0, 0, 0.4))}) {
      const Eigen::Vector3d p_optical =
          geometry::CameraRotationFromOptical().transpose() *
          (o.world_T_camera.inverse() * p);
      if (p_optical.z() < 0.5) return false;
      const Eigen::Vector2d uv = geometry::Project(o.intrinsics, p_optical);
      const double margin = 0.08 * o.intrinsics.width;
      if (uv.x() < margin || uv.y() < margin || uv.x() > o.intrinsics.width - margin ||
          uv.y() > o.intrinsics.height - margin)
        return false;
    }
    return true;
  }
};

const SeedLab& Lab320() {
  static const SeedLab lab(320, true);
  return lab;
}

const Eigen::Vector2d kSpots[] = {{1.5, 1.75}, {1.0, 1.3}, {2.0, 2.3}};

TEST(PersonDetector, HeadAndYawWithinThePapersAccuracyWhenTheFrontIsSeen) {
  const SeedLab& lab = Lab320();
  const PersonDetectorOptions options;
  int checked = 0;
  for (const Eigen::Vector2d& xy : kSpots) {
    for (int step = 0; step < 8; ++step) {
      const double yaw = AngleDiff(step * kPi / 4, 0.0);
      const DynamicScene scene = PersonScene(xy, yaw);
      const Eigen::Vector3d head = scene.persons[0].head_world;
      for (int c = 0; c < 5; ++c) {
        // Within 35 deg of a frontal view (see the accuracy table for the rest).
        if (std::abs(lab.ViewAngle(c, xy, yaw)) > 35 * kDeg) continue;
        if (!lab.UpperBodyInView(c, head)) continue;
        const DepthFrame frame = lab.Render(c, scene, 7 + step);
        const auto obs =
            PersonDetector::Observe(frame, lab.backgrounds[c], options, std::nullopt);
        ASSERT_TRUE(obs) << "camera " << c << " at " << xy.transpose() << " yaw " << yaw;
        EXPECT_LT((obs->head_world - head).norm(), 0.10) << "camera " << c;
        ASSERT_TRUE(obs->yaw) << "camera " << c;
        EXPECT_LT(std::abs(AngleDiff(*obs->yaw, yaw)), 0.2)
            << "camera " << c << " at " << xy.transpose() << " yaw " << yaw;
        EXPECT_EQ(obs->sign, FacingSign::kTowardsCamera);
        EXPECT_GT(obs->frontality, 0.5);
        EXPECT_NEAR(obs->depth_m,
                    (head - lab.cameras[c].world_T_camera.translation()).norm(), 0.1);
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 10);
}

TEST(PersonDetector, ShoulderLineHoldsFromTheSideAndBehind) {
  const SeedLab& lab = Lab320();
  const PersonDetectorOptions options;
  int checked = 0;
  for (const Eigen::Vector2d& xy : kSpots) {
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector2d to_camera = lab.camera_xy(c) - xy;
      const double to_camera_yaw = std::atan2(to_camera.y(), to_camera.x());
      // Side on (the shoulder line points at the camera) and the back turned.
      for (double view : {kPi / 2, -kPi / 2, kPi}) {
        const double yaw = AngleDiff(to_camera_yaw + view, 0.0);
        const DynamicScene scene = PersonScene(xy, yaw);
        if (!lab.UpperBodyInView(c, scene.persons[0].head_world)) continue;
        const auto obs = PersonDetector::Observe(
            lab.Render(c, scene, 3), lab.backgrounds[c], options, std::nullopt);
        ASSERT_TRUE(obs && obs->yaw) << "camera " << c;
        EXPECT_LT(AxisDiff(*obs->yaw, yaw), 0.2) << "camera " << c << " view " << view;
        EXPECT_LT((obs->head_world - scene.persons[0].head_world).norm(), 0.10);
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 12);
}

TEST(PersonDetector, TheBackLooksLikeTheFrontUntilAPriorPicksTheSign) {
  const SeedLab& lab = Lab320();
  const Eigen::Vector2d xy(1.5, 1.75);
  const double yaw = kPi / 2;  // back turned to camera 0 at (1.5, 0)
  const DynamicScene scene = PersonScene(xy, yaw);
  const DepthFrame frame = lab.Render(0, scene, 5);
  const auto blind = PersonDetector::Observe(frame, lab.backgrounds[0], {}, std::nullopt);
  ASSERT_TRUE(blind && blind->yaw);
  EXPECT_EQ(blind->sign, FacingSign::kTowardsCamera);
  EXPECT_GT(std::abs(AngleDiff(*blind->yaw, yaw)), kPi - 0.2);  // the ambiguity
  for (double prior_error : {-1.2, -0.5, 0.0, 0.7, 1.2}) {
    const auto obs =
        PersonDetector::Observe(frame, lab.backgrounds[0], {}, yaw + prior_error);
    ASSERT_TRUE(obs && obs->yaw);
    EXPECT_EQ(obs->sign, FacingSign::kPrior);
    EXPECT_LT(std::abs(AngleDiff(*obs->yaw, yaw)), 0.2) << prior_error;
  }
}

TEST(PersonDetector, OwnLastYawCarriesTheSignThroughATurnAway) {
  const SeedLab& lab = Lab320();
  PersonDetectorOptions options;
  options.warmup_frames = 1;
  PersonDetector detector(options);
  const Eigen::Vector2d xy(1.5, 1.75);
  // Warm-up frame: the empty room.
  EXPECT_TRUE(detector.Detect(lab.Render(0, {}, 1)).empty());
  ASSERT_TRUE(detector.warmed_up());
  // Facing camera 0 (yaw -pi/2), turning CCW by 10 deg per frame to the back.
  double t = 0.0;
  for (int step = 0; step <= 18; ++step, t += 1.0 / 30) {
    const double yaw = AngleDiff(-kPi / 2 + step * 10 * kDeg, 0.0);
    const auto detections =
        detector.Detect(lab.Render(0, PersonScene(xy, yaw), 20 + step, t));
    ASSERT_EQ(detections.size(), 1u) << step;
    const Detection& d = detections[0];
    EXPECT_EQ(d.kind, ObjectKind::kPerson);
    EXPECT_EQ(d.timestamp_s, t);
    ASSERT_TRUE(d.yaw);
    EXPECT_LT(std::abs(AngleDiff(*d.yaw, yaw)), 0.35) << "step " << step;
    EXPECT_EQ(detector.last_observation()->sign,
              step == 0 ? FacingSign::kTowardsCamera : FacingSign::kPrior);
  }
  // After a pause longer than prior_timeout_s the sign falls back to the camera
  // side: wrong for the back view.
  const double yaw = kPi / 2;
  const auto late = detector.Detect(lab.Render(0, PersonScene(xy, yaw), 60, t + 2.0));
  ASSERT_EQ(late.size(), 1u);
  EXPECT_GT(std::abs(AngleDiff(*late[0].yaw, yaw)), kPi - 0.2);
  // A hint (e.g. the fused track's yaw) restores it.
  detector.SetYawHint(kPi / 2 + 0.4, t + 2.0);
  const auto hinted = detector.Detect(lab.Render(0, PersonScene(xy, yaw), 61, t + 2.03));
  ASSERT_EQ(hinted.size(), 1u);
  EXPECT_LT(std::abs(AngleDiff(*hinted[0].yaw, yaw)), 0.2);
}

TEST(PersonDetector, NothingWhenOutOfViewCutOrAbsent) {
  const SeedLab& lab = Lab320();
  const PersonDetectorOptions options;
  const auto observe = [&](int c, const DynamicScene& scene) {
    return PersonDetector::Observe(lab.Render(c, scene, 9), lab.backgrounds[c], options,
                                   std::nullopt);
  };
  EXPECT_FALSE(observe(0, {}));
  // Behind camera 0 (outside the room's area, but the camera looks away).
  EXPECT_FALSE(observe(0, PersonScene({1.5, -0.3}, 0.0)));
  // Right under camera 0: the head is above the top of the image.
  EXPECT_FALSE(observe(0, PersonScene({1.5, 0.5}, 0.0)));
  // Head cut by the side of the image: camera 0 sees 28.5 deg either side of
  // its axis; the head 1.5 m ahead and 0.9 m below the camera (pitched 25 deg)
  // is 1.5 cos 25 + 0.9 sin 25 = 1.74 m deep, so the border passes at
  // x = 1.5 - 1.74 tan(28.5 deg) = 0.56, through a head at x = 0.52.
  EXPECT_FALSE(observe(0, PersonScene({0.52, 1.5}, 0.0)));
  EXPECT_TRUE(observe(0, PersonScene({0.85, 1.5}, 0.0)));
  // A quadrotor alone is no person.
  DynamicScene quad;
  Pose pose = Pose::Identity();
  pose.translation() = Eigen::Vector3d(1.5, 1.5, 1.6);
  AddQuadrotor(pose, {}, 0, &quad);
  EXPECT_FALSE(observe(0, quad));
  // Fully in view again: detected.
  EXPECT_TRUE(observe(0, PersonScene({1.5, 2.0}, 0.0)));
}

TEST(PersonDetector, WarmUpFramesReturnNothing) {
  const SeedLab& lab = Lab320();
  PersonDetectorOptions options;
  options.warmup_frames = 3;
  PersonDetector detector(options);
  for (int k = 0; k < 3; ++k) {
    EXPECT_FALSE(detector.warmed_up());
    EXPECT_TRUE(detector.Detect(lab.Render(1, {}, 40 + k)).empty());
  }
  EXPECT_TRUE(detector.warmed_up());
  const auto d = detector.Detect(lab.Render(1, PersonScene({1.5, 1.75}, 0.0), 50));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].camera_id, 1);
}

TEST(PersonDetectorOptions, Validate) {
  EXPECT_EQ(PersonDetectorOptions{}.validate(), "");
  PersonDetectorOptions o;
  o.shoulder_band_bottom_m = 0.1;
  EXPECT_NE(o.validate().find("shoulder band"), std::string::npos);
  o = {};
  o.head_radius_m = 0;
  EXPECT_NE(o.validate().find("head_radius_m"), std::string::npos);
  o = {};
  o.min_linearity = 1.0;
  EXPECT_THROW(PersonDetector{o}, std::invalid_argument);
}

// ---- accuracy table (docs/runtime.md) --------------------------------------------

struct Cell {
  int cases = 0, detected = 0, with_yaw = 0, sign_ok = 0;
  double head_sum = 0, head_max = 0, axis_sum = 0, axis_max = 0;
};

// Every camera of the seed lab x 5 spots x 12 facings, noise on; rows by the
// angle between facing and camera (0 = face seen).
// Rows for the PCA and the profile method, from the same frames.
struct Rows {
  std::vector<Cell> pca = std::vector<Cell>(7), profile = std::vector<Cell>(7);
};

Rows MeasureAccuracy(const SeedLab& lab, Body body) {
  const Eigen::Vector2d spots[] = {
      {1.5, 1.75}, {1.0, 1.3}, {2.0, 2.3}, {0.8, 2.6}, {2.2, 1.0}};
  PersonDetectorOptions pca_options, profile_options;
  pca_options.facing_method = FacingMethod::kPca;
  profile_options.facing_method = FacingMethod::kProfile;
  Rows rows;  // |view| in 30-deg bins centred on 0, 30, ..., 180 deg
  uint64_t seed = 1;
  for (const Eigen::Vector2d& xy : spots) {
    for (int step = 0; step < 12; ++step) {
      const double yaw = AngleDiff(step * kPi / 6 + 0.1, 0.0);
      const DynamicScene scene = PersonScene(xy, yaw, body);
      const Eigen::Vector3d head = scene.persons[0].head_world;
      for (int c = 0; c < 5; ++c) {
        if (!lab.UpperBodyInView(c, head)) continue;
        const double view = std::abs(lab.ViewAngle(c, xy, yaw));
        const int row = std::min(6, static_cast<int>(std::lround(view / (30 * kDeg))));
        const DepthFrame frame = lab.Render(c, scene, ++seed);
        for (auto* method : {&rows.pca, &rows.profile}) {
          Cell& cell = (*method)[row];
          ++cell.cases;
          const auto obs = PersonDetector::Observe(
              frame, lab.backgrounds[c],
              method == &rows.pca ? pca_options : profile_options, std::nullopt);
          if (!obs) continue;
          ++cell.detected;
          const double e = (obs->head_world - head).norm();
          cell.head_sum += e;
          cell.head_max = std::max(cell.head_max, e);
          if (!obs->yaw) continue;
          ++cell.with_yaw;
          const double a = AxisDiff(*obs->yaw, yaw);
          cell.axis_sum += a;
          cell.axis_max = std::max(cell.axis_max, a);
          cell.sign_ok += std::abs(AngleDiff(*obs->yaw, yaw)) < kPi / 2;
        }
      }
    }
  }
  return rows;
}

void PrintTable(const char* title, const std::vector<Cell>& rows) {
  std::printf("\n%s\n\n", title);
  std::printf(
      "| view angle | cases | detected | head err mean / max (m) | "
      "line err mean / max (rad) | sign right, no prior |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < rows.size(); ++i) {
    const Cell& c = rows[i];
    if (c.cases == 0) continue;
    std::printf("| %3d deg +- 15 | %d | %d | %.3f / %.3f | %.3f / %.3f | %d / %d |\n",
                static_cast<int>(30 * i), c.cases, c.detected,
                c.detected ? c.head_sum / c.detected : 0.0, c.head_max,
                c.with_yaw ? c.axis_sum / c.with_yaw : 0.0, c.axis_max, c.sign_ok,
                c.with_yaw);
  }
}

void RunAccuracy(int width) {
  const SeedLab lab(width, true);
  for (Body body : {Body::kScript, Body::kDetailed}) {
    const char* name =
        body == Body::kScript ? "PersonScript body" : "detailed body (dynamic_scene.hpp)";
    const Rows rows = MeasureAccuracy(lab, body);
    char title[200];
    std::snprintf(title, sizeof(title), "%d x %d, noise on, %s, profile method (default)",
                  width, width * 3 / 4, name);
    PrintTable(title, rows.profile);
    std::snprintf(title, sizeof(title), "%d x %d, noise on, %s, PCA method", width,
                  width * 3 / 4, name);
    PrintTable(title, rows.pca);
    // The claims of docs/runtime.md, default method: every in-view person found,
    // head within 5 cm on average and 10 cm at worst; the shoulder line within
    // 0.25 rad on average in every row, at worst 0.25 rad in the rows of the
    // front, side and back (0, 30, 90, 150, 180 deg) and 0.4 rad at 60 and 120.
    for (size_t i = 0; i < rows.profile.size(); ++i) {
      const Cell& c = rows.profile[i];
      EXPECT_EQ(c.detected, c.cases) << name << " row " << i;
      EXPECT_EQ(c.with_yaw, c.detected) << name << " row " << i;
      if (c.detected == 0) continue;
      EXPECT_LT(c.head_sum / c.detected, 0.05) << name;
      EXPECT_LT(c.head_max, 0.10) << name;
      EXPECT_LT(c.axis_sum / c.with_yaw, 0.25) << name << " row " << i;
      EXPECT_LT(c.axis_max, i == 2 || i == 4 ? 0.4 : 0.25) << name << " row " << i;
      // The sign without a prior: right when the front is seen, wrong from behind.
      if (i <= 1) {
        EXPECT_EQ(c.sign_ok, c.with_yaw) << name << " row " << i;
      }
      if (i >= 5) {
        EXPECT_EQ(c.sign_ok, 0) << name << " row " << i;
      }
    }
  }
}

TEST(PersonDetectorAccuracy, SeedLabTable320) { RunAccuracy(320); }

// The same at the Kinect's 640 x 480 (slower; run with
// --gtest_also_run_disabled_tests --gtest_filter='PersonDetectorAccuracy.*').
TEST(PersonDetectorAccuracy, DISABLED_SeedLabTable640) { RunAccuracy(640); }

}  // namespace
}  // namespace vantage::runtime
