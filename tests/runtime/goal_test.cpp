#include "vantage/runtime/goal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vantage::runtime {
namespace {

using geometry::DegToRad;
using geometry::kPi;

TEST(GoalPlanner, OneAndAHalfMetresInFrontAndSixtyCentimetresAbove) {
  const GoalPlanner planner;
  const FlatPose g = planner.Goal({1.0, 2.0, 1.6}, 0.5 * kPi);  // looking along +y
  EXPECT_NEAR(g.position_world.x(), 1.0, 1e-12);
  EXPECT_NEAR(g.position_world.y(), 3.5, 1e-12);
  EXPECT_NEAR(g.position_world.z(), 2.2, 1e-12);
  EXPECT_NEAR(g.yaw, -0.5 * kPi, 1e-12);  // quadrotor looks back along -y
}

TEST(GoalPlanner, YawFacesTheHeadForAnyDirection) {
  const GoalPlanner planner;
  const Eigen::Vector3d head(0.3, -0.2, 1.7);
  for (double yaw = -3.0; yaw <= 3.0; yaw += 0.25) {
    const FlatPose g = planner.Goal(head, yaw);
    const Eigen::Vector3d to_head = head - g.position_world;
    EXPECT_NEAR(std::hypot(to_head.x(), to_head.y()), 1.5, 1e-12);
    EXPECT_NEAR(to_head.z(), -0.6, 1e-12);
    // The goal's x axis points at the head.
    EXPECT_NEAR(std::cos(g.yaw) * to_head.x() + std::sin(g.yaw) * to_head.y(), 1.5,
                1e-12);
  }
}

FlatPose At(double x, double yaw = 0.0) { return FlatPose{{x, 0.0, 1.0}, yaw}; }

TEST(GoalThreshold, NoGoalUntilOneSecondOfAveraging) {
  GoalThreshold th;
  // 30 Hz samples alternating 0.9 / 1.1: the 1 s average is 1.0.
  for (int i = 0; i < 30; ++i) {
    EXPECT_FALSE(th.Update(At(i % 2 ? 1.1 : 0.9), i / 30.0)) << i;
    EXPECT_EQ(th.phase(), GoalThreshold::Phase::kAveraging);
  }
  const auto g = th.Update(At(1.0), 1.0);  // t - t0 = 1 s: the window closes
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->position_world.x(), 1.0, 1e-12);  // (15 * 0.9 + 15 * 1.1 + 1.0) / 31
  EXPECT_EQ(th.phase(), GoalThreshold::Phase::kHolding);
}

