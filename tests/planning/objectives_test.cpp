#include "vantage/planning/objectives.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pso_test_scenes.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/report.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::planning {
namespace {

using coverage::Bitset;
using geometry::DegToRad;

CameraState RandomState(const StateBox& box, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return CameraState{box.lo[0] + u(rng) * (box.hi[0] - box.lo[0]),
                     box.lo[1] + u(rng) * (box.hi[1] - box.lo[1]),
                     box.lo[2] + u(rng) * (box.hi[2] - box.lo[2])};
}

// sum_P max(0, k - n(P)) from a report's per-point counts.
size_t Deficit(const coverage::CoverageReport& r, int k) {
  size_t d = 0;
  for (uint16_t v : r.n) d += v < k ? static_cast<size_t>(k - v) : 0;
  return d;
}

Bitset RandomMask(size_t n, double density, std::mt19937& rng) {
  std::bernoulli_distribution bit(density);
  Bitset b(n);
  for (size_t i = 0; i < n; ++i)
    if (bit(rng)) b.Set(i);
  return b;
}

TEST(RailStateSpace, ConcatenatesRailsInFileOrder) {
  const geometry::Scene scene = testing::TwoRailScene();
  const RailStateSpace space(scene);
  EXPECT_EQ(space.num_rails(), 2);
  EXPECT_DOUBLE_EQ(space.total_length(), 4.0 + 1.5);
  EXPECT_EQ(space.RailOf(0.0), 0);
  EXPECT_EQ(space.RailOf(3.99), 0);
  EXPECT_EQ(space.RailOf(4.0), 1);  // a boundary belongs to the next rail
  EXPECT_EQ(space.RailOf(5.5), 1);  // the end belongs to the last rail
  EXPECT_EQ(space.RailOf(-1.0), 0);
  EXPECT_EQ(space.RailOf(99.0), 1);

  // s = 4.5 is 0.5 m along "west": (-1, 1.0, 2.5), looking +x (inward normal).
  const CameraState state{4.5, DegToRad(20.0), DegToRad(10.0)};
  const geometry::Pose pose = space.WorldTCamera(state);
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(-1.0, 1.0, 2.5), 1e-12));
  const geometry::Pose expected =
      scene.rails[1].WorldTCamera(geometry::RailState{0.5, state.pitch, state.yaw});
  EXPECT_TRUE(pose.isApprox(expected, 1e-15));
  // Camera x axis: yaw 10 deg from +x, pitched down 20 deg.
  const Eigen::Vector3d forward = pose.linear().col(0);
  EXPECT_NEAR(forward.z(), -std::sin(DegToRad(20.0)), 1e-12);
  EXPECT_NEAR(std::atan2(forward.y(), forward.x()), DegToRad(10.0), 1e-12);

  const RailCameraState rs = space.ToRailState(state);
  EXPECT_EQ(rs.rail_id, "west");
  EXPECT_DOUBLE_EQ(rs.state.s, 0.5);
  const CameraState back = space.FromRailState(rs);
  EXPECT_DOUBLE_EQ(back.s, 4.5);
  EXPECT_THROW(space.FromRailState({"nope", {}}), std::invalid_argument);
}

TEST(RailStateSpace, ReadjustBoxIsTruncatedToLimitsAndOwnRail) {
  const geometry::Scene scene = testing::TwoRailScene();
  const RailStateSpace space(scene);
  const auto& b = scene.bounds;
  // Near the end of rail 0 and near the pitch/yaw limits.
  const StateBox box =
      space.ReadjustBox({3.8, b.pitch_max - 0.01, b.yaw_offset_min + 0.02});
  EXPECT_DOUBLE_EQ(box.lo[0], 3.8 - 0.5);
  EXPECT_DOUBLE_EQ(box.hi[0], 4.0);  // not into "west"
  EXPECT_DOUBLE_EQ(box.lo[1], b.pitch_max - 0.01 - b.readjust_pitch);
  EXPECT_DOUBLE_EQ(box.hi[1], b.pitch_max);
  EXPECT_DOUBLE_EQ(box.lo[2], b.yaw_offset_min);
  EXPECT_DOUBLE_EQ(box.hi[2], b.yaw_offset_min + 0.02 + b.readjust_yaw);
  const StateBox west = space.ReadjustBox({4.1, DegToRad(20), 0.0});
  EXPECT_DOUBLE_EQ(west.lo[0], 4.0);
  EXPECT_DOUBLE_EQ(west.hi[0], 4.6);
  const StateBox full = space.FullBox();
  EXPECT_DOUBLE_EQ(full.lo[0], 0.0);
  EXPECT_DOUBLE_EQ(full.hi[0], 5.5);
  EXPECT_DOUBLE_EQ(full.lo[1], b.pitch_min);
  EXPECT_DOUBLE_EQ(full.hi[2], b.yaw_offset_max);
}

