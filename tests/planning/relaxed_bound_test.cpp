#include "vantage/planning/relaxed_bound.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <random>

#include "set_cover_test_scenes.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/face.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/planning/candidates.hpp"
#include "vantage/planning/set_cover.hpp"

namespace vantage::planning {
namespace {

using coverage::Bitset;
using geometry::DegToRad;

double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// A random state inside the cell (uniform), or one of its corners.
geometry::RailState RandomState(const StateCell& c, std::mt19937_64& rng, bool corner) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto pick = [&](double lo, double hi) {
    if (corner) return u(rng) < 0.5 ? lo : hi;
    return lo + (hi - lo) * u(rng);
  };
  return {pick(c.s_lo, c.s_hi), pick(c.pitch_lo, c.pitch_hi), pick(c.yaw_lo, c.yaw_hi)};
}

// Cells containing the state (closed intervals).
std::vector<const StateCell*> CellsOf(const std::vector<StateCell>& cells,
                                      const geometry::RailState& s) {
  std::vector<const StateCell*> out;
  for (const StateCell& c : cells)
    if (s.s >= c.s_lo && s.s <= c.s_hi && s.pitch >= c.pitch_lo &&
        s.pitch <= c.pitch_hi && s.yaw_offset >= c.yaw_lo && s.yaw_offset <= c.yaw_hi)
      out.push_back(&c);
  return out;
}

// Whether the pose of `s` lies within the radii of cell `c`.
bool WithinRadii(const geometry::Rail& rail, const StateCell& c,
                 const geometry::RailState& s) {
  const geometry::Pose p = rail.WorldTCamera(s);
  const geometry::Pose q = rail.WorldTCamera(c.centre);
  const double angle = RotationAngle(q.linear(), p.linear());
  const double yaw = std::abs(
      geometry::WrapAngle(rail.Orientation(s).yaw - rail.Orientation(c.centre).yaw));
  const double dist = (p.translation() - q.translation()).norm();
  return angle <= c.rotation_bound_rad + 1e-9 && yaw <= c.yaw_bound_rad + 1e-9 &&
         dist <= c.translation_bound_m + 1e-9;
}

TEST(RelaxedBound, CellsCoverEveryStateWithSoundRadii) {
  const geometry::Scene scene = testing::CornerScene();
  StateCellOptions o;
  o.s_step_m = 0.3;
  o.pitch_step_rad = DegToRad(7);
  o.yaw_step_rad = DegToRad(9);
  const auto cells = MakeStateCells(scene, o);
  const geometry::Rail& rail = scene.rails[0];
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> special = {0.0, rail.length()};
  for (size_t e = 1; e + 1 < rail.cumulative_lengths().size(); ++e) {
    const double v = rail.cumulative_lengths()[e];
    for (double d :
         {-0.05, -0.05 - 1e-12, -0.05 + 1e-12, 0.0, 0.05, 0.05 - 1e-12, 0.05 + 1e-12})
      special.push_back(v + d);
  }
  const auto& b = scene.bounds;
  for (int i = 0; i < 4000; ++i) {
    geometry::RailState s;
    s.s = i < static_cast<int>(special.size() * 10) ? special[i % special.size()]
                                                    : rail.length() * u(rng);
    s.pitch =
        i % 7 == 0 ? b.pitch_max : b.pitch_min + (b.pitch_max - b.pitch_min) * u(rng);
    s.yaw_offset =
        i % 5 == 0 ? b.yaw_offset_min
                   : b.yaw_offset_min + (b.yaw_offset_max - b.yaw_offset_min) * u(rng);
    const auto in = CellsOf(cells, s);
    ASSERT_FALSE(in.empty()) << "state s=" << s.s << " not in any cell";
    bool sound = false;
    for (const StateCell* c : in) sound = sound || WithinRadii(rail, *c, s);
    EXPECT_TRUE(sound) << "s=" << s.s << " pitch=" << s.pitch << " yaw=" << s.yaw_offset;
  }
  // Cells are not needlessly wide: away from the corner only the angle steps count.
  double smallest = 1e9;
  for (const StateCell& c : cells) smallest = std::min(smallest, c.rotation_bound_rad);
  EXPECT_LE(smallest, DegToRad(3.5 + 4.5) + 1e-9);  // half of 7 deg + half of 9 deg
  // The corner zone has its own cells (bisector yaw): no cell mixes the jump.
  double largest = 0.0;
  for (const StateCell& c : cells) largest = std::max(largest, c.rotation_bound_rad);
  EXPECT_LE(largest, DegToRad(3.5 + 4.5) + 1e-9);
}

TEST(RelaxedBound, RelaxedFovContainsEveryPointSeenFromNearbyPoses) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    geometry::FovLimits fov = testing::NarrowFov();
    fov.tan_half_h = std::tan(DegToRad(10.0 + 40.0 * u(rng)));
    fov.tan_half_v = std::tan(DegToRad(10.0 + 30.0 * u(rng)));
    fov.margin_y = 0.05 * u(rng);
    fov.margin_z = 0.05 * u(rng);
    const double r_a = trial % 10 == 0 ? 0.0 : DegToRad(12.0) * u(rng);
    const double r_t = trial % 7 == 0 ? 0.0 : 0.2 * u(rng);
    const bool planar = trial % 3 == 0;
    // A slack of 1e-9 m only absorbs the rounding of points generated exactly
    // on the FOV's faces (the planner's slack is >= 1e-7 m).
    const RelaxedFov relaxed(fov, PlaneWidening::Uniform(r_a), r_t, planar, 1e-9);
    // The rail version: yaw within +-dyaw, pitch within +-dpitch of theta_c.
    const double theta_c = DegToRad(-10.0 + 60.0 * u(rng));
    const double dyaw = r_a * u(rng), dpitch = r_a * u(rng);
    const RelaxedFov rail_relaxed(fov, RailCellWidening(fov, theta_c, dyaw, dpitch), r_t,
                                  false, 1e-9);
    for (int i = 0; i < 3000; ++i) {
      // A point q inside the FOV of the moved pose, often on its boundary.
      double x = fov.x_min + (fov.x_max - fov.x_min) * u(rng);
      if (i % 4 == 0) x = u(rng) < 0.5 ? fov.x_min : fov.x_max;
      const double ymax = fov.tan_half_h * x - fov.margin_y;
      const double zmax = fov.tan_half_v * x - fov.margin_z;
      if (ymax < 0 || zmax < 0) continue;
      double y = ymax * (2 * u(rng) - 1), z = zmax * (2 * u(rng) - 1);
      if (i % 3 == 0) y = u(rng) < 0.5 ? ymax : -ymax;
      if (i % 5 == 0) z = u(rng) < 0.5 ? zmax : -zmax;
      if (planar) z = 0.0;
      const Eigen::Vector3d q(x, y, z);
      // A rotation by <= r_a (about z only when planar) and a shift by <= r_t.
      Eigen::Vector3d axis = planar
                                 ? Eigen::Vector3d::UnitZ()
                                 : Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      const double angle = (i % 2 == 0 ? 1.0 : u(rng)) * r_a;
      const Eigen::Matrix3d rot = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      Eigen::Vector3d t(g(rng), g(rng), planar ? 0.0 : g(rng));
      t = t.normalized() * (i % 2 == 1 ? 1.0 : u(rng)) * r_t;
      const Eigen::Vector3d p = rot * q + t;
      ASSERT_TRUE(relaxed.Contains(p)) << "trial " << trial << " q=" << q.transpose()
                                       << " r_a=" << r_a << " r_t=" << r_t;
      if (planar) continue;
      // p seen from the centre Ry(theta_c) of a pose Rz(a) Ry(theta_c + b).
      const double a =
          (i % 2 == 0 ? 1.0 : 2 * u(rng) - 1) * dyaw * (u(rng) < 0.5 ? -1 : 1);
      const double b =
          (i % 3 == 0 ? 1.0 : 2 * u(rng) - 1) * dpitch * (u(rng) < 0.5 ? -1 : 1);
      const Eigen::Matrix3d centre = geometry::RotationFromYpr({0.0, theta_c, 0.0});
      const Eigen::Matrix3d pose = geometry::RotationFromYpr({a, theta_c + b, 0.0});
      const Eigen::Vector3d p_rail = centre.transpose() * pose * q + t;
      ASSERT_TRUE(rail_relaxed.Contains(p_rail))
          << "trial " << trial << " q=" << q.transpose() << " yaw " << a << " pitch "
          << b;
    }
  }
}

