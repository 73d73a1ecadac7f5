#include "vantage/coverage/face.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_scenes.hpp"

namespace vantage::coverage {
namespace {

using geometry::DegToRad;
using geometry::kPi;
using geometry::WrapAngle;
using testing::MakeBox;
using testing::PaperReducedFov;
using testing::SeedLab;

// Paper 001 eqs. 6-8, literally, in double. Returns -1 when the element lies
// within `margin` of a decision boundary (FOV planes, the angle limit), else
// 0/1.
int ReferenceSeen(const FaceElements& el, size_t e, const geometry::Pose& pose,
                  const geometry::FovLimits& fov, double max_angle, FaceFovTest test,
                  double margin) {
  const Eigen::Vector2d p = el.xy[el.column(e)];
  const double psi_p = el.psi[el.direction(e)];
  const Eigen::Vector3d o = pose.translation();
  const double psi_c = geometry::YprFromRotation(pose.linear()).yaw;
  const double theta_p =
      WrapAngle(std::atan2(p.y() - o.y(), p.x() - o.x()) - psi_c);  // eq. 6
  bool in_fov;
  if (test == FaceFovTest::kHorizontal) {
    // |theta_p| <= alpha_h (margin_y = 0 here) and the depth range along the axis.
    const double alpha_h = std::atan(fov.tan_half_h);
    const double xh = (p - o.head<2>()).norm() * std::cos(theta_p);
    if (std::abs(std::abs(theta_p) - alpha_h) < margin ||
        std::abs(xh - fov.x_min) < margin || std::abs(xh - fov.x_max) < margin)
      return -1;
    in_fov = std::abs(theta_p) <= alpha_h && xh >= fov.x_min && xh <= fov.x_max;
  } else {
    const Eigen::Vector3d pc =
        pose.linear().transpose() * (Eigen::Vector3d(p.x(), p.y(), el.height_m) - o);
    const double m =
        std::min({std::abs(pc.x() - fov.x_min), std::abs(pc.x() - fov.x_max),
                  std::abs(fov.tan_half_h * pc.x() - fov.margin_y - std::abs(pc.y())),
                  std::abs(fov.tan_half_v * pc.x() - fov.margin_z - std::abs(pc.z()))});
    if (m < margin) return -1;
    in_fov = fov.Contains(pc.x(), pc.y(), pc.z());
  }
  if (!in_fov) return 0;
  const double alpha = WrapAngle(psi_p - psi_c - theta_p - kPi);  // eq. 7
  if (std::abs(std::abs(alpha) - max_angle) < margin) return -1;
  return std::abs(alpha) <= max_angle ? 1 : 0;  // eq. 8
}

TEST(MakeFaceElements, ColumnsAndDirections) {
  const RoiSamples roi = SampleRoi(SeedLab());
  const FaceElements ten = MakeFaceElements(roi, DegToRad(10), 1.6);
  EXPECT_EQ(ten.xy.size(), 31u * 36u);
  EXPECT_EQ(ten.psi.size(), 36u);
  EXPECT_EQ(ten.size(), 31u * 36u * 36u);
  EXPECT_DOUBLE_EQ(ten.height_m, 1.6);
  EXPECT_NEAR(ten.psi[35], DegToRad(350), 1e-12);
  EXPECT_EQ(ten.column(36 * 5 + 7), 5u);
  EXPECT_EQ(ten.direction(36 * 5 + 7), 7u);
  EXPECT_EQ(MakeFaceElements(roi, DegToRad(1), 1.6).psi.size(), 360u);
  EXPECT_EQ(MakeFaceElements(roi, DegToRad(7), 1.6).psi.size(), 52u);  // ceil(51.4)
  // Non-grid samples: distinct float xy.
  const RoiSamples pts = MakeSamples({{1, 2, 0.5}, {1, 2, 1.5}, {2, 2, 0.5}});
  EXPECT_EQ(MakeFaceElements(pts, DegToRad(90), 1.0).xy.size(), 2u);
  EXPECT_THROW(MakeFaceElements(pts, 0.0, 1.0), std::invalid_argument);
}

// The seed lab's ROI is the rectangle [0, 3] x [0, 3.5] on a 0.1 m grid, so a
// goal is over the ROI iff it lies in the rectangle grown by half a step.
TEST(TrackableFaceElements, GoalAheadOfTheFaceStaysOverTheRoi) {
  const RoiSamples roi = SampleRoi(SeedLab());
  const FaceElements el = MakeFaceElements(roi, DegToRad(10), 1.6);
  const Bitset trackable = TrackableFaceElements(el, roi, 1.5);
  size_t checked = 0;
  for (size_t e = 0; e < el.size(); ++e) {
    const Eigen::Vector2d goal =
        el.xy[el.column(e)] + 1.5 * Eigen::Vector2d(std::cos(el.psi[el.direction(e)]),
                                                    std::sin(el.psi[el.direction(e)]));
    const double inside =
        std::min({goal.x() + 0.05, 3.05 - goal.x(), goal.y() + 0.05, 3.55 - goal.y()});
    if (std::abs(inside) < 1e-6) continue;  // on the rounding boundary
    EXPECT_EQ(trackable.Test(e), inside > 0.0) << "element " << e;
    ++checked;
  }
  EXPECT_GT(checked, el.size() * 9 / 10);
  // Facing +x from x = 1.5 the goal is at x = 3.0 (the last column); from 1.6 not.
  const size_t dir0 = 0;
  for (size_t c = 0; c < el.xy.size(); ++c) {
    if (std::abs(el.xy[c].x() - 1.5) < 1e-4) {
      EXPECT_TRUE(trackable.Test(c * el.psi.size() + dir0));
    }
    if (std::abs(el.xy[c].x() - 1.6) < 1e-4) {
      EXPECT_FALSE(trackable.Test(c * el.psi.size() + dir0));
    }
  }
  // Distance 0: every element.
  EXPECT_EQ(TrackableFaceElements(el, roi, 0.0).Count(), el.size());
}

TEST(FaceAngle, IsEquationSeven) {
  // Face at the origin looking +x, camera straight ahead: alpha = 0.
  EXPECT_NEAR(FaceAngle({0, 0}, 0.0, {2, 0}), 0.0, 1e-15);
  // Camera to the face's left (+y): the face must turn +90 deg to look at it.
  EXPECT_NEAR(FaceAngle({0, 0}, 0.0, {0, 2}), DegToRad(-90), 1e-15);
  EXPECT_NEAR(std::abs(FaceAngle({0, 0}, 0.0, {-2, 0})), kPi, 1e-15);
}

class FaceVisibleTest : public ::testing::TestWithParam<FaceFovTest> {};

TEST_P(FaceVisibleTest, MatchesDirectEquations6To8) {
  const FaceFovTest test = GetParam();
  const RoiSamples roi = SampleRoi(SeedLab());
  const FaceElements el = MakeFaceElements(roi, DegToRad(7), 1.6);
  geometry::FovLimits fov = PaperReducedFov();
  if (test == FaceFovTest::kHorizontal)
    fov.margin_y = 0.0;  // the paper's |theta_p| <= alpha
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  size_t seen = 0, skipped = 0;
  for (int c = 0; c < 12; ++c) {
    const Eigen::Vector3d o(-0.2 + 3.4 * u(rng), -0.2 + 3.9 * u(rng), 1.8 + 0.8 * u(rng));
    const geometry::Pose pose = geometry::MakeWorldTCamera(
        o, {DegToRad(-180 + 360 * u(rng)), DegToRad(5 + 25 * u(rng)),
            DegToRad(-2 + 4 * u(rng))});
    const Bitset got = FaceVisible(el, pose, fov, DegToRad(30), nullptr, test);
    ASSERT_EQ(got.size(), el.size());
    for (size_t e = 0; e < el.size(); ++e) {
      const int ref = ReferenceSeen(el, e, pose, fov, DegToRad(30), test, 1e-6);
      if (ref < 0) {
        ++skipped;
        continue;
      }
      ASSERT_EQ(got.Test(e), ref == 1) << "camera " << c << " element " << e;
      seen += ref;
    }
  }
  EXPECT_GT(seen, 2000u);
  EXPECT_LT(skipped, el.size() / 100);
}

INSTANTIATE_TEST_SUITE_P(Modes, FaceVisibleTest,
                         ::testing::Values(FaceFovTest::kFov3d,
                                           FaceFovTest::kHorizontal));

TEST(FaceVisible, ExactAngleLimitIsInclusive) {
  // Camera at (1.5, -0.5) looking +y; face column (1.5, 1.0): the direction to
  // the camera is -90 deg, so psi = 240 and 300 deg give |alpha| = 30 exactly.
  FaceElements el;
  el.xy = {{1.5, 1.0}};
  for (int d = 0; d < 360; ++d) el.psi.push_back(DegToRad(d));
  el.height_m = 2.0;
  const geometry::Pose pose =
      geometry::MakeWorldTCamera({1.5, -0.5, 2.0}, {DegToRad(90), 0, 0});
  const Bitset b = FaceVisible(el, pose, PaperReducedFov(), DegToRad(30));
  EXPECT_EQ(b.Count(), 61u);
  for (int d = 0; d < 360; ++d) EXPECT_EQ(b.Test(d), d >= 240 && d <= 300) << d;
}

TEST(FaceVisible, HorizontalModeIgnoresTheVerticalFov) {
  FaceElements el;
  el.xy = {{1.5, 0.6}};
  el.psi = {DegToRad(270)};  // looking at the camera
  el.height_m = 1.6;
  // Camera 0.9 m above the face, 1.1 m away, level: far outside the vertical FOV.
  const geometry::Pose pose =
      geometry::MakeWorldTCamera({1.5, -0.5, 2.5}, {DegToRad(90), 0, 0});
  EXPECT_EQ(FaceVisible(el, pose, PaperReducedFov(), DegToRad(30)).Count(), 0u);
  EXPECT_EQ(FaceVisible(el, pose, PaperReducedFov(), DegToRad(30), nullptr,
                        FaceFovTest::kHorizontal)
                .Count(),
            1u);
}

TEST(FaceVisible, OcclusionBlocksWholeColumns) {
  const RoiSamples roi = SampleRoi(SeedLab());
  const FaceElements el = MakeFaceElements(roi, DegToRad(10), 1.6);
  geometry::Room room;
  room.boxes.push_back(MakeBox({1.52, 1.23, 1.0}, {0.41, 0.03, 1.5}));  // a screen
  const NaiveRayCaster naive(room.Triangulate());
  const EmbreeRayCaster embree(room.Triangulate());
  const geometry::Pose pose =
      geometry::MakeWorldTCamera({1.5, -0.3, 2.2}, {DegToRad(90), DegToRad(15), 0});
  const Bitset open = FaceVisible(el, pose, PaperReducedFov(), DegToRad(30));
  const Bitset a = FaceVisible(el, pose, PaperReducedFov(), DegToRad(30), &naive);
  const Bitset b = FaceVisible(el, pose, PaperReducedFov(), DegToRad(30), &embree);
  EXPECT_EQ(a, b);
  EXPECT_LT(a.Count(), open.Count());
  EXPECT_EQ(a.CountAndNot(open), 0u);
  // Columns are all-or-nothing lost: per column, either identical or cleared.
  const size_t nd = el.psi.size();
  for (size_t c = 0; c < el.xy.size(); ++c) {
    bool same = true, cleared = true;
    for (size_t d = 0; d < nd; ++d) {
      same &= a.Test(c * nd + d) == open.Test(c * nd + d);
      cleared &= !a.Test(c * nd + d);
    }
    EXPECT_TRUE(same || cleared) << c;
  }
}

}  // namespace
}  // namespace vantage::coverage
