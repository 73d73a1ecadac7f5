#include "vantage/runtime/fusion.hpp"

#include <gtest/gtest.h>

namespace vantage::runtime {
namespace {

TEST(Fusion, ParsesTheCommandLineNames) {
  EXPECT_EQ(ParseFusionMode("paper"), FusionMode::kPaper);
  EXPECT_EQ(ParseFusionMode("kalman"), FusionMode::kKalman);
  EXPECT_FALSE(ParseFusionMode("Kalman"));
  EXPECT_FALSE(ParseFusionMode(""));
  EXPECT_EQ(ToString(FusionMode::kPaper), "paper");
  EXPECT_EQ(*ParseFusionMode(ToString(FusionMode::kKalman)), FusionMode::kKalman);
  EXPECT_EQ(FusionOptions{}.mode, FusionMode::kKalman);  // the default
}

TEST(Fusion, ValidatesOnlyTheSelectedMode) {
  FusionOptions o;
  o.paper.group_distance_m = -1.0;
  EXPECT_EQ(o.validate(), "");  // kalman selected
  o.mode = FusionMode::kPaper;
  EXPECT_NE(o.validate().find("paper: group_distance_m"), std::string::npos);
}

// The two fusers differ observably: the paper's blends a new head 3:1 into the
// track, the Kalman filter weighs it by its covariance.
TEST(Fusion, FactoryBuildsTheSelectedFuser) {
  const std::vector<Detection> a = {
      {0, 0.0, ObjectKind::kPerson, {1.0, 0.0, 1.6}, 0.0, 2.0}};
  const std::vector<Detection> b = {
      {0, 0.1, ObjectKind::kPerson, {1.2, 0.0, 1.6}, 0.0, 2.0}};
  FusionOptions o;
  o.mode = FusionMode::kPaper;
  std::unique_ptr<Fuser> paper = MakeFuser(o);
  paper->Update(a, 0.0);
  EXPECT_NEAR(paper->Update(b, 0.1)[0].position_world.x(), 1.05, 1e-12);
  o.mode = FusionMode::kKalman;
  std::unique_ptr<Fuser> kalman = MakeFuser(o);
  kalman->Update(a, 0.0);
  const double x = kalman->Update(b, 0.1)[0].position_world.x();
  EXPECT_GT(x, 1.05);
  EXPECT_LT(x, 1.2 + 1e-9);
}

}  // namespace
}  // namespace vantage::runtime