TEST(RelaxedBound, RailWideningIsSharperThanTheRotationBound) {
  const geometry::FovLimits fov = testing::NarrowFov();
  const PlaneWidening w =
      RailCellWidening(fov, DegToRad(20), DegToRad(2.5), DegToRad(2.5));
  for (double v : {w.left, w.right, w.top, w.bottom, w.axis}) {
    EXPECT_LE(v, DegToRad(5.0) + 1e-9);
    EXPECT_GE(v, DegToRad(2.5) - 1e-9);  // at least the pitch or the yaw part
  }
  // The top plane of a camera pitched down by about its half angle hardly
  // turns with yaw: ~pitch only.
  const PlaneWidening t =
      RailCellWidening(fov, std::atan(fov.tan_half_v), DegToRad(4), 0.0);
  EXPECT_LT(t.top, DegToRad(0.01));
  // The bottom normal, pitched by the half angle, is 2 * half_v = 30 deg off the
  // vertical: |u_xy| = sin 30.
  EXPECT_NEAR(t.bottom, 2.0 * std::asin(0.5 * std::sin(DegToRad(2))), 1e-9);
  // Pure pitch turns the y planes by sin(half_h) of it.
  const PlaneWidening p = RailCellWidening(fov, 0.0, 0.0, DegToRad(4));
  EXPECT_NEAR(p.left, DegToRad(4) * std::sin(std::atan(fov.tan_half_h)), 1e-4);
  EXPECT_NEAR(p.top, DegToRad(4), 1e-9);
  EXPECT_NEAR(p.axis, DegToRad(4), 1e-9);
}

