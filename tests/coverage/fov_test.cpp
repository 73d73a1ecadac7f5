#include "vantage/coverage/fov.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "test_scenes.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/roi.hpp"

namespace vantage::coverage {
namespace {

using geometry::DegToRad;
using testing::PaperReducedFov;
using testing::RandomPose;
using testing::SeedLab;

// Minimum |plane function| of p_camera (distance-like margin to the boundary).
double BoundaryMargin(const geometry::FovLimits& f, const Eigen::Vector3d& p) {
  return std::min({std::abs(p.x() - f.x_min), std::abs(f.x_max - p.x()),
                   std::abs((f.tan_half_h * p.x() - f.margin_y) - std::abs(p.y())),
                   std::abs((f.tan_half_v * p.x() - f.margin_z) - std::abs(p.z()))});
}

Bitset ScalarReference(const RoiSamples& roi, const geometry::FovLimits& fov,
                       const geometry::Pose& pose) {
  const FovCoeffs k = MakeFovCoeffs(fov, pose);
  Bitset b(roi.size());
  for (size_t i = 0; i < roi.size(); ++i)
    b.Set(i, FovInsideFloat(k, roi.x[i], roi.y[i], roi.z[i]));
  return b;
}

CoverageEngine EngineWith(const RoiSamples& roi, const geometry::FovLimits& fov,
                          FovKernel kernel, int threads = 1) {
  CoverageOptions o;
  o.kernel = kernel;
  o.threads = threads;
  return CoverageEngine(roi, fov, nullptr, o);
}

TEST(FovKernels, ScalarIsAlwaysAvailableAndAutoResolves) {
  const auto kernels = AvailableFovKernels();
  ASSERT_FALSE(kernels.empty());
  EXPECT_EQ(kernels.front(), FovKernel::kScalar);
  EXPECT_NE(std::find(kernels.begin(), kernels.end(), BestFovKernel()), kernels.end());
}

TEST(FovKernels, EveryKernelEqualsTheScalarReferenceOnRandomPoses) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 5.0);
  std::vector<Eigen::Vector3d> pts(3001);  // not a multiple of 64
  for (auto& p : pts) p = {u(rng), u(rng), 0.6 * u(rng)};
  const RoiSamples roi = MakeSamples(pts);
  const auto fov = PaperReducedFov();
  size_t total_inside = 0;
  for (int c = 0; c < 100; ++c) {
    const geometry::Pose pose = RandomPose(rng);
    const Bitset ref = ScalarReference(roi, fov, pose);
    total_inside += ref.Count();
    for (FovKernel k : AvailableFovKernels())
      ASSERT_EQ(EngineWith(roi, fov, k).FovMask(pose), ref)
          << FovKernelName(k) << " pose " << c;
  }
  EXPECT_GT(total_inside, 1000u);  // the test sees both outcomes
}

// Axis-aligned and 45-degree cameras at grid positions put thousands of seed-lab
// points exactly on FOV planes (tan = 1 and 0.5, margins on the grid). Every
// kernel, every thread count and the double test with the same inward
// tolerance must decide them identically: on-plane points are outside.
TEST(FovKernels, SeedLabPointsOnFovPlanesDecidedIdentically) {
  const RoiSamples roi = SampleRoi(SeedLab());
  geometry::FovLimits fov;
  fov.x_min = 0.5;
  fov.x_max = 3.0;
  fov.tan_half_h = 1.0;
  fov.tan_half_v = 0.5;
  for (double margin : {0.0, 0.1}) {
    fov.margin_y = margin;
    fov.margin_z = margin;
    std::vector<geometry::Pose> poses;
    for (double yaw_deg : {0.0, 90.0, 180.0, -90.0, 45.0, 135.0, -45.0})
      for (const Eigen::Vector3d& o :
           {Eigen::Vector3d(1.5, -0.5, 1.6), Eigen::Vector3d(-0.5, 1.7, 2.0),
            Eigen::Vector3d(3.5, 2.0, 1.2), Eigen::Vector3d(1.0, 4.0, 0.7),
            Eigen::Vector3d(0.0, 0.0, 2.5), Eigen::Vector3d(1.5, 1.8, 1.6)})
        poses.push_back(geometry::MakeWorldTCamera(o, {DegToRad(yaw_deg), 0.0, 0.0}));
    size_t on_plane = 0, inside = 0;
    std::vector<Bitset> reference;
    for (const auto& pose : poses) {
      Bitset exact(roi.size());
      for (size_t i = 0; i < roi.size(); ++i) {
        const Eigen::Vector3d p = roi.origin + 0.1 * roi.ijk[i].cast<double>();
        const Eigen::Vector3d pc = pose.linear().transpose() * (p - pose.translation());
        if (BoundaryMargin(fov, pc) < 1e-9) ++on_plane;
        exact.Set(i, FovInsideExact(fov, pc));
      }
      inside += exact.Count();
      ASSERT_EQ(ScalarReference(roi, fov, pose), exact);
      for (FovKernel k : AvailableFovKernels())
        ASSERT_EQ(EngineWith(roi, fov, k).FovMask(pose), exact) << FovKernelName(k);
      reference.push_back(std::move(exact));
    }
    EXPECT_GT(on_plane, 5000u) << "the poses must put grid points on planes";
    EXPECT_GT(inside, 10000u);
    for (int threads : {1, 2})
      EXPECT_EQ(EngineWith(roi, fov, FovKernel::kAuto, threads).VisibleMany(poses),
                reference);
  }
}