// The incremental objectives against engine.Visible / Summarize from scratch.
class ObjectivesTest : public ::testing::TestWithParam<bool> {
 protected:
  geometry::Scene scene_ =
      GetParam() ? testing::TinyOccludedScene() : testing::TinyScene();
  coverage::CoverageEngine engine_ = coverage::MakeEngine(scene_);
  RailStateSpace space_{scene_};
};

TEST_P(ObjectivesTest, EngineHasTheExpectedOcclusion) {
  EXPECT_EQ(engine_.has_occlusion(), GetParam());
}

TEST_P(ObjectivesTest, VisibleWithinEqualsEngineVisibleAndCandidates) {
  const CoverageObjective objective(engine_);
  ObjectiveScratch scratch;
  std::mt19937 rng(7);
  const size_t n = objective.points();
  size_t occluded_somewhere = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const geometry::Pose pose = space_.WorldTCamera(RandomState(space_.FullBox(), rng));
    const Bitset visible = engine_.Visible(pose);
    occluded_somewhere += engine_.FovMask(pose).Count() - visible.Count();
    Bitset out;
    objective.Visible(pose, &out, &scratch);
    EXPECT_EQ(out, visible);
    // Dense and sparse candidate sets (both code paths).
    for (double density : {0.02, 0.5, 1.0}) {
      const Bitset cand = RandomMask(n, density, rng);
      objective.VisibleWithin(pose, cand, &out, &scratch);
      EXPECT_EQ(out, visible & cand) << "density " << density;
    }
  }
  if (GetParam()) {
    EXPECT_GT(occluded_somewhere, 0u) << "the pillar must occlude something";
  }
}