TEST(RelaxedBound, RelaxedFovIsNotVacuous) {
  const geometry::FovLimits fov = testing::NarrowFov();
  const RelaxedFov exact(fov, PlaneWidening::Uniform(0.0), 0.0, false, 0.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  // With zero radii it is the FOV itself (up to the third-order term dropped:
  // none at r_a = 0).
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    EXPECT_EQ(exact.Contains(p), fov.Contains(p.x(), p.y(), p.z())) << p.transpose();
  }
  // A 2 deg / 2 cm relaxation keeps points 10 deg outside the side planes out.
  const RelaxedFov small(fov, PlaneWidening::Uniform(DegToRad(2)), 0.02, false, 0.0);
  const double outside = std::tan(DegToRad(30.0));  // half angle 20 + 10
  EXPECT_FALSE(small.Contains({2.0, 2.0 * outside, 0.0}));
  EXPECT_TRUE(small.Contains({2.0, 2.0 * std::tan(DegToRad(21.0)), 0.0}));
  EXPECT_FALSE(small.Contains({fov.x_max + 0.2, 0.0, 0.0}));
  EXPECT_FALSE(small.Contains({fov.x_min - 0.05, 0.0, 0.0}));
}

// The soundness property the bound needs: every state lies in some cell whose
// relaxed set contains everything the state's pose sees. (A cut point of the s
// range may belong to only one of the two cells sharing it: the one with its
// base yaw.)
TEST(RelaxedBound, PosesInsideACellSeeOnlyItsRelaxedSet) {
  for (uint64_t seed : {1u, 2u, 3u, 4u}) {
    const geometry::Scene scene = testing::RandomTinyScene(seed);
    const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
    const coverage::RoiSamples& roi = engine.roi();
    StateCellOptions o;
    o.s_step_m = 0.25;
    o.pitch_step_rad = DegToRad(6);
    o.yaw_step_rad = DegToRad(8);
    const auto cells = MakeStateCells(scene, o);
    const geometry::Rail& rail = scene.rails[0];
    std::vector<Bitset> relaxed(cells.size());
    auto relaxed_of = [&](const StateCell* c) -> const Bitset& {
      const size_t i = static_cast<size_t>(c - cells.data());
      if (relaxed[i].size() == 0)
        relaxed[i] =
            RelaxedVisible(roi, engine.fov(), rail.WorldTCamera(c->centre),
                           RailCellWidening(engine.fov(), c->centre.pitch,
                                            c->yaw_bound_rad, c->pitch_bound_rad),
                           c->translation_bound_m);
      return relaxed[i];
    };
    std::mt19937_64 rng(seed);
    size_t seen = 0, relaxed_total = 0, union_total = 0;
    for (size_t ci = 0; ci < cells.size(); ci += 3) {
      const StateCell& c = cells[ci];
      relaxed_total += relaxed_of(&c).Count();
      Bitset seen_union(roi.size());
      for (int i = 0; i < 12; ++i) {
        const geometry::RailState s = RandomState(c, rng, i < 4);
        const Bitset visible = engine.Visible(rail.WorldTCamera(s));
        seen += visible.Count();
        seen_union |= visible;
        bool inside_one = false;
        for (const StateCell* other : CellsOf(cells, s))
          inside_one = inside_one || visible.CountAndNot(relaxed_of(other)) == 0;
        ASSERT_TRUE(inside_one) << "seed " << seed << " cell " << ci << " state s=" << s.s
                                << " pitch=" << s.pitch << " yaw=" << s.yaw_offset;
      }
      union_total += seen_union.Count();
    }
    EXPECT_GT(seen, 0u);
    // Not vacuous: the relaxed sets are not much larger than what 12 sampled
    // poses of their cells actually see (1.4-2.9x on these coarse scenes).
    EXPECT_LT(relaxed_total, 4 * union_total) << "seed " << seed;
  }
}