TEST(FovInsideExact, ZeroToleranceIsFovLimitsContains) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  const auto fov = PaperReducedFov();
  size_t in = 0, in_tol = 0;
  for (int i = 0; i < 200000; ++i) {
    const Eigen::Vector3d p(std::abs(u(rng)), u(rng), 0.5 * u(rng));
    ASSERT_EQ(FovInsideExact(fov, p, 0.0), fov.Contains(p.x(), p.y(), p.z()));
    in += fov.Contains(p.x(), p.y(), p.z());
    if (BoundaryMargin(fov, p) > 1e-4) {
      ASSERT_EQ(FovInsideExact(fov, p), fov.Contains(p.x(), p.y(), p.z()));
      ++in_tol;
    }
  }
  EXPECT_GT(in, 1000u);
  EXPECT_GT(in_tol, 190000u);
}

TEST(FovInsideFloat, MatchesDoubleContainsAwayFromTheBoundary) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 4.5);
  const auto fov = PaperReducedFov();
  size_t checked = 0, inside = 0;
  for (int c = 0; c < 200; ++c) {
    const geometry::Pose pose = RandomPose(rng);
    const FovCoeffs k = MakeFovCoeffs(fov, pose);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p(u(rng), u(rng), 0.7 * u(rng));
      const Eigen::Vector3d pc = pose.linear().transpose() * (p - pose.translation());
      if (BoundaryMargin(fov, pc) < 1e-4) continue;
      const bool expect = fov.Contains(pc.x(), pc.y(), pc.z());
      ASSERT_EQ(FovInsideFloat(k, static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z())),
                expect);
      ++checked;
      inside += expect;
    }
  }
  EXPECT_GT(checked, 390000u);
  EXPECT_GT(inside, 5000u);
}

TEST(FovInsideFloat, PointsOnAPlaneAreOutsideJustInsideAreIn) {
  geometry::FovLimits fov;
  fov.x_min = 0.5;
  fov.x_max = 4.0;
  fov.tan_half_h = 0.5;
  fov.tan_half_v = 0.25;
  const FovCoeffs k = MakeFovCoeffs(fov, geometry::Pose::Identity());
  EXPECT_TRUE(fov.Contains(0.5, 0.0, 0.0));
  EXPECT_FALSE(FovInsideFloat(k, 0.5f, 0.0f, 0.0f));     // on the near plane
  EXPECT_TRUE(FovInsideFloat(k, 0.50003f, 0.0f, 0.0f));  // 3e-5 inside
  EXPECT_FALSE(FovInsideFloat(k, 4.0f, 0.0f, 0.0f));     // far plane
  EXPECT_FALSE(FovInsideFloat(k, 2.0f, 1.0f, 0.0f));     // |y| = 0.5 x
  EXPECT_FALSE(FovInsideFloat(k, 2.0f, -1.0f, 0.0f));
  EXPECT_TRUE(FovInsideFloat(k, 2.0f, 0.9999f, 0.0f));
  EXPECT_FALSE(FovInsideFloat(k, 2.0f, 0.0f, 0.5f));  // |z| = 0.25 x
  EXPECT_TRUE(FovInsideFloat(k, 2.0f, 0.0f, -0.4999f));
  // Body frame: x forward, y left, z up; yaw 90 deg looks along world +y.
  const FovCoeffs yawed =
      MakeFovCoeffs(fov, geometry::MakeWorldTCamera({1, 1, 1}, {DegToRad(90), 0, 0}));
  EXPECT_TRUE(FovInsideFloat(yawed, 1.0f, 3.0f, 1.0f));
  EXPECT_FALSE(FovInsideFloat(yawed, 3.0f, 1.0f, 1.0f));
  // Positive pitch looks down.
  const FovCoeffs down =
      MakeFovCoeffs(fov, geometry::MakeWorldTCamera({0, 0, 2}, {0, DegToRad(45), 0}));
  EXPECT_TRUE(FovInsideFloat(down, 1.0f, 0.0f, 1.0f));
  EXPECT_FALSE(FovInsideFloat(down, 1.0f, 0.0f, 3.0f));
}

}  // namespace
}  // namespace vantage::coverage
