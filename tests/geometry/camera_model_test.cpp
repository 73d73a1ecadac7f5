#include "vantage/geometry/camera_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "vantage/geometry/units.hpp"

namespace vantage::geometry {
namespace {

CameraModel Kinect() {
  CameraModel k;
  k.hfov_rad = DegToRad(57.0);
  k.vfov_rad = DegToRad(43.0);
  k.min_depth_m = 0.45;
  k.max_depth_m = 4.5;
  k.tolerances = {DegToRad(2.0), DegToRad(1.0), 0.03};
  return k;
}

// Paper 001 eq. 5: 0.49 <= x <= 4.37, |y| <= tan25 x - 0.03, |z| <= tan18 x - 0.03.
// The paper rounds the half angles down to whole degrees and the depths to cm.
TEST(DeriveReducedFov, KinectMatchesPaperEq5WithinRounding) {
  const FovLimits f = Kinect().ReducedFov();
  EXPECT_NEAR(f.x_min, 0.49, 0.005);
  EXPECT_NEAR(f.x_max, 4.37, 0.02);
  const double half_h_deg = RadToDeg(std::atan(f.tan_half_h));
  const double half_v_deg = RadToDeg(std::atan(f.tan_half_v));
  EXPECT_GE(half_h_deg, 25.0);
  EXPECT_LT(half_h_deg, 26.0);
  EXPECT_GE(half_v_deg, 18.0);
  EXPECT_LT(half_v_deg, 19.0);
  EXPECT_DOUBLE_EQ(f.margin_y, 0.03);
  EXPECT_DOUBLE_EQ(f.margin_z, 0.03);
}

TEST(DeriveReducedFov, NoToleranceIsTheFullFov) {
  CameraModel k = Kinect();
  k.tolerances = {};
  const FovLimits r = k.ReducedFov(), f = k.FullFov();
  EXPECT_DOUBLE_EQ(r.x_min, f.x_min);
  EXPECT_DOUBLE_EQ(r.x_max, f.x_max);
  EXPECT_NEAR(r.tan_half_h, f.tan_half_h, 1e-15);
  EXPECT_NEAR(r.tan_half_v, f.tan_half_v, 1e-15);
}

// The paper's reduction is approximated "from maximum error in each dimension":
// a point of the reduced FOV stays inside the full FOV when the camera turns by
// the tolerance about any one axis and shifts by the translation tolerance along
// any one axis. (Combined worst cases can leave it; see docs/scene-format.md.)
TEST(DeriveReducedFov, ReducedPointsStayInsideFullFovUnderEachSingleError) {
  const CameraModel k = Kinect();
  const FovLimits reduced = k.ReducedFov(), full = k.FullFov();
  const double d = k.tolerances.angle_rad, r = k.tolerances.roll_rad,
               t = k.tolerances.translation_m;
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitX()};
  const double angle_limit[3] = {d, d, d + r};
  int tested = 0;
  for (double x = reduced.x_min; x <= reduced.x_max; x += 0.1)
    for (double sy : {-1.0, 1.0})
      for (double sz : {-1.0, 1.0}) {
        // A corner of the reduced cross-section at depth x.
        const Eigen::Vector3d p(x, sy * (reduced.tan_half_h * x - reduced.margin_y),
                                sz * (reduced.tan_half_v * x - reduced.margin_z));
        for (int axis = 0; axis < 3; ++axis)
          for (double sign : {-1.0, 1.0})
            for (int t_axis = 0; t_axis < 3; ++t_axis)
              for (double t_sign : {-1.0, 1.0}) {
                const Eigen::Matrix3d rot =
                    Eigen::AngleAxisd(sign * angle_limit[axis], axes[axis])
                        .toRotationMatrix();
                const Eigen::Vector3d shift = t_sign * t * Eigen::Vector3d::Unit(t_axis);
                const Eigen::Vector3d q = rot.transpose() * (p - shift);
                EXPECT_TRUE(full.Contains(q.x(), q.y(), q.z()))
                    << "x=" << x << " corner " << sy << "," << sz << " axis " << axis;
                ++tested;
              }
      }
  EXPECT_GT(tested, 1000);
}

TEST(CameraModel, ValidateRejectsWideFovAndBadDepth) {
  CameraModel k = Kinect();
  EXPECT_EQ(k.validate(), "");
  k.hfov_rad = DegToRad(180.0);
  EXPECT_NE(k.validate().find("hfov"), std::string::npos);
  k = Kinect();
  k.max_depth_m = 0.2;
  EXPECT_NE(k.validate().find("max depth"), std::string::npos);
}

TEST(FovLimits, ContainsIsClosedOnTheBoundary) {
  FovLimits f;
  f.tan_half_h = 0.5;
  f.tan_half_v = 0.25;
  f.margin_y = 0.0;
  f.margin_z = 0.0;
  EXPECT_TRUE(f.Contains(2.0, 1.0, 0.5));
  EXPECT_FALSE(f.Contains(2.0, 1.0001, 0.0));
  EXPECT_FALSE(f.Contains(0.4, 0.0, 0.0));
  EXPECT_FALSE(f.Contains(4.6, 0.0, 0.0));
}

}  // namespace
}  // namespace vantage::geometry