TEST(RelaxedBound, FacePosesInsideACellSeeOnlyItsRelaxedSet) {
  const geometry::Scene scene = testing::CornerScene();
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  const coverage::FaceElements faces = coverage::MakeFaceElements(roi, DegToRad(10), 1.0);
  const geometry::FovLimits fov = scene.camera.ReducedFov();
  StateCellOptions o;
  o.s_step_m = 0.3;
  const auto cells = MakeStateCells(scene, o);
  const geometry::Rail& rail = scene.rails[0];
  std::mt19937_64 rng(9);
  for (auto test : {coverage::FaceFovTest::kFov3d, coverage::FaceFovTest::kHorizontal}) {
    auto relaxed_of = [&](const StateCell& c) {
      return RelaxedFaceVisible(
          faces, fov, DegToRad(30), rail.WorldTCamera(c.centre),
          RailCellWidening(fov, c.centre.pitch, c.yaw_bound_rad, c.pitch_bound_rad),
          c.yaw_bound_rad, c.translation_bound_m, test);
    };
    size_t seen = 0;
    for (size_t ci = 0; ci < cells.size(); ci += 5) {
      const StateCell& c = cells[ci];
      for (int i = 0; i < 8; ++i) {
        const geometry::RailState s = RandomState(c, rng, i < 3);
        const Bitset v = coverage::FaceVisible(faces, rail.WorldTCamera(s), fov,
                                               DegToRad(30), nullptr, test);
        seen += v.Count();
        bool inside_one = false;
        for (const StateCell* other : CellsOf(cells, s))
          inside_one = inside_one || v.CountAndNot(relaxed_of(*other)) == 0;
        ASSERT_TRUE(inside_one) << "cell " << ci << " s=" << s.s;
      }
    }
    EXPECT_GT(seen, 0u);
  }
}

