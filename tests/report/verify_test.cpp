// As-built verification: deviations in the mounting frame, PASS/ADJUST against
// the tolerances, corrections with the right sign, and coverage recomputed with
// the measured poses (checked against a brute-force count). The central claim
// of the reduced FOV is tested directly: a layout that covers the ROI with the
// reduced FOV still covers it with the full FOV after any placement error
// within the tolerances.

#include "vantage/report/verify.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "installer_test_scene.hpp"
#include "vantage/coverage/fov.hpp"
#include "vantage/coverage/roi.hpp"
#include "vantage/coverage/volume.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/asbuilt.hpp"
#include "vantage/layout/layout.hpp"
#include "vantage/layout/layout_io.hpp"

namespace vantage::report {
namespace {

using namespace vantage::layout;  // the layout data every module exchanges

using geometry::DegToRad;
using geometry::RadToDeg;

using testing::PlannedLayout;
using testing::TestScene;

// The as-built file of `layout` with camera 0 moved by `dp` (world, m) and its
// yaw/pitch/roll changed by the given angles (rad).
AsBuilt Perturbed(const Layout& layout, const Eigen::Vector3d& dp, double dyaw,
                  double dpitch, double droll) {
  AsBuilt a;
  for (size_t i = 0; i < layout.cameras.size(); ++i) {
    const PlacedCamera& c = layout.cameras[i];
    AsBuiltCamera b;
    b.id = c.id;
    geometry::YawPitchRoll o = c.orientation;
    b.position = c.position;
    if (i == 0) {
      b.position += dp;
      o.yaw += dyaw;
      o.pitch += dpitch;
      o.roll += droll;
    }
    b.world_R_camera = geometry::RotationFromYpr(o);
    a.cameras.push_back(b);
  }
  return a;
}

bool Contains(const std::vector<std::string>& lines, const std::string& text) {
  for (const std::string& l : lines)
    if (l.find(text) != std::string::npos) return true;
  return false;
}

// Points of `roi` seen by none of `poses` with `fov` (the coverage module's
// double-precision reference test, one point at a time).
size_t BruteForceUncovered(const coverage::RoiSamples& roi,
                           const geometry::FovLimits& fov,
                           const std::vector<geometry::Pose>& poses) {
  size_t uncovered = 0;
  for (size_t i = 0; i < roi.size(); ++i) {
    bool seen = false;
    for (const geometry::Pose& pose : poses)
      seen = seen || coverage::FovInsideExact(fov, pose.inverse() * roi.point(i));
    uncovered += !seen;
  }
  return uncovered;
}

TEST(Verify, AsPlannedPassesAndCovers) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  const VerifyReport r = Verify(scene, layout, Perturbed(layout, {0, 0, 0}, 0, 0, 0));
  ASSERT_EQ(r.cameras.size(), 1u);
  EXPECT_EQ(r.cameras[0].verdict, CameraVerdict::kPass);
  EXPECT_TRUE(r.cameras[0].corrections.empty());
  EXPECT_EQ(r.full.points, 13u * 13u * 7u);
  // The premise of the tolerance test below: the plan covers with the reduced FOV.
  EXPECT_EQ(r.reduced.uncovered, 0u);
  EXPECT_EQ(r.full.uncovered, 0u);
  EXPECT_EQ(r.cameras[0].visible_full, r.full.points);
  EXPECT_TRUE(r.all_pass());
  EXPECT_TRUE(r.coverage_complete());
  EXPECT_EQ(r.exit_code(), 0);
  EXPECT_DOUBLE_EQ(r.tolerances.angle_rad, DegToRad(2.0));
}

TEST(Verify, AnyErrorWithinToleranceStillCoversWithTheFullFov) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  const double a = DegToRad(2.0), roll = DegToRad(3.0), t = 0.03;
  std::vector<AsBuilt> cases;
  // The extremes: every sign combination of the angles at their tolerance,
  // with the position at its tolerance along each axis.
  const Eigen::Vector3d axes[] = {{t, 0, 0},  {-t, 0, 0}, {0, t, 0},
                                  {0, -t, 0}, {0, 0, t},  {0, 0, -t}};
  for (int sy : {-1, 1})
    for (int sp : {-1, 1})
      for (int sr : {-1, 1})
        for (const Eigen::Vector3d& dp : axes)
          cases.push_back(Perturbed(layout, dp, sy * a, sp * a, sr * roll));
  // And random errors inside the tolerance box (seeded).
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> u(-1.0, 1.0), len(0.0, t);
  for (int i = 0; i < 150; ++i) {
    Eigen::Vector3d dir(u(rng), u(rng), u(rng));
    if (dir.norm() < 1e-6) dir = Eigen::Vector3d::UnitX();
    cases.push_back(Perturbed(layout, len(rng) * dir.normalized(), a * u(rng), a * u(rng),
                              roll * u(rng)));
  }
  for (size_t i = 0; i < cases.size(); ++i) {
    const VerifyReport r = Verify(scene, layout, cases[i]);
    ASSERT_EQ(r.cameras[0].verdict, CameraVerdict::kPass) << "case " << i;
    EXPECT_EQ(r.full.uncovered, 0u)
        << "case " << i << ": " << r.cameras[0].error_world.transpose() << " yaw "
        << RadToDeg(r.cameras[0].yaw_error_rad) << " pitch "
        << RadToDeg(r.cameras[0].pitch_error_rad) << " roll "
        << RadToDeg(r.cameras[0].roll_error_rad);
    EXPECT_EQ(r.exit_code(), 0) << "case " << i;
  }
  // The test has teeth: the ROI is tight, so the same extremes at twice the
  // tolerances lose points with the full FOV, and are flagged.
  size_t losing = 0;
  for (int sy : {-1, 1})
    for (int sp : {-1, 1})
      for (int sr : {-1, 1})
        for (const Eigen::Vector3d& dp : axes) {
          const VerifyReport r = Verify(
              scene, layout,
              Perturbed(layout, 2.0 * dp, 2.0 * sy * a, 2.0 * sp * a, 2.0 * sr * roll));
          EXPECT_EQ(r.cameras[0].verdict, CameraVerdict::kAdjust);
          losing += r.full.uncovered > 0;
        }
  EXPECT_GT(losing, 0u);
}