TEST(GoalThreshold, HoldsWhileInsideTheThresholds) {
  GoalThreshold th;
  for (int i = 0; i <= 30; ++i) th.Update(At(1.0, 0.0), i / 30.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> dx(-0.14, 0.14),
      dyaw(-DegToRad(14.0), DegToRad(14.0));
  for (int i = 31; i < 300; ++i) {
    const auto g = th.Update(At(1.0 + dx(rng), dyaw(rng)), i / 30.0);
    ASSERT_TRUE(g);
    EXPECT_DOUBLE_EQ(g->position_world.x(), 1.0);
    EXPECT_DOUBLE_EQ(g->yaw, 0.0);
  }
}

TEST(GoalThreshold, ReGoalsAfterOneSecondOfConsecutiveBreaksThenReAverages) {
  GoalThreshold th;
  for (int i = 0; i <= 30; ++i) th.Update(At(1.0), i / 30.0);  // fixed at 1.0 at t = 1
  // From frame 60 (t = 2 s) the goal is 0.3 m away (the person moved).
  for (int i = 31; i < 60; ++i) th.Update(At(1.0), i / 30.0);
  for (int i = 60; i < 90; ++i) {  // 2.0 .. 2.967 s: breaks, but < 1 s of them
    EXPECT_DOUBLE_EQ(th.Update(At(1.3), i / 30.0)->position_world.x(), 1.0) << i;
    EXPECT_EQ(th.phase(), GoalThreshold::Phase::kHolding) << i;
  }
  // t = 3.0: 1 s of consecutive breaks: averaging restarts, old goal still held.
  EXPECT_DOUBLE_EQ(th.Update(At(1.3), 3.0)->position_world.x(), 1.0);
  EXPECT_EQ(th.phase(), GoalThreshold::Phase::kAveraging);
  for (int i = 91; i < 120; ++i)
    EXPECT_DOUBLE_EQ(th.Update(At(1.3), i / 30.0)->position_world.x(), 1.0);
  // t = 4.0: the new average is done.
  EXPECT_NEAR(th.Update(At(1.3), 4.0)->position_world.x(), 1.3, 1e-12);
  EXPECT_EQ(th.phase(), GoalThreshold::Phase::kHolding);
}

TEST(GoalThreshold, OneSampleBackInsideResetsTheBreakStreak) {
  GoalThreshold th;
  for (int i = 0; i <= 30; ++i) th.Update(At(1.0), i / 30.0);
  double t = 31 / 30.0;
  for (int i = 0; i < 25; ++i, t += 1 / 30.0) th.Update(At(1.3), t);
  th.Update(At(1.05), t);  // inside: streak broken
  t += 1 / 30.0;
  for (int i = 0; i < 25; ++i, t += 1 / 30.0) {
    th.Update(At(1.3), t);
    EXPECT_EQ(th.phase(), GoalThreshold::Phase::kHolding);
  }
}

TEST(GoalThreshold, YawBreakAloneTriggers) {
  GoalThreshold th;
  for (int i = 0; i <= 30; ++i) th.Update(At(1.0, kPi - 0.05), i / 30.0);
  // Across the +-pi cut, 0.1 rad away: inside.
  th.Update(At(1.0, -kPi + 0.05), 1.1);
  th.Update(At(1.0, -kPi + 0.05), 2.2);
  EXPECT_EQ(th.phase(), GoalThreshold::Phase::kHolding);
  // 16 deg: a break; 1 s of them re-goals.
  const double yaw = kPi - 0.05 + DegToRad(16.0);
  th.Update(At(1.0, yaw), 3.0);
  th.Update(At(1.0, yaw), 4.0);
  EXPECT_EQ(th.phase(), GoalThreshold::Phase::kAveraging);
}

TEST(GoalLowPass, MatchesEquationNine) {
  GoalLowPass lp;  // w = 0.98
  const FlatPose q0{{0.0, 0.0, 0.0}, 0.0};
  const FlatPose f{{1.0, -2.0, 0.5}, 0.4};
  lp.Update(q0);
  FlatPose q;
  for (int n = 1; n <= 50; ++n) {
    q = lp.Update(f);
    // Closed form of q[n] = w q[n-1] + (1 - w) f from q[0]: f + w^n (q0 - f).
    const double wn = std::pow(0.98, n);
    EXPECT_NEAR(q.position_world.x(), 1.0 - wn, 1e-12);
    EXPECT_NEAR(q.position_world.y(), -2.0 * (1.0 - wn), 1e-12);
    EXPECT_NEAR(q.yaw, 0.4 * (1.0 - wn), 1e-12);
  }
}

TEST(GoalLowPass, FirstCallPassesThroughAndYawTakesTheShortWay) {
  GoalLowPass lp(GoalLowPassOptions{0.5});
  EXPECT_DOUBLE_EQ(lp.Update(At(2.0, kPi - 0.1)).position_world.x(), 2.0);
  const FlatPose q = lp.Update(At(2.0, -kPi + 0.1));
  EXPECT_NEAR(std::abs(q.yaw), kPi, 1e-12);  // halfway across the cut, not through 0
}

TEST(GoalLowPass, WeightForRateKeepsTheTimeConstant) {
  const double w100 = GoalLowPass::WeightForRate(0.98, 30.0, 100.0);
  // One second at each rate decays by the same factor.
  EXPECT_NEAR(std::pow(w100, 100.0), std::pow(0.98, 30.0), 1e-12);
}

TEST(GoalOptions, Validate) {
  EXPECT_EQ(GoalPlannerOptions{}.validate(), "");
  EXPECT_EQ(GoalThresholdOptions{}.validate(), "");
  EXPECT_EQ(GoalLowPassOptions{}.validate(), "");
  EXPECT_NE(GoalLowPassOptions{1.5}.validate(), "");
  GoalThresholdOptions o;
  o.averaging_s = 0.0;
  EXPECT_NE(o.validate().find("averaging_s"), std::string::npos);
}

TEST(GoalOptions, ValidateNamesTheRangeAndJoinsProblems) {
  GoalThresholdOptions o;
  o.yaw_threshold_rad = kPi;  // closed end
  o.averaging_s = INFINITY;   // "> 0" has no upper end
  o.position_threshold_m = INFINITY;
  EXPECT_EQ(o.validate(), "");
  o.yaw_threshold_rad = 4.0;
  o.break_duration_s = -1.0;
  EXPECT_EQ(o.validate(),
            "yaw_threshold_rad must be in [0, pi] (got 4); break_duration_s must be >= 0 "
            "(got -1)");
  o = {};
  o.averaging_s = NAN;
  EXPECT_EQ(o.validate(), "averaging_s must be > 0 (got nan)");
  EXPECT_EQ(GoalLowPassOptions{1.5}.validate(), "weight must be in [0, 1] (got 1.5)");
  EXPECT_EQ(GoalLowPassOptions{1.0}.validate(), "");
  GoalPlannerOptions p;
  p.distance_m = INFINITY;  // unlike the thresholds, must be finite
  p.height_m = NAN;
  EXPECT_EQ(p.validate(),
            "distance_m must be >= 0 (got inf); height_m must be finite (got nan)");
}

}  // namespace
}  // namespace vantage::runtime