TEST_P(ObjectivesTest, IncrementalCountsEqualSummarizeFromScratch) {
  std::mt19937 rng(11);
  const size_t n = engine_.roi().size();
  for (int k : {1, 2}) {
    const CoverageObjective objective(engine_, k);
    ObjectiveScratch scratch;
    for (int trial = 0; trial < 30; ++trial) {
      const int fixed_count = trial % 4;  // 0..3 fixed cameras
      std::vector<geometry::Pose> poses;
      for (int c = 0; c <= fixed_count; ++c)
        poses.push_back(space_.WorldTCamera(RandomState(space_.FullBox(), rng)));
      const std::vector<Bitset> sets = engine_.VisibleMany(poses);
      const coverage::CoverageReport all = coverage::Summarize(sets, n, k);
      const size_t expected_uncovered = n - all.k_covered;
      const size_t expected_deficit = Deficit(all, k);
      if (k == 1) {
        EXPECT_EQ(expected_deficit, expected_uncovered);
      }

      // Add step: the last pose moves against the others.
      std::vector<const Bitset*> fixed;
      for (int c = 0; c < fixed_count; ++c) fixed.push_back(&sets[c]);
      const FixedCoverage fc = objective.MakeFixed(fixed);
      std::vector<Bitset> fixed_sets(sets.begin(), sets.begin() + fixed_count);
      EXPECT_EQ(fc.base_deficit, Deficit(coverage::Summarize(fixed_sets, n, k), k));
      EXPECT_EQ(objective.UncoveredWith(fc, poses.back(), &scratch), expected_deficit);

      // Final step's move evaluation.
      const CoverageObjective::Move move =
          objective.EvaluateMove(fc, poses.back(), &scratch);
      EXPECT_EQ(move.missing, expected_deficit);
      if (move.missing == 0) {
        EXPECT_EQ(move.visible, sets.back().Count());
      } else {
        EXPECT_EQ(move.visible, 0u);
      }

      // Readjust: all together.
      EXPECT_EQ(objective.UncoveredJoint(poses, &scratch), expected_deficit);
      EXPECT_EQ(CoverageDeficit(sets, n, k), expected_deficit);
      EXPECT_EQ(UncoveredCount(sets, n, k), expected_uncovered);
      EXPECT_EQ(SumN(sets), all.sum_n);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(FovOnlyAndOccluded, ObjectivesTest, ::testing::Bool());

TEST(ObjectivesTest, FinalMoveIsFeasibleWhenOthersCoverEverything) {
  // Cameras that already cover everything leave nothing needy: any move of one
  // more camera is feasible and reports its own visible count.
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const CoverageObjective objective(engine);
  const size_t n = objective.points();
  Bitset everything(n, true);
  const FixedCoverage fc = objective.MakeFixed({&everything});
  EXPECT_EQ(fc.base_deficit, 0u);
  EXPECT_TRUE(fc.needy.none());
  const RailStateSpace space(scene);
  ObjectiveScratch scratch;
  const geometry::Pose pose = space.WorldTCamera({1.4, DegToRad(25), 0.0});
  const auto move = objective.EvaluateMove(fc, pose, &scratch);
  EXPECT_EQ(move.missing, 0u);
  EXPECT_EQ(move.visible, engine.Visible(pose).Count());
  EXPECT_GT(move.visible, 0u);
}

TEST(InwardMargin, AnalyticCases) {
  const geometry::FovLimits fov = testing::PaperReducedFov();
  const double th = fov.tan_half_h, tv = fov.tan_half_v;
  int plane = -1;
  // On the axis at 2 m: the binding plane is the vertical side (tv < th).
  const double m = InwardMargin(fov, {2.0, 0.0, 0.0}, &plane);
  EXPECT_NEAR(m, (tv * 2.0 - 0.03) / std::sqrt(1.0 + tv * tv), 1e-15);
  EXPECT_EQ(plane, 4);  // +z first among the equal +z/-z
  // Close to the near plane.
  EXPECT_NEAR(InwardMargin(fov, {0.5, 0.0, 0.0}, &plane), 0.01, 1e-15);
  EXPECT_EQ(plane, 0);
  // Close to the far plane.
  EXPECT_NEAR(InwardMargin(fov, {4.3, 0.0, 0.0}, &plane), 0.07, 1e-12);
  EXPECT_EQ(plane, 1);
  // Exactly on the left plane: 0; beyond: negative.
  const double y_edge = th * 3.0 - 0.03;
  EXPECT_NEAR(InwardMargin(fov, {3.0, y_edge, 0.0}, &plane), 0.0, 1e-15);
  EXPECT_EQ(plane, 2);
  EXPECT_LT(InwardMargin(fov, {3.0, -y_edge - 0.01, 0.0}, &plane), 0.0);
  EXPECT_EQ(plane, 3);
  EXPECT_LT(InwardMargin(fov, {3.0, 0.0, -(tv * 3.0 - 0.03) - 0.01}, &plane), 0.0);
  EXPECT_EQ(plane, 5);
}

// Brute force: distance to each face plane from explicit normals n . p + d.
double BruteMargin(const geometry::FovLimits& f, const Eigen::Vector3d& p) {
  struct Plane {
    Eigen::Vector3d n;
    double d;
  };
  const Plane planes[6] = {
      {{1, 0, 0}, -f.x_min},
      {{-1, 0, 0}, f.x_max},
      {{f.tan_half_h, -1, 0}, -f.margin_y},
      {{f.tan_half_h, 1, 0}, -f.margin_y},
      {{f.tan_half_v, 0, -1}, -f.margin_z},
      {{f.tan_half_v, 0, 1}, -f.margin_z},
  };
  double best = 1e300;
  for (const auto& pl : planes) best = std::min(best, (pl.n.dot(p) + pl.d) / pl.n.norm());
  return best;
}

// More points than one chunk of the camera-by-camera gathering (1024): the
// same minimum as the brute force over all pairs.
TEST(MinMargin, MatchesBruteForceAcrossPointChunks) {
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const RailStateSpace space(scene);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(0.0, 2.4), y(0.0, 1.0), z(0.8, 1.2);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 3000; ++i) pts.push_back({x(rng), y(rng), z(rng)});
  const coverage::RoiSamples roi = coverage::MakeSamples(pts);
  std::vector<geometry::Pose> poses;
  for (int c = 0; c < 6; ++c)
    poses.push_back(space.WorldTCamera(RandomState(space.FullBox(), rng)));
  std::vector<Bitset> sets(poses.size(), Bitset(roi.size()));
  for (size_t c = 0; c < poses.size(); ++c)
    for (size_t i = 0; i < roi.size(); ++i)
      if (InwardMargin(engine.fov(), poses[c].inverse() * roi.point(i)) >= 0.0)
        sets[c].Set(i);
  double expected = 1e300;
  for (size_t i = 0; i < roi.size(); ++i) {
    double best_seen = -1e300, best_all = -1e300;
    for (size_t c = 0; c < poses.size(); ++c) {
      const double m = BruteMargin(engine.fov(), poses[c].inverse() * roi.point(i));
      best_all = std::max(best_all, m);
      if (sets[c].Test(i)) best_seen = std::max(best_seen, m);
    }
    expected =
        std::min(expected, best_seen > -1e300 ? best_seen : std::min(0.0, best_all));
  }
  EXPECT_NEAR(MinMargin(roi, engine.fov(), poses, sets).min_margin_m, expected, 1e-12);
}

TEST(MinMargin, MatchesBruteForceAndBoundsToleratedTranslation) {
  const geometry::Scene scene = testing::TinyScene();
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  const RailStateSpace space(scene);
  std::mt19937 rng(5);
  const auto& roi = engine.roi();
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<geometry::Pose> poses;
    for (int c = 0; c < 4; ++c)
      poses.push_back(space.WorldTCamera(RandomState(space.FullBox(), rng)));
    const std::vector<Bitset> sets = engine.VisibleMany(poses);
    for (int k : {1, 2}) {
      const MarginReport r = MinMargin(roi, engine.fov(), poses, sets, k);
      // Brute force in double over all (point, camera) pairs.
      double expected = 1e300;
      for (size_t i = 0; i < roi.size(); ++i) {
        std::vector<double> seen, all;
        for (size_t c = 0; c < poses.size(); ++c) {
          const Eigen::Vector3d pc = poses[c].inverse() * roi.point(i);
          const double m = BruteMargin(engine.fov(), pc);
          all.push_back(m);
          if (sets[c].Test(i)) seen.push_back(m);
        }
        std::sort(seen.rbegin(), seen.rend());
        std::sort(all.rbegin(), all.rend());
        const double point_margin = seen.size() >= static_cast<size_t>(k)
                                        ? seen[k - 1]
                                        : std::min(0.0, all[k - 1]);
        expected = std::min(expected, point_margin);
      }
      EXPECT_NEAR(r.min_margin_m, expected, 1e-12) << "trial " << trial << " k " << k;
    }
    // Per-point demands: each point's d-th best margin (0 = left out).
    std::vector<int> demand(roi.size());
    for (size_t i = 0; i < roi.size(); ++i) demand[i] = static_cast<int>(i % 3);
    const MarginReport r = MinMargin(roi, engine.fov(), poses, sets, 2, demand);
    double expected = 1e300;
    for (size_t i = 0; i < roi.size(); ++i) {
      if (demand[i] == 0) continue;
      std::vector<double> seen, all;
      for (size_t c = 0; c < poses.size(); ++c) {
        const double m = BruteMargin(engine.fov(), poses[c].inverse() * roi.point(i));
        all.push_back(m);
        if (sets[c].Test(i)) seen.push_back(m);
      }
      std::sort(seen.rbegin(), seen.rend());
      std::sort(all.rbegin(), all.rend());
      const size_t d = static_cast<size_t>(demand[i]);
      expected =
          std::min(expected, seen.size() >= d ? seen[d - 1] : std::min(0.0, all[d - 1]));
    }
    EXPECT_NEAR(r.min_margin_m, expected, 1e-12) << "trial " << trial << " demands";
  }
  EXPECT_THROW(
      MinMargin(roi, engine.fov(), {}, {}, 1, std::vector<int>(roi.size() + 1, 1)),
      std::invalid_argument);

  // A covered layout (one camera seeing a few points): a translation shorter
  // than the margin keeps every point inside that camera's FOV, a longer one
  // along the binding plane's normal does not.
  const geometry::Pose pose = space.WorldTCamera({1.2, DegToRad(25), 0.0});
  const Bitset seen = engine.Visible(pose);
  ASSERT_GT(seen.Count(), 0u);
  std::vector<Eigen::Vector3d> pts;
  for (size_t i : seen.Indices()) pts.push_back(roi.point(i));
  const coverage::RoiSamples sub = coverage::MakeSamples(pts);
  const Bitset all_seen(pts.size(), true);
  const MarginReport r = MinMargin(sub, engine.fov(), {pose}, {all_seen});
  ASSERT_GT(r.min_margin_m, 0.0);
  EXPECT_NEAR(r.min_margin_deg, geometry::RadToDeg(std::atan(r.min_margin_m / r.depth_m)),
              1e-12);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Vector3d dir(g(rng), g(rng), g(rng));
    dir.normalize();
    geometry::Pose moved = pose;
    moved.translation() += 0.999 * r.min_margin_m * dir;
    for (const auto& p : pts)
      ASSERT_GE(InwardMargin(engine.fov(), moved.inverse() * p), 0.0);
  }
  const geometry::FovLimits& f = engine.fov();
  const Eigen::Vector3d inward[6] = {{1, 0, 0},
                                     {-1, 0, 0},
                                     Eigen::Vector3d(f.tan_half_h, -1, 0).normalized(),
                                     Eigen::Vector3d(f.tan_half_h, 1, 0).normalized(),
                                     Eigen::Vector3d(f.tan_half_v, 0, -1).normalized(),
                                     Eigen::Vector3d(f.tan_half_v, 0, 1).normalized()};
  ASSERT_GE(r.plane, 0);
  geometry::Pose moved = pose;
  moved.translation() += 1.01 * r.min_margin_m * (pose.linear() * inward[r.plane]);
  EXPECT_LT(InwardMargin(f, moved.inverse() * pts[r.point]), 0.0);
}

}  // namespace
}  // namespace vantage::planning