TEST(Verify, AngleErrorsBeyondToleranceAreFlaggedWithTheWayToTurn) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  {
    const VerifyReport r =
        Verify(scene, layout, Perturbed(layout, {0, 0, 0}, DegToRad(3), 0, 0));
    const CameraCheck& c = r.cameras[0];
    EXPECT_EQ(c.verdict, CameraVerdict::kAdjust);
    EXPECT_NEAR(RadToDeg(c.yaw_error_rad), 3.0, 1e-9);
    EXPECT_FALSE(c.yaw_ok);
    EXPECT_TRUE(c.pitch_ok && c.roll_ok && c.position_ok);
    ASSERT_EQ(c.corrections.size(), 1u);
    // Turned 3 deg counter-clockwise too far: turn back clockwise.
    EXPECT_EQ(c.corrections[0], "turn 3.0 deg right (clockwise seen from above)");
    EXPECT_EQ(r.exit_code(), 1);
  }
  {
    const VerifyReport r =
        Verify(scene, layout, Perturbed(layout, {0, 0, 0}, DegToRad(-2.4), 0, 0));
    EXPECT_TRUE(Contains(r.cameras[0].corrections,
                         "turn 2.4 deg left (counter-clockwise seen from above)"));
  }
  {
    // Looking 2.5 deg higher than planned (pitch positive looks down).
    const VerifyReport r =
        Verify(scene, layout, Perturbed(layout, {0, 0, 0}, 0, DegToRad(-2.5), 0));
    EXPECT_EQ(r.cameras[0].verdict, CameraVerdict::kAdjust);
    EXPECT_EQ(r.cameras[0].corrections,
              std::vector<std::string>{"tilt 2.5 deg further down"});
  }
  {
    const VerifyReport r =
        Verify(scene, layout, Perturbed(layout, {0, 0, 0}, 0, DegToRad(2.2), 0));
    EXPECT_TRUE(Contains(r.cameras[0].corrections, "tilt 2.2 deg up"));
  }
  {
    // Roll has the angle plus the roll tolerance: 2.9 deg passes, 3.2 does not.
    EXPECT_EQ(Verify(scene, layout, Perturbed(layout, {0, 0, 0}, 0, 0, DegToRad(2.9)))
                  .cameras[0]
                  .verdict,
              CameraVerdict::kPass);
    const VerifyReport r =
        Verify(scene, layout, Perturbed(layout, {0, 0, 0}, 0, 0, DegToRad(3.2)));
    EXPECT_FALSE(r.cameras[0].roll_ok);
    EXPECT_TRUE(Contains(r.cameras[0].corrections, "roll 3.2 deg counter-clockwise"));
  }
  {
    // A looser tolerance given by the caller accepts the 3 deg yaw error.
    VerifyOptions options;
    options.tolerances = scene.camera.tolerances;
    options.tolerances->angle_rad = DegToRad(5.0);
    const VerifyReport r =
        Verify(scene, layout, Perturbed(layout, {0, 0, 0}, DegToRad(3), 0, 0), options);
    EXPECT_EQ(r.cameras[0].verdict, CameraVerdict::kPass);
  }
}

