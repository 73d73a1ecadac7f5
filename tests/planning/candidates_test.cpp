#include "vantage/planning/candidates.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "bounds_check.hpp"
#include "set_cover_test_scenes.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/face.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::planning {
namespace {

using geometry::DegToRad;

TEST(Candidates, AxisSamplesIncludeBothEndsWithinTheStep) {
  const auto a = AxisSamples(DegToRad(10), DegToRad(30), DegToRad(5));
  ASSERT_EQ(a.size(), 5u);
  EXPECT_DOUBLE_EQ(a.front(), DegToRad(10));
  EXPECT_DOUBLE_EQ(a.back(), DegToRad(30));
  EXPECT_NEAR(a[2], DegToRad(20), 1e-15);
  const auto b = AxisSamples(0.0, 1.0, 0.3);  // 4 intervals of 0.25
  ASSERT_EQ(b.size(), 5u);
  for (size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b[i], 0.25 * i, 1e-15);
  EXPECT_EQ(AxisSamples(0.5, 0.5, 0.1), std::vector<double>{0.5});
}

TEST(Candidates, RailSamplesStepAlongAndHitVerticesAndEnd) {
  // The seed lab's rail: 3 + 3.5 + 3 + 3.23 m.
  const geometry::Rail rail(
      "lab",
      {{0, 0, 2.55}, {3, 0, 2.55}, {3, 3.5, 2.55}, {0, 3.5, 2.55}, {0, 0.27, 2.55}},
      false, geometry::InwardSide::kLeft);
  const auto s = RailSSamples(rail, 0.1, true);
  // 0, 0.1, ..., 12.7 (128 samples) and the end 12.73; the vertices 3, 6.5, 9.5
  // coincide with grid samples (within 1e-9).
  ASSERT_EQ(s.size(), 129u);
  EXPECT_DOUBLE_EQ(s.front(), 0.0);
  EXPECT_NEAR(s.back(), 12.73, 1e-12);
  for (double v : {3.0, 6.5, 9.5}) {
    bool found = false;
    for (double x : s) found = found || std::abs(x - v) < 1e-9;
    EXPECT_TRUE(found) << v;
  }
  for (size_t i = 1; i < s.size(); ++i) EXPECT_LE(s[i] - s[i - 1], 0.1 + 1e-9);
  // A step that misses the vertices: they are added.
  const auto coarse = RailSSamples(rail, 0.7, true);
  for (double v : {3.0, 6.5, 9.5}) {
    bool found = false;
    for (double x : coarse) found = found || std::abs(x - v) < 1e-12;
    EXPECT_TRUE(found) << v;
  }
  const auto no_vertices = RailSSamples(rail, 0.7, false);
  EXPECT_EQ(no_vertices.size(), coarse.size() - 3);
}

TEST(Candidates, ClosedRailsWrapWithoutDuplicatingTheStart) {
  const geometry::Rail ring("ring", {{0, 0, 2}, {2, 0, 2}, {2, 2, 2}, {0, 2, 2}}, true,
                            geometry::InwardSide::kLeft);
  const auto s = RailSSamples(ring, 0.5, true);
  ASSERT_EQ(s.size(), 16u);  // 8 m / 0.5, no sample at 8 (= 0)
  EXPECT_DOUBLE_EQ(s.front(), 0.0);
  EXPECT_NEAR(s.back(), 7.5, 1e-12);
}

TEST(Candidates, GridOrderAndCount) {
  const geometry::Scene scene = testing::CornerScene();
  CandidateGridOptions o;
  o.s_step_m = 0.5;
  o.pitch_step_rad = DegToRad(10);
  o.yaw_step_rad = DegToRad(20);
  const auto c = MakeCandidates(scene, o);
  const size_t ns = RailSSamples(scene.rails[0], 0.5, true).size();
  ASSERT_EQ(c.size(), ns * 3 * 5);  // pitch 20, 30, 40; yaw -40..40 by 20
  // s-major, then pitch, then yaw.
  EXPECT_DOUBLE_EQ(c[0].state.s, 0.0);
  EXPECT_DOUBLE_EQ(c[0].state.pitch, DegToRad(20));
  EXPECT_DOUBLE_EQ(c[0].state.yaw_offset, DegToRad(-40));
  EXPECT_DOUBLE_EQ(c[1].state.yaw_offset, DegToRad(-20));
  EXPECT_DOUBLE_EQ(c[5].state.pitch, DegToRad(30));
  EXPECT_DOUBLE_EQ(c[15].state.s, 0.5);
  o.single_pitch = true;
  const auto single = MakeCandidates(scene, o);
  ASSERT_EQ(single.size(), ns * 5);
  EXPECT_DOUBLE_EQ(single[0].state.pitch, DegToRad(30));
  // Poses are the rail's.
  const auto poses = CandidatePoses(scene, c);
  for (size_t i = 0; i < c.size(); i += 7)
    EXPECT_TRUE(poses[i].isApprox(scene.rails[0].WorldTCamera(c[i].state), 1e-15));
  o.s_step_m = 0.0;
  EXPECT_FALSE(o.validate().empty());
  EXPECT_THROW(MakeCandidates(scene, o), std::invalid_argument);
}

TEST(Candidates, VisibilityIsTheEnginesPerPose) {
  const geometry::Scene scene = testing::CornerScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  CandidateGridOptions o;
  o.s_step_m = 0.4;
  const auto poses = CandidatePoses(scene, MakeCandidates(scene, o));
  std::vector<double> fractions;
  const auto sets = CandidateVisibility(engine, poses, nullptr, [&](const Progress& p) {
    fractions.push_back(p.fraction);
  });
  ASSERT_EQ(sets.size(), poses.size());
  size_t nonempty = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(sets[i], engine.Visible(poses[i]));
    nonempty += sets[i].any();
  }
  EXPECT_GT(nonempty, poses.size() / 4);
  ASSERT_FALSE(fractions.empty());
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  StopToken stop;
  stop.RequestStop();
  EXPECT_TRUE(CandidateVisibility(engine, poses, &stop).empty());
}

