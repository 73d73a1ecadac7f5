#include "vantage/runtime/follow_me.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace vantage::runtime {
namespace {

Skeleton Standing(double right_lift, double left_lift) {
  Skeleton s;
  s[Joint::kRightHip] = {0.0, -0.14, 1.0};
  s[Joint::kLeftHip] = {0.0, 0.14, 1.0};
  s[Joint::kRightHand] = {0.0, -0.3, 1.0 + right_lift};
  s[Joint::kLeftHand] = {0.0, 0.3, 1.0 + left_lift};
  return s;
}

TEST(GestureRecogniser, HalfAMetreAboveTheHipIsTheThreshold) {
  const GestureRecogniser g;
  EXPECT_EQ(g.Classify(Standing(-0.1, -0.1)), Gesture::kNone);
  EXPECT_EQ(g.Classify(Standing(0.49, -0.1)), Gesture::kNone);
  EXPECT_EQ(g.Classify(Standing(0.5, -0.1)), Gesture::kTakePicture);  // >= 50 cm
  EXPECT_EQ(g.Classify(Standing(-0.1, 0.5)), Gesture::kLand);
  EXPECT_EQ(g.Classify(Standing(1.0, 1.0)), Gesture::kLand);  // land wins
  // Relative to the same side's hip: a low right hip does not help the left hand.
  Skeleton s = Standing(-0.1, 0.45);
  s[Joint::kRightHip].z() = 0.5;
  EXPECT_EQ(g.Classify(s), Gesture::kNone);
}

TEST(GestureRecogniser, FiresOncePerRaiseAfterHoldFrames) {
  GestureOptions o;
  o.hold_frames = 3;
  GestureRecogniser g(o);
  EXPECT_FALSE(g.Update(Standing(0.8, 0.0)));
  EXPECT_FALSE(g.Update(Standing(0.8, 0.0)));
  EXPECT_EQ(g.Update(Standing(0.8, 0.0)), Gesture::kTakePicture);
  for (int i = 0; i < 10; ++i)
    EXPECT_FALSE(g.Update(Standing(0.8, 0.0)));  // held: no repeat
  EXPECT_FALSE(g.Update(Standing(0.0, 0.0)));    // lowered
  EXPECT_FALSE(g.Update(Standing(0.8, 0.0)));
  EXPECT_FALSE(g.Update(Standing(0.8, 0.0)));
  EXPECT_EQ(g.Update(Standing(0.8, 0.0)), Gesture::kTakePicture);  // raised again
  // A flicker shorter than hold_frames does not fire.
  g.Reset();
  EXPECT_FALSE(g.Update(Standing(0.0, 0.8)));
  EXPECT_FALSE(g.Update(Standing(0.0, 0.0)));
  EXPECT_FALSE(g.Update(Standing(0.0, 0.8)));
  EXPECT_FALSE(g.Update(Standing(0.0, 0.8)));
  EXPECT_EQ(g.Update(Standing(0.0, 0.8)), Gesture::kLand);
}

TEST(GestureRecogniser, NamesAndValidate) {
  EXPECT_EQ(ToString(Gesture::kTakePicture), "take-picture");
  EXPECT_EQ(GestureOptions{}.validate(), "");
  GestureOptions o;
  o.hold_frames = 0;
  EXPECT_NE(o.validate(), "");
}

TEST(GestureRecogniser, ValidateMessages) {
  GestureOptions o;
  o.hold_frames = 0;
  o.hand_above_hip_m = INFINITY;
  EXPECT_EQ(
      o.validate(),
      "hand_above_hip_m must be finite (got inf); hold_frames must be >= 1 (got 0)");
}

TEST(OffsetFollower, KeepsTheOffsetCapturedAtStart) {
  OffsetFollower f;
  EXPECT_FALSE(f.active());
  f.Start({1.0, 2.0, 1.2}, {3.0, 2.0, 1.5});  // quadrotor 2 m along +x, 0.3 m up
  ASSERT_TRUE(f.active());
  EXPECT_TRUE(f.offset()->isApprox(Eigen::Vector3d(-2.0, 0.0, -0.3)));
  // The person walks 1 m along y: the waypoint moves with them.
  EXPECT_TRUE(f.Waypoint({1.0, 3.0, 1.2}).isApprox(Eigen::Vector3d(3.0, 3.0, 1.5)));
  f.Stop();
  EXPECT_FALSE(f.active());
}

}  // namespace
}  // namespace vantage::runtime
