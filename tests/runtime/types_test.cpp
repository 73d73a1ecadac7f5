#include "vantage/runtime/types.hpp"

#include <gtest/gtest.h>

#include "vantage/runtime/sensor.hpp"

namespace vantage::runtime {
namespace {

TEST(Types, Names) {
  EXPECT_EQ(ToString(ObjectKind::kPerson), "person");
  EXPECT_EQ(ToString(ObjectKind::kQuadrotor), "quadrotor");
  EXPECT_EQ(ToString(TrackState::kTentative), "tentative");
  EXPECT_EQ(ToString(TrackState::kConfirmed), "confirmed");
  EXPECT_EQ(ToString(TrackState::kDeleted), "deleted");
}

TEST(Types, DepthImageIsRowMajor) {
  DepthImage img(4, 3);
  EXPECT_EQ(img.depth.size(), 12u);
  img.at(3, 1) = 2.5f;
  EXPECT_FLOAT_EQ(img.depth[1 * 4 + 3], 2.5f);
  EXPECT_TRUE(img.Contains(3, 2));
  EXPECT_FALSE(img.Contains(4, 0));
  EXPECT_FALSE(img.Contains(0, -1));
}

}  // namespace
}  // namespace vantage::runtime
