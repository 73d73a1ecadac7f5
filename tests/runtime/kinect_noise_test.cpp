#include <gtest/gtest.h>

#include <cmath>

#include "vantage/runtime/depth_camera_sim.hpp"

namespace vantage::runtime {
namespace {

RenderedView Constant(int w, int h, float z) {
  RenderedView v;
  v.depth = DepthImage(w, h, z);
  v.cos_incidence.assign(static_cast<size_t>(w) * h, 1.0f);
  return v;
}

struct Stats {
  double mean = 0, std = 0;
  int valid = 0;
};

Stats Measure(const DepthImage& img, int u0 = 0, int u1 = -1) {
  if (u1 < 0) u1 = img.width;
  Stats s;
  double sum = 0, sum2 = 0;
  for (int v = 0; v < img.height; ++v) {
    for (int u = u0; u < u1; ++u) {
      const double z = img.at(u, v);
      if (z <= 0) continue;
      sum += z;
      sum2 += z * z;
      ++s.valid;
    }
  }
  s.mean = sum / s.valid;
  s.std = std::sqrt(sum2 / s.valid - s.mean * s.mean);
  return s;
}

// The model from first principles: Kinect v1, f = 580 px, b = 0.075 m, disparity
// in 1/8 px steps; axial noise of one step in disparity plus 1.5 mm; rounding
// adds step^2 / 12 of variance (Sheppard) while the noise is at least ~one step.
double ExpectedStd(double z) {
  const double per_px = z * z / (580.0 * 0.075);  // m of depth per px of disparity
  const double sigma = 1.5e-3 + 0.125 * per_px;
  const double step = 0.125 * per_px;
  return std::sqrt(sigma * sigma + step * step / 12.0);
}

TEST(KinectNoise, ModelCoefficientsFollowFromTheDisparityQuantisation) {
  const KinectNoiseOptions noise;
  EXPECT_NEAR(noise.QuantisationStep(1.0), 0.125 / 43.5, 1e-12);  // 2.87e-3 m
  EXPECT_NEAR(noise.QuantisationStep(2.0), 0.0115, 1e-4);
  EXPECT_NEAR(noise.QuantisationStep(4.0), 0.0460, 1e-4);
  EXPECT_NEAR(noise.AxialSigma(2.0), 1.5e-3 + 4 * 2.874e-3, 1e-5);
}

class NoiseAtDepth : public ::testing::TestWithParam<double> {};

TEST_P(NoiseAtDepth, MeanIsUnbiasedAndStdMatchesTheModel) {
  const double z = GetParam();
  const KinectNoiseOptions noise;
  // 320 x 240 = 76 800 samples: std of the std estimate ~0.3 %.
  const DepthImage img =
      ApplyKinectNoise(Constant(320, 240, static_cast<float>(z)), noise, 0.45, 4.5, 7);
  const Stats s = Measure(img);
  // No edges, no grazing; 4.5 m is 10 sigma beyond 4 m: every pixel is valid.
  EXPECT_EQ(s.valid, 320 * 240);
  // Bias of rounding 1/d: < 1e-4 m at 4 m.
  EXPECT_NEAR(s.mean, z, 4.0 * ExpectedStd(z) / std::sqrt(s.valid) + 2e-4);
  EXPECT_NEAR(s.std, ExpectedStd(z), 0.03 * ExpectedStd(z));  // 4.9 cm at 4 m
}

INSTANTIATE_TEST_SUITE_P(Depths, NoiseAtDepth, ::testing::Values(1.0, 2.0, 3.0, 4.0));

TEST(KinectNoise, DepthsComeInDisparitySteps) {
  const KinectNoiseOptions noise;
  const DepthImage img = ApplyKinectNoise(Constant(64, 48, 2.5f), noise, 0.45, 4.5, 1);
  for (float z : img.depth) {
    ASSERT_GT(z, 0.0f);
    const double steps = 580.0 * 0.075 / z / 0.125;
    EXPECT_NEAR(steps, std::round(steps), 2e-3);  // float rounding of z only
  }
}

TEST(KinectNoise, SameKeySameNoiseOtherKeyOtherNoise) {
  KinectNoiseOptions noise;
  const RenderedView ideal = Constant(64, 48, 2.0f);
  const DepthImage a = ApplyKinectNoise(ideal, noise, 0.45, 4.5, 11);
  const DepthImage b = ApplyKinectNoise(ideal, noise, 0.45, 4.5, 11);
  const DepthImage c = ApplyKinectNoise(ideal, noise, 0.45, 4.5, 12);
  noise.seed = 2;
  const DepthImage d = ApplyKinectNoise(ideal, noise, 0.45, 4.5, 11);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_NE(a.depth, c.depth);
  EXPECT_NE(a.depth, d.depth);
}

TEST(KinectNoise, OutOfRangeAndGrazingPixelsAreMissing) {
  RenderedView ideal = Constant(4, 1, 2.0f);
  ideal.depth.at(0, 0) = 0.3f;    // too near
  ideal.depth.at(1, 0) = 6.0f;    // too far
  ideal.cos_incidence[2] = 0.1f;  // 84 deg from the normal
  ideal.cos_incidence[3] = 0.2f;  // 78 deg: still measured
  KinectNoiseOptions noise;
  noise.near_edge_drop_probability = 0.0;  // the range jumps are edges too
  const DepthImage img = ApplyKinectNoise(ideal, noise, 0.45, 4.5, 0);
  EXPECT_EQ(img.at(0, 0), 0.0f);
  EXPECT_EQ(img.at(1, 0), 0.0f);
  EXPECT_EQ(img.at(2, 0), 0.0f);
  EXPECT_NEAR(img.at(3, 0), 2.0f, 0.1f);
  // Without noise only the range applies.
  noise.enabled = false;
  const DepthImage ideal_out = ApplyKinectNoise(ideal, noise, 0.45, 4.5, 0);
  EXPECT_EQ(ideal_out.at(0, 0), 0.0f);
  EXPECT_EQ(ideal_out.at(1, 0), 0.0f);
  EXPECT_EQ(ideal_out.at(2, 0), 2.0f);
  EXPECT_EQ(ideal_out.at(3, 0), 2.0f);
}

TEST(KinectNoise, EdgesLoseTheShadowSideAndSomeRimPixels) {
  // Left half an object at 1.5 m, right half a wall at 3 m.
  const int w = 64, h = 200;
  RenderedView ideal = Constant(w, h, 3.0f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w / 2; ++u) ideal.depth.at(u, v) = 1.5f;
  const KinectNoiseOptions noise;  // radius 1 px, rim drop 25 %
  const DepthImage img = ApplyKinectNoise(ideal, noise, 0.45, 4.5, 5);
  int rim_dropped = 0;
  for (int v = 0; v < h; ++v) {
    EXPECT_EQ(img.at(w / 2, v), 0.0f) << v;      // shadow side: always missing
    EXPECT_GT(img.at(w / 2 + 1, v), 2.5f) << v;  // 2 px away: measured
    EXPECT_GT(img.at(w / 2 - 2, v), 1.0f) << v;  // rim side, 2 px away: measured
    rim_dropped += img.at(w / 2 - 1, v) == 0.0f;
  }
  EXPECT_GT(rim_dropped, 0.25 * h - 4 * std::sqrt(0.25 * 0.75 * h));
  EXPECT_LT(rim_dropped, 0.25 * h + 4 * std::sqrt(0.25 * 0.75 * h));
  // A wider radius widens the shadow.
  KinectNoiseOptions wide = noise;
  wide.edge_radius_px = 3;
  const DepthImage img3 = ApplyKinectNoise(ideal, wide, 0.45, 4.5, 5);
  for (int v = 3; v < h - 3; ++v)
    for (int u = w / 2; u < w / 2 + 3; ++u) EXPECT_EQ(img3.at(u, v), 0.0f);
}

TEST(KinectNoise, GentleSlopesAreNoEdges) {
  // A plane whose depth grows 5 mm per pixel (a floor seen obliquely).
  const int w = 64, h = 16;
  RenderedView ideal = Constant(w, h, 1.0f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) ideal.depth.at(u, v) = 1.0f + 0.005f * u;
  KinectNoiseOptions noise;
  noise.near_edge_drop_probability = 1.0;  // any edge would show
  const DepthImage img = ApplyKinectNoise(ideal, noise, 0.45, 4.5, 5);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) EXPECT_GT(img.at(u, v), 0.0f) << u << "," << v;
}

TEST(KinectNoise, RandomDropoutRate) {
  KinectNoiseOptions noise;
  noise.random_drop_probability = 0.1;
  const DepthImage img = ApplyKinectNoise(Constant(200, 100, 2.0f), noise, 0.45, 4.5, 9);
  const int valid = Measure(img).valid;
  EXPECT_NEAR(20000 - valid, 2000, 4 * std::sqrt(20000 * 0.09));
}

TEST(KinectNoise, ValidateNamesTheField) {
  EXPECT_EQ(KinectNoiseOptions{}.validate(), "");
  KinectNoiseOptions n;
  n.baseline_m = 0;
  EXPECT_NE(n.validate().find("baseline_m"), std::string::npos);
  n = {};
  n.near_edge_drop_probability = 1.5;
  EXPECT_NE(n.validate().find("near_edge_drop_probability"), std::string::npos);
}

}  // namespace
}  // namespace vantage::runtime