TEST(Candidates, FaceVisibilityIsFaceVisiblePerPose) {
  const geometry::Scene scene = testing::CornerScene();
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  const coverage::FaceElements faces = coverage::MakeFaceElements(roi, DegToRad(30), 1.0);
  CandidateGridOptions o;
  o.s_step_m = 0.5;
  const auto poses = CandidatePoses(scene, MakeCandidates(scene, o));
  const geometry::FovLimits fov = scene.camera.ReducedFov();
  for (auto test : {coverage::FaceFovTest::kFov3d, coverage::FaceFovTest::kHorizontal}) {
    const auto sets =
        CandidateFaceVisibility(faces, poses, fov, DegToRad(30), nullptr, test, 2);
    ASSERT_EQ(sets.size(), poses.size());
    for (size_t i = 0; i < poses.size(); ++i)
      EXPECT_EQ(sets[i],
                coverage::FaceVisible(faces, poses[i], fov, DegToRad(30), nullptr, test));
  }
}

// Property test over random surfaces (ceilings and tilted patches) and bounds:
// every surface candidate lies on its surface's plane, inside its polygon and
// inside its bounds, its pose is the surface's, and the positions are the
// polygon's grid points (spacing apart on both axes).
TEST(Candidates, SurfaceCandidatesLieOnTheSurfaceInsideItsBounds) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int surface_candidates = 0;
  for (int trial = 0; trial < 20; ++trial) {
    geometry::Scene scene = testing::CornerScene();
    const double w = 1.0 + 3.0 * u(rng), h = 1.0 + 2.0 * u(rng);
    const double spacing = 0.3 + 0.5 * u(rng);
    if (trial % 2 == 0) {
      // A triangle-cut ceiling: not every bounding-grid point is inside.
      scene.surfaces.push_back(
          geometry::Surface::Ceiling("s", {{0, 0}, {w, 0}, {w, h}, {0.3 * w, h}},
                                     2.0 + u(rng), DegToRad(30), spacing));
    } else {
      // A wall patch tilted back by up to 20 deg, facing +y.
      const double tilt = DegToRad(20.0 * u(rng));
      const Eigen::Vector3d up(0, -std::sin(tilt), std::cos(tilt));
      const Eigen::Vector3d o(0.5, -0.4, 0.8);
      scene.surfaces.push_back(
          geometry::Surface::Patch("s",
                                   {o, o + Eigen::Vector3d(w, 0, 0),
                                    o + Eigen::Vector3d(w, 0, 0) + h * up, o + h * up},
                                   0.0, spacing));
    }
    geometry::StateBounds b;
    b.pitch_min = DegToRad(-20.0 + 60.0 * u(rng));
    b.pitch_max = b.pitch_min + DegToRad(40.0 * u(rng));
    b.yaw_offset_min = DegToRad(-90.0 * u(rng));
    b.yaw_offset_max = DegToRad(90.0 * u(rng));
    scene.surface_bounds = {b};
    const geometry::Surface& surface = scene.surfaces[0];
    CandidateGridOptions o;
    o.s_step_m = 0.5;
    o.pitch_step_rad = DegToRad(10);
    o.yaw_step_rad = DegToRad(20);
    const std::vector<Candidate> all = MakeCandidates(scene, o);
    EXPECT_LE(all.size(), CountCandidates(scene, o));
    const std::vector<geometry::Pose> poses = CandidatePoses(scene, all);
    std::set<std::pair<double, double>> positions;
    for (size_t i = 0; i < all.size(); ++i) {
      const Candidate& c = all[i];
      if (c.surface < 0) continue;
      ++surface_candidates;
      ASSERT_EQ(c.surface, 0);
      const geometry::SurfaceState& st = c.surface_state;
      EXPECT_TRUE(surface.Contains(st.u, st.v, 1e-9)) << st.u << ", " << st.v;
      const Eigen::Vector3d p = poses[i].translation();
      EXPECT_NEAR((p - surface.origin()).dot(surface.normal()), 0.0, 1e-9);
      testing::ExpectWithinBounds(st.pitch, st.yaw_offset, b, "surface candidate", 1e-12);
      EXPECT_TRUE(poses[i].isApprox(surface.WorldTCamera(st), 1e-12));
      // The grid: offsets from the polygon's minimum corner are whole steps.
      double u0 = INFINITY, v0 = INFINITY;
      for (const auto& q : surface.polygon_uv()) {
        u0 = std::min(u0, q.x());
        v0 = std::min(v0, q.y());
      }
      const double iu = (st.u - u0) / spacing, iv = (st.v - v0) / spacing;
      EXPECT_NEAR(iu, std::round(iu), 1e-9);
      EXPECT_NEAR(iv, std::round(iv), 1e-9);
      positions.insert({st.u, st.v});
    }
    // Every grid point inside the polygon is a position (brute force over the
    // bounding grid).
    size_t expected = 0;
    double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
    for (const auto& q : surface.polygon_uv()) {
      u0 = std::min(u0, q.x());
      v0 = std::min(v0, q.y());
      u1 = std::max(u1, q.x());
      v1 = std::max(v1, q.y());
    }
    for (int i = 0; u0 + i * spacing <= u1 + 1e-9; ++i)
      for (int j = 0; v0 + j * spacing <= v1 + 1e-9; ++j)
        expected += surface.Contains(u0 + i * spacing, v0 + j * spacing, 1e-9);
    EXPECT_EQ(positions.size(), expected);
  }
  EXPECT_GT(surface_candidates, 100);
}