// Exhaustive minimum over the candidates (subsets of size <= 4).
int Exhaustive(const std::vector<Bitset>& sets, const Bitset& need) {
  const int n = static_cast<int>(sets.size());
  for (int size = 1; size <= 4; ++size) {
    bool found = false;
    std::vector<int> pick;
    std::function<void(int, const Bitset&)> rec = [&](int from, const Bitset& acc) {
      if (found) return;
      if (static_cast<int>(pick.size()) == size) {
        found = need.CountAndNot(acc) == 0;
        return;
      }
      for (int j = from; j < n && !found; ++j) {
        pick.push_back(j);
        rec(j + 1, acc | sets[j]);
        pick.pop_back();
      }
    };
    rec(0, Bitset(need.size()));
    if (found) return size;
  }
  return 99;
}

TEST(RelaxedBound, NeverExceedsAnExhaustiveOptimumOnRandomTinyScenes) {
  int nontrivial = 0;
  for (uint64_t seed = 10; seed < 30; ++seed) {
    const geometry::Scene scene = testing::RandomTinyScene(seed);
    const coverage::CoverageEngine engine = coverage::MakeEngine(scene);
    // Two different grids of ~30 candidates (the second shifted and coarser):
    // the continuous bound must not exceed either grid's exhaustive optimum.
    for (int variant = 0; variant < 2; ++variant) {
      CandidateGridOptions g;
      g.s_step_m = variant == 0 ? 0.7 : 0.9;
      g.pitch_step_rad = variant == 0 ? DegToRad(30) : DegToRad(45);
      g.yaw_step_rad = variant == 0 ? DegToRad(30) : DegToRad(25);
      const auto poses = CandidatePoses(scene, MakeCandidates(scene, g));
      const auto sets = engine.VisibleMany(poses);
      Bitset coverable(engine.roi().size());
      for (const Bitset& s : sets) coverable |= s;
      if (coverable.none()) continue;
      const int opt = Exhaustive(sets, coverable);
      if (opt > 4) continue;
      std::vector<int> demand(coverable.size(), 0);
      for (size_t e : coverable.Indices()) demand[e] = 1;
      ContinuousBoundOptions bo;
      bo.cells.s_step_m = 0.2;
      bo.cells.pitch_step_rad = DegToRad(5);
      bo.cells.yaw_step_rad = DegToRad(5);
      BoundElements be;
      be.roi = &engine.roi();
      const ContinuousBound b =
          ComputeContinuousBound(scene, engine.fov(), be, demand, bo);
      ASSERT_TRUE(b.valid);
      EXPECT_LE(b.bound, opt) << "seed " << seed << " variant " << variant;
      EXPECT_GE(b.bound, 1);
      nontrivial += b.bound >= 2;
    }
  }
  EXPECT_GE(nontrivial, 3);  // the bound says something on several scenes
}

// With per-rail bounds the cells of each rail span exactly its own pitch and
// yaw range: the continuous bound covers every feasible state and no other.
TEST(RelaxedBound, CellsFollowPerRailBounds) {
  const geometry::Scene scene = testing::TwoRailsWithOwnBounds(31, 37, -12, 3);
  StateCellOptions o;
  o.s_step_m = 0.5;
  o.pitch_step_rad = DegToRad(4);
  o.yaw_step_rad = DegToRad(5);
  for (int r = 0; r < 2; ++r) {
    const geometry::StateBounds& b = scene.RailBounds(r);
    double p_lo = INFINITY, p_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
    for (const StateCell& c : MakeStateCells(scene, o)) {
      if (c.rail != r) continue;
      p_lo = std::min(p_lo, c.pitch_lo);
      p_hi = std::max(p_hi, c.pitch_hi);
      y_lo = std::min(y_lo, c.yaw_lo);
      y_hi = std::max(y_hi, c.yaw_hi);
    }
    EXPECT_NEAR(p_lo, b.pitch_min, 1e-12) << r;
    EXPECT_NEAR(p_hi, b.pitch_max, 1e-12) << r;
    EXPECT_NEAR(y_lo, b.yaw_offset_min, 1e-12) << r;
    EXPECT_NEAR(y_hi, b.yaw_offset_max, 1e-12) << r;
  }
}

}  // namespace
}  // namespace vantage::planning
