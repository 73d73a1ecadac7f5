#include "refine_surrogate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pso_test_scenes.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::planning::detail {
namespace {

using geometry::DegToRad;

double PlainSigma(double t) { return 0.5 * (1.0 + t / std::sqrt(1.0 + t * t)); }

// A 12 x 1 m strip in front of a 12.8 m rail: many tiles, and each camera
// reaches only a few of them.
geometry::Scene StripScene(bool occluded) {
  geometry::Scene s = occluded ? testing::TinyOccludedScene() : testing::TinyScene();
  s.rails.clear();
  s.rails.emplace_back("front",
                       std::vector<Eigen::Vector3d>{{-0.2, -1.5, 2.0}, {12.6, -1.5, 2.0}},
                       /*closed=*/false, geometry::InwardSide::kLeft);
  s.roi.step_m = 0.1;
  s.roi.boxes.front().min = {0.0, 0.0, 0.8};
  s.roi.boxes.front().max = {12.0, 1.0, 1.2};
  return s;
}

// The objective of refine_surrogate.hpp, straight from its definition: every
// camera-point pair in double, in ROI order, no tiles and no culling.
double Reference(const coverage::CoverageEngine& engine, const RefineOptions& o, int k,
                 const std::vector<geometry::Pose>& poses) {
  const coverage::RoiSamples& roi = engine.roi();
  const geometry::FovLimits& f = engine.fov();
  const bool sum = o.objective == RefineOptions::Objective::kSumN;
  const double cut =
      sum ? o.cutoff_widths * o.sigmoid_width_m : std::numeric_limits<double>::infinity();
  const double nh = std::sqrt(1.0 + f.tan_half_h * f.tan_half_h);
  const double nv = std::sqrt(1.0 + f.tan_half_v * f.tan_half_v);
  const double ray_from = -4.0 * (sum ? std::max(o.sigmoid_width_m, o.coverage_width_m)
                                      : o.margin_softness_m);
  double sigma = 0.0, penalty = 0.0;
  std::vector<double> mk(roi.size());
  for (size_t i = 0; i < roi.size(); ++i) {
    std::vector<double> m;
    for (const geometry::Pose& pose : poses) {
      const Eigen::Vector3d p = pose.inverse() * roi.point(i);
      double v = std::min({p.x() - f.x_min, f.x_max - p.x(),
                           (f.tan_half_h * p.x() - f.margin_y - std::fabs(p.y())) / nh,
                           (f.tan_half_v * p.x() - f.margin_z - std::fabs(p.z())) / nv});
      if (engine.occluder() != nullptr && v > ray_from) {
        const Eigen::Vector3f o3 = pose.translation().cast<float>();
        uint8_t occ = 0;
        engine.occluder()->Occluded(o3, &roi.x[i], &roi.y[i], &roi.z[i], 1, &occ);
        if (occ) v = RefineSurrogate::kOccludedMargin;
      }
      m.push_back(v);
      if (sum) sigma += RefineSurrogate::CutSigma(v, o.sigmoid_width_m, cut);
    }
    std::sort(m.rbegin(), m.rend());
    mk[i] = static_cast<int>(m.size()) >= k ? m[k - 1]
                                            : -std::numeric_limits<double>::infinity();
    if (sum) penalty += 1.0 - RefineSurrogate::CutSigma(mk[i], o.coverage_width_m, cut);
  }
  if (sum) return sigma - o.coverage_weight * penalty;
  const double t = o.margin_softness_m;
  const double lo = *std::min_element(mk.begin(), mk.end());
  double total = 0.0;
  for (double v : mk) total += std::exp(-(v - lo) / t);
  return lo - t * std::log(total);
}

std::vector<geometry::Pose> RandomPoses(const geometry::Scene& scene, int n,
                                        uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> s(0.0, scene.rails.front().length());
  std::uniform_real_distribution<double> pitch(DegToRad(10), DegToRad(50));
  std::uniform_real_distribution<double> yaw(DegToRad(-40), DegToRad(40));
  std::vector<geometry::Pose> poses;
  for (int c = 0; c < n; ++c)
    poses.push_back(scene.rails.front().WorldTCamera({s(rng), pitch(rng), yaw(rng)}));
  return poses;
}

TEST(RefineSurrogate, CutSigmaIsZeroBelowTheCutoffContinuousAndIncreasing) {
  const double w = 0.05, cut = 1.0;
  EXPECT_EQ(RefineSurrogate::CutSigma(-cut, w, cut), 0.0);
  EXPECT_EQ(RefineSurrogate::CutSigma(-5.0, w, cut), 0.0);
  EXPECT_EQ(RefineSurrogate::CutSigma(-std::numeric_limits<double>::infinity(), w, cut),
            0.0);
  EXPECT_NEAR(RefineSurrogate::CutSigma(-cut + 1e-9, w, cut), 0.0, 1e-9);
  EXPECT_NEAR(RefineSurrogate::CutSigma(0.0, w, cut), 0.5, 1e-3);  // 0.5 before scaling
  EXPECT_NEAR(RefineSurrogate::CutSigma(50.0, w, cut), 1.0, 1e-6);
  double last = 0.0;
  for (double m = -cut; m < cut; m += 0.01) {
    const double v = RefineSurrogate::CutSigma(m, w, cut);
    EXPECT_GE(v, last) << m;
    last = v;
  }
  // No cutoff: the plain sigmoid.
  const double inf = std::numeric_limits<double>::infinity();
  for (double m : {-3.0, -0.2, 0.0, 0.07})
    EXPECT_DOUBLE_EQ(RefineSurrogate::CutSigma(m, w, inf), PlainSigma(m / w)) << m;
}

// The tiled, culled evaluation equals the pair-by-pair definition (up to the
// float margins and the sum order), with and without occlusion, k = 1 and 2,
// in both objectives; and it does skip camera-tile pairs on the strip.
TEST(RefineSurrogate, EqualsTheDefinitionEvaluatedPairByPair) {
  for (bool occluded : {false, true}) {
    const geometry::Scene scene = StripScene(occluded);
    const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
    ASSERT_GT(engine.roi().size(), 4 * RefineSurrogate::kBlock);
    for (auto objective :
         {RefineOptions::Objective::kSumN, RefineOptions::Objective::kMinMargin}) {
      for (int k : {1, 2})
        for (double weight : {0.0, 200.0}) {
          // Weight 0: the sigmoid sum alone, not swamped by the penalty.
          RefineOptions o;
          o.objective = objective;
          o.coverage_weight = weight;
          const RefineSurrogate surrogate(engine, o, k);
          EXPECT_GT(surrogate.num_blocks(), 4u);
          for (uint64_t seed = 1; seed <= 3; ++seed) {
            const std::vector<geometry::Pose> poses = RandomPoses(scene, 6, seed);
            const double want = Reference(engine, o, k, poses);
            const double got = surrogate.Value(poses);
            // Margins are float in the surrogate (about 1e-7 m here).
            EXPECT_NEAR(got, want, 1e-6 * std::max(1.0, std::fabs(want)))
                << "occluded " << occluded << " k " << k << " seed " << seed << " sum "
                << (objective == RefineOptions::Objective::kSumN) << " weight " << weight;
          }
          if (objective == RefineOptions::Objective::kSumN)
            EXPECT_GT(surrogate.pairs_skipped(), surrogate.pairs_evaluated());
          else
            EXPECT_EQ(surrogate.pairs_skipped(), 0u);
        }
    }
  }
}

// The thread count does not change the value (fixed blocks, fixed order).
TEST(RefineSurrogate, SameValueOnOneThreadAndOnMany) {
  const geometry::Scene scene = StripScene(true);
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
  RefineOptions o;
  const RefineSurrogate surrogate(engine, o, 1);
  const std::vector<geometry::Pose> poses = RandomPoses(scene, 8, 7);
  const double many = surrogate.Value(poses);
  tbb::task_arena one(1);
  const double single = one.execute([&] { return surrogate.Value(poses); });
  EXPECT_EQ(many, single);
}

}  // namespace
}  // namespace vantage::planning::detail