TEST(Verify, PositionErrorIsInTheMountingFrame) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  // s = 3 is the corner V1; the camera belongs to edge V1 -> V2, which runs
  // along world +y with the room on its left, i.e. towards world -x.
  {
    const VerifyReport r =
        Verify(scene, layout, Perturbed(layout, {0, 0.05, 0}, 0, 0, 0));
    const CameraCheck& c = r.cameras[0];
    EXPECT_TRUE(c.error_mount.isApprox(Eigen::Vector3d(0.05, 0, 0), 1e-12));
    EXPECT_NEAR(c.position_error_m, 0.05, 1e-12);
    EXPECT_FALSE(c.position_ok);
    EXPECT_EQ(c.corrections,
              std::vector<std::string>{
                  "slide 50 mm along the rail towards V1 (decreasing distance s)"});
  }
  {
    const VerifyReport r =
        Verify(scene, layout, Perturbed(layout, {-0.04, 0, 0}, 0, 0, 0));
    EXPECT_TRUE(r.cameras[0].error_mount.isApprox(Eigen::Vector3d(0, 0.04, 0), 1e-12));
    EXPECT_EQ(r.cameras[0].corrections,
              std::vector<std::string>{"move 40 mm closer to the wall"});
  }
  {
    const VerifyReport r =
        Verify(scene, layout, Perturbed(layout, {0.02, -0.02, -0.025}, 0, 0, 0));
    const CameraCheck& c = r.cameras[0];
    EXPECT_TRUE(c.error_mount.isApprox(Eigen::Vector3d(-0.02, -0.02, -0.025), 1e-12));
    EXPECT_TRUE(
        Contains(c.corrections, "slide 20 mm along the rail towards V2 (increasing"));
    EXPECT_TRUE(Contains(c.corrections, "move 20 mm away from the wall (into the room)"));
    EXPECT_TRUE(Contains(c.corrections, "raise by 25 mm"));
  }
  {
    // 2.9 cm in any direction passes.
    const VerifyReport r =
        Verify(scene, layout,
               Perturbed(layout, Eigen::Vector3d(1, 1, 1).normalized() * 0.029, 0, 0, 0));
    EXPECT_TRUE(r.cameras[0].position_ok);
  }
}

TEST(Verify, FreeCameraUsesItsViewingDirection) {
  const geometry::Scene scene = TestScene();
  Layout layout;
  PlacedCamera c;
  c.id = "free";
  c.position = {2.0, 0.2, 2.4};
  c.orientation = {DegToRad(90.0), DegToRad(30.0), 0.0};  // looking along +y
  layout.cameras.push_back(c);
  const VerifyReport r = Verify(scene, layout, Perturbed(layout, {0, 0.06, 0}, 0, 0, 0));
  EXPECT_TRUE(r.cameras[0].error_mount.isApprox(Eigen::Vector3d(0.06, 0, 0), 1e-12));
  EXPECT_TRUE(Contains(r.cameras[0].corrections, "move 60 mm backwards"));
  const VerifyReport left =
      Verify(scene, layout, Perturbed(layout, {-0.05, 0, 0}, 0, 0, 0));
  EXPECT_TRUE(left.cameras[0].error_mount.isApprox(Eigen::Vector3d(0, 0.05, 0), 1e-12));
  EXPECT_TRUE(Contains(left.cameras[0].corrections, "move 50 mm to the right"));
}