// Each rail samples its own bounds (the global ones only where it has none).
TEST(Candidates, PerRailBoundsAreSampled) {
  const geometry::Scene scene = testing::TwoRailsWithOwnBounds(31, 33, -5, 5);
  const geometry::StateBounds& tight = scene.rail_bounds[1];
  CandidateGridOptions o;
  o.s_step_m = 0.5;
  int on_second = 0;
  for (const Candidate& c : MakeCandidates(scene, o)) {
    on_second += c.rail == 1;
    testing::ExpectWithinBounds(c.state.pitch, c.state.yaw_offset,
                                c.rail == 1 ? tight : scene.bounds, "rail candidate",
                                1e-12);
  }
  // 5 s samples x 2 pitches (31, 33) x 3 yaws (-5, 0, 5).
  EXPECT_EQ(on_second, 5 * 2 * 3);
}

// A layout of chosen candidates keeps each one's mount record and pose.
TEST(Candidates, LayoutFromCandidatesRecordsRailsAndSurfaces) {
  const geometry::Scene scene = testing::WithCeilingAndRailBounds(testing::CornerScene());
  CandidateGridOptions o;
  o.s_step_m = 1.0;
  const std::vector<Candidate> all = MakeCandidates(scene, o);
  const int last = static_cast<int>(all.size()) - 1;
  ASSERT_GE(all[last].surface, 0);
  ASSERT_LT(all[0].surface, 0);
  const Layout layout = LayoutFromCandidates(scene, all, {0, last});
  ASSERT_EQ(layout.cameras.size(), 2u);
  EXPECT_EQ(layout.cameras[1].id, "cam2");
  ASSERT_TRUE(layout.cameras[0].rail);
  EXPECT_FALSE(layout.cameras[0].surface);
  ASSERT_TRUE(layout.cameras[1].surface);
  EXPECT_FALSE(layout.cameras[1].rail);
  EXPECT_EQ(layout.cameras[1].surface->surface_id, "ceiling");
  EXPECT_DOUBLE_EQ(layout.cameras[1].surface->state.u, all[last].surface_state.u);
  EXPECT_TRUE(layout.cameras[1].world_T_camera().isApprox(CandidatePose(scene, all[last]),
                                                          1e-12));
}

}  // namespace
}  // namespace vantage::planning
