#include "vantage/runtime/tracking.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "vantage/runtime/simulation.hpp"

namespace vantage::runtime {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(TrackerOptionsTest, DefaultsAreValid) {
  EXPECT_EQ(TrackerOptions{}.validate(), "");
  EXPECT_EQ(TrackingOptions{}.validate(), "");
}

TEST(TrackerOptionsTest, ValidateListsEveryProblem) {
  TrackerOptions o;
  o.control_rate_hz = 4.0;
  o.warmup_frames = 0;
  o.walking_window_s = 0.0;
  o.walking_hint_speed_mps = -1.0;
  o.low_pass_reference_hz = 0.0;
  o.goal.distance_m = -1.0;
  const std::string e = o.validate();
  EXPECT_TRUE(Contains(e, "control_rate_hz must be in [5, 500] (got 4)")) << e;
  EXPECT_TRUE(Contains(e, "warmup_frames must be >= 1 (got 0)")) << e;
  EXPECT_TRUE(Contains(e, "walking_window_s must be > 0 (got 0)")) << e;
  EXPECT_TRUE(Contains(e, "walking_hint_speed_mps must be >= 0 (got -1)")) << e;
  EXPECT_TRUE(Contains(e, "low_pass_reference_hz must be in (0, 1000] (got 0)")) << e;
  EXPECT_TRUE(Contains(e, "goal: distance_m must be >= 0 (got -1)")) << e;
  // Both ends of the control rate are allowed.
  o = {};
  o.control_rate_hz = 5.0;
  EXPECT_EQ(o.validate(), "");
  o.control_rate_hz = 500.0;
  EXPECT_EQ(o.validate(), "");
}

TEST(TrackerOptionsTest, DetectorsAreCheckedWithTheTrackersWarmUp) {
  TrackerOptions o;
  o.quadrotor_detector.warmup_frames = 0;  // replaced by o.warmup_frames
  o.person_detector.warmup_frames = 0;
  EXPECT_EQ(o.validate(), "");
  o.quadrotor_detector.size_m = -1.0;
  EXPECT_TRUE(Contains(o.validate(), "quadrotor_detector: ")) << o.validate();
}

TEST(TrackerOptionsTest, SimulationAndReplayNestTheTrackersProblems) {
  SimulationOptions sim;
  sim.tracker.warmup_frames = 0;
  EXPECT_TRUE(Contains(sim.validate(), "tracker: warmup_frames must be >= 1"))
      << sim.validate();
  TrackingOptions replay;
  replay.tracker.control_rate_hz = 1000.0;
  EXPECT_TRUE(Contains(replay.validate(), "tracker: control_rate_hz"))
      << replay.validate();
}

TEST(TrackingPipelineTest, RejectsBadOptions) {
  TrackerOptions o;
  o.walking_window_s = -1.0;
  EXPECT_THROW(TrackingPipeline(o, 2, std::nullopt), std::invalid_argument);
  EXPECT_NO_THROW(TrackingPipeline(TrackerOptions{}, 2, std::nullopt));
}

TEST(TrackingPipelineTest, NoDetectionsNoTracksNoGoal) {
  TrackingPipeline pipeline(TrackerOptions{}, 1, 0.0);
  for (int i = 0; i < 10; ++i) {
    const TrackingTick tick = pipeline.Tick(0.01 * i);
    EXPECT_TRUE(tick.tracks.empty());
    EXPECT_FALSE(tick.person);
    EXPECT_FALSE(tick.goal_held);
  }
  EXPECT_FALSE(pipeline.last_person());
}

TEST(TracksToCsvTest, EmptyCellsForAbsentValues) {
  TrackingRow row;
  row.time_s = 0.5;
  const std::string csv = TracksToCsv({row});
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("t,person_id,", 0), 0u);
  EXPECT_EQ(csv.substr(header.size() + 1), "0.5,,,,,,,,,,,,,,,,,\n");
}

}  // namespace
}  // namespace vantage::runtime