// A ceiling camera's position error is in the ceiling's frame (along u = x,
// "in" = v = y, up), its surface id in the JSON report; a planned camera
// outside its surface's bounds is listed, without changing the verdicts.
TEST(Verify, CeilingCameraUsesTheSurfaceFrame) {
  geometry::Scene scene = TestScene();
  scene.surfaces.push_back(
      geometry::Surface::Ceiling("top", {{0, 0}, {3, 0}, {3, 3}, {0, 3}}, 2.9, 0.0, 0.5));
  geometry::StateBounds b = scene.bounds;
  b.pitch_min = DegToRad(80);
  b.pitch_max = DegToRad(90);
  scene.surface_bounds = {b};
  Layout layout;
  layout.cameras.push_back(
      MakeSurfaceCamera("c1", scene.surfaces[0], {1.8, 1.6, DegToRad(75.0), 0.3}));
  const VerifyReport r =
      Verify(scene, layout, Perturbed(layout, {0.01, -0.02, 0}, 0, 0, 0));
  EXPECT_TRUE(r.cameras[0].error_mount.isApprox(Eigen::Vector3d(0.01, -0.02, 0), 1e-12));
  EXPECT_EQ(r.cameras[0].surface_id, "top");
  EXPECT_TRUE(r.cameras[0].rail_id.empty());
  ASSERT_EQ(r.out_of_bounds.size(), 1u);
  EXPECT_NE(r.out_of_bounds[0].find("c1: pitch 75 deg outside surface \"top\""),
            std::string::npos)
      << r.out_of_bounds[0];
  EXPECT_TRUE(r.all_pass());
  const nlohmann::json j = nlohmann::json::parse(VerifyReportToJson(r));
  EXPECT_EQ(j["cameras"][0]["surface_id"], "top");
  EXPECT_EQ(j["out_of_bounds"].size(), 1u);
}

TEST(Verify, CoverageMatchesABruteForceCount) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  for (double yaw_deg : {-8.0, -14.0, 25.0}) {
    const AsBuilt built =
        Perturbed(layout, {0.01, 0, 0}, DegToRad(yaw_deg), DegToRad(1), 0);
    const VerifyReport r = Verify(scene, layout, built);
    const std::vector<geometry::Pose> poses = {built.cameras[0].world_T_camera()};
    const size_t full = BruteForceUncovered(roi, scene.camera.FullFov(), poses);
    const size_t reduced = BruteForceUncovered(roi, scene.camera.ReducedFov(), poses);
    EXPECT_EQ(r.full.uncovered, full) << yaw_deg;
    EXPECT_EQ(r.reduced.uncovered, reduced) << yaw_deg;
    EXPECT_GT(full, 0u) << yaw_deg;  // far beyond the tolerance, something is lost
    EXPECT_GE(reduced, full);
    size_t in_regions = 0;
    for (const UncoveredRegion& g : r.full.regions) in_regions += g.points;
    if (r.full.regions_total == r.full.regions.size()) {
      EXPECT_EQ(in_regions, full);
    }
    EXPECT_EQ(r.exit_code(), 1);
  }
}

// --volume: a cell certified by a camera has its 8 corners inside that camera's
// FOV (the FOV is convex, so the cube is inside iff its corners are), and a cell
// whose ball of CellBallRadius is inside is certified when nothing occludes:
// balls <= certified <= corners, for the full and the reduced FOV.
TEST(Verify, VolumeCellsBetweenTheBallAndTheCornerCounts) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  VerifyOptions options;
  options.volume = true;
  for (double yaw_deg : {0.0, -8.0, 25.0}) {
    const AsBuilt built = Perturbed(layout, {0.01, 0, 0}, DegToRad(yaw_deg), 0, 0);
    const VerifyReport r = Verify(scene, layout, built, options);
    ASSERT_TRUE(r.volume_full && r.volume_reduced);
    const geometry::Pose pose = built.cameras[0].world_T_camera();
    for (const bool full : {true, false}) {
      SCOPED_TRACE(std::to_string(yaw_deg) + (full ? " full" : " reduced"));
      const geometry::FovLimits fov =
          full ? scene.camera.FullFov() : scene.camera.ReducedFov();
      const coverage::VolumeCounts& v = full ? *r.volume_full : *r.volume_reduced;
      const double h = 0.5 * roi.step_m, rho = coverage::CellBallRadius(roi.step_m);
      const geometry::FovLimits eroded = coverage::ErodeFov(fov, rho);
      size_t corners = 0, balls = 0;
      for (size_t i = 0; i < roi.size(); ++i) {
        const Eigen::Vector3d c = roi.point(i);
        bool all = true;
        for (int k = 0; k < 8 && all; ++k) {
          const Eigen::Vector3d corner =
              c + h * Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
          all = coverage::FovInsideExact(fov, pose.inverse() * corner);
        }
        corners += all;
        balls += coverage::FovInsideExact(eroded, pose.inverse() * c, 1e-4);
      }
      EXPECT_EQ(v.cells, roi.size());
      EXPECT_LE(v.covered, corners);
      if (!r.occlusion) {
        EXPECT_GE(v.covered, balls);
      }
      EXPECT_GT(v.covered, 0u);
      EXPECT_EQ(v.uncovered, (full ? r.full : r.reduced).uncovered);
    }
  }
}

TEST(Verify, UncoveredRegionsAreConnectedComponents) {
  // Two separate ROI boxes, and a camera turned away from both: two regions,
  // each exactly one box, the larger first.
  geometry::Scene scene = TestScene();
  scene.roi.boxes.clear();
  geometry::RoiBox a, b;
  a.min = {0.5, 0.5, 1.0};
  a.max = {0.9, 0.9, 1.2};  // 5 x 5 x 3 = 75 points
  b.min = {2.0, 2.0, 1.0};
  b.max = {2.3, 2.3, 1.2};  // 4 x 4 x 3 = 48 points
  scene.roi.boxes = {a, b};
  const Layout layout = PlannedLayout(scene);
  const VerifyReport r =
      Verify(scene, layout, Perturbed(layout, {0, 0, 0}, DegToRad(180), 0, 0));
  EXPECT_EQ(r.cameras[0].verdict, CameraVerdict::kAdjust);
  EXPECT_EQ(r.full.uncovered, 123u);
  ASSERT_EQ(r.full.regions_total, 2u);
  ASSERT_EQ(r.full.regions.size(), 2u);
  EXPECT_EQ(r.full.regions[0].points, 75u);
  EXPECT_EQ(r.full.regions[1].points, 48u);
  EXPECT_TRUE(r.full.regions[0].min.isApprox(a.min, 1e-5));
  EXPECT_TRUE(r.full.regions[0].max.isApprox(a.max, 1e-5));
  EXPECT_TRUE(r.full.regions[1].min.isApprox(b.min, 1e-5));
  EXPECT_TRUE(r.full.regions[1].max.isApprox(b.max, 1e-5));
  EXPECT_TRUE(r.full.regions[0].centroid.isApprox(Eigen::Vector3d(0.7, 0.7, 1.1), 1e-5));
  // The list is capped, the total is not.
  VerifyOptions options;
  options.max_regions = 1;
  const VerifyReport capped =
      Verify(scene, layout, Perturbed(layout, {0, 0, 0}, DegToRad(180), 0, 0), options);
  EXPECT_EQ(capped.full.regions_total, 2u);
  EXPECT_EQ(capped.full.regions.size(), 1u);
}

TEST(Verify, MissingAndUnplannedCameras) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  {
    AsBuilt none;
    AsBuiltCamera other;
    other.id = "camX";  // measured, but not in the plan; sees nothing of the ROI
    other.position = {0, 0, 2.5};
    other.world_R_camera = geometry::RotationFromYpr({DegToRad(-90), 0, 0});
    none.cameras.push_back(other);
    const VerifyReport r = Verify(scene, layout, none);
    ASSERT_EQ(r.cameras.size(), 2u);
    EXPECT_EQ(r.cameras[0].id, "cam1");
    EXPECT_EQ(r.cameras[0].verdict, CameraVerdict::kMissing);
    EXPECT_EQ(r.cameras[1].id, "camX");
    EXPECT_EQ(r.cameras[1].verdict, CameraVerdict::kUnplanned);
    EXPECT_EQ(r.full.uncovered, r.full.points);  // cam1 is not there
    ASSERT_EQ(r.full.regions.size(), 1u);
    EXPECT_TRUE(r.full.regions[0].min.isApprox(scene.roi.boxes[0].min, 1e-5));
    EXPECT_TRUE(r.full.regions[0].max.isApprox(scene.roi.boxes[0].max, 1e-5));
    EXPECT_EQ(r.exit_code(), 1);
  }
  {
    // Everything planned is right, plus an extra camera: coverage complete,
    // still not the plan.
    AsBuilt built = Perturbed(layout, {0, 0, 0}, 0, 0, 0);
    AsBuiltCamera extra = built.cameras[0];
    extra.id = "spare";
    built.cameras.push_back(extra);
    const VerifyReport r = Verify(scene, layout, built);
    EXPECT_TRUE(r.coverage_complete());
    EXPECT_FALSE(r.all_pass());
    EXPECT_EQ(r.exit_code(), 1);
  }
}

TEST(Verify, TextAndJsonReports) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  const VerifyReport r =
      Verify(scene, layout, Perturbed(layout, {0, 0, 0}, DegToRad(3), DegToRad(-0.5), 0));
  const std::string text = FormatVerifyReport(r);
  EXPECT_NE(text.find("cam1"), std::string::npos);
  EXPECT_NE(text.find("ADJUST"), std::string::npos);
  EXPECT_NE(text.find("cam1: turn 3.0 deg right"), std::string::npos);
  EXPECT_NE(text.find("exit 1"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(VerifyReportToJson(r));
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_EQ(j["all_pass"], false);
  ASSERT_EQ(j["cameras"].size(), 1u);
  const nlohmann::json& c = j["cameras"][0];
  EXPECT_EQ(c["verdict"], "ADJUST");
  EXPECT_NEAR(c["error"]["yaw_deg"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(c["error"]["pitch_deg"].get<double>(), -0.5, 1e-9);
  EXPECT_EQ(c["within_tolerance"]["yaw"], false);
  EXPECT_EQ(c["within_tolerance"]["pitch"], true);
  EXPECT_NEAR(c["planned"]["orientation"]["pitch_deg"].get<double>(), 38.5, 1e-9);
  EXPECT_EQ(j["coverage"]["full_fov"]["points"], r.full.points);
  EXPECT_NEAR(j["tolerances"]["roll_total_deg"].get<double>(), 3.0, 1e-9);
}

TEST(Verify, TheSeedLabExampleFlagsItsTwoBadCameras) {
  // examples/seed-lab/asbuilt-example.yaml perturbs the example layout a little,
  // and cam3 (yaw +2.8 deg) and cam5 (45 mm low) beyond the tolerances.
  const std::string dir = std::string(VANTAGE_SOURCE_DIR) + "/examples/seed-lab/";
  const geometry::Scene scene = geometry::LoadScene(dir + "scene.yaml");
  const Layout layout = LoadLayout(dir + "asbuilt-example-layout.json", &scene);
  const AsBuilt built = LoadAsBuilt(dir + "asbuilt-example.yaml");
  const VerifyReport r = Verify(scene, layout, built);
  ASSERT_EQ(r.cameras.size(), layout.cameras.size());
  for (const CameraCheck& c : r.cameras) {
    const bool bad = c.id == "cam3" || c.id == "cam5";
    EXPECT_EQ(c.verdict, bad ? CameraVerdict::kAdjust : CameraVerdict::kPass) << c.id;
  }
  EXPECT_TRUE(r.coverage_complete());
  EXPECT_EQ(r.exit_code(), 1);
}

TEST(Verify, OptionsAreValidated) {
  VerifyOptions options;
  EXPECT_EQ(options.validate(), "");
  options.max_regions = 0;
  EXPECT_NE(options.validate(), "");
  options.max_regions = 5;
  options.tolerances = geometry::Tolerances{};
  options.tolerances->angle_rad = -1.0;
  EXPECT_NE(options.validate(), "");
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  EXPECT_THROW(Verify(scene, layout, Perturbed(layout, {0, 0, 0}, 0, 0, 0), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace vantage::report
