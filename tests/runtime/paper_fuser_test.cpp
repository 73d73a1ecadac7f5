#include "vantage/runtime/paper_fuser.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace vantage::runtime {
namespace {

Detection Person(int cam, double t, Eigen::Vector3d p, double yaw) {
  return Detection{cam, t, ObjectKind::kPerson, p, yaw, 2.0};
}
Detection Quad(int cam, double t, Eigen::Vector3d p) {
  return Detection{cam, t, ObjectKind::kQuadrotor, p, std::nullopt, 2.0};
}

std::vector<Track> Live(const std::vector<Track>& tracks, ObjectKind kind) {
  std::vector<Track> out;
  for (const Track& t : tracks)
    if (t.kind == kind && t.state != TrackState::kDeleted) out.push_back(t);
  return out;
}
std::vector<Track> Deleted(const std::vector<Track>& tracks) {
  std::vector<Track> out;
  for (const Track& t : tracks)
    if (t.state == TrackState::kDeleted) out.push_back(t);
  return out;
}

TEST(PaperFuser, OptionsValidate) {
  EXPECT_EQ(PaperFuserOptions{}.validate(), "");
  PaperFuserOptions o;
  o.group_distance_m = 0.0;
  o.person_old_weight = 1.5;
  const std::string e = o.validate();
  EXPECT_NE(e.find("group_distance_m"), std::string::npos);
  EXPECT_NE(e.find("person_old_weight"), std::string::npos);
}

TEST(PaperFuser, OptionsValidateCountsAndTimeouts) {
  PaperFuserOptions o;
  o.num_quadrotors = -1;
  o.min_cameras_to_confirm = 0;
  o.person_timeout_s = INFINITY;  // no upper bound
  EXPECT_EQ(o.validate(),
            "num_quadrotors must be >= 0 (got -1); min_cameras_to_confirm must be >= 1 "
            "(got 0)");
}

// Hand-computed: sample 1 groups the two heads and averages them; sample 2
// blends old:new = 3:1 with new = mean of the two new heads.
TEST(PaperFuser, PersonGroupingAndThreeToOneAveraging) {
  PaperFuser fuser;
  const double t1 = 0.0, t2 = 1.0 / 30.0;
  std::vector<Detection> s1 = {Person(0, t1, {1.0, 1.0, 1.6}, 0.0),
                               Person(1, t1, {1.2, 1.0, 1.6}, 0.2)};
  std::vector<Track> out = fuser.Update(s1, t1);
  std::vector<Track> persons = Live(out, ObjectKind::kPerson);
  ASSERT_EQ(persons.size(), 1u);
  EXPECT_NEAR(persons[0].position_world.x(), 1.1, 1e-12);
  EXPECT_NEAR(*persons[0].yaw, 0.1, 1e-12);
  EXPECT_EQ(persons[0].state, TrackState::kConfirmed);
  EXPECT_EQ(persons[0].cameras_last_update, 2);
  const int id = persons[0].id;

  std::vector<Detection> s2 = {Person(0, t2, {1.4, 1.0, 1.6}, 0.3),
                               Person(1, t2, {1.5, 1.0, 1.6}, 0.3)};
  persons = Live(fuser.Update(s2, t2), ObjectKind::kPerson);
  ASSERT_EQ(persons.size(), 1u);
  EXPECT_EQ(persons[0].id, id);
  // 0.75 * 1.1 + 0.25 * (1.4 + 1.5) / 2 = 1.1875; yaw 0.1 + 0.25 * (0.3 - 0.1).
  EXPECT_NEAR(persons[0].position_world.x(), 1.1875, 1e-12);
  EXPECT_NEAR(persons[0].position_world.y(), 1.0, 1e-12);
  EXPECT_NEAR(persons[0].position_world.z(), 1.6, 1e-12);
  EXPECT_NEAR(*persons[0].yaw, 0.15, 1e-12);
}

TEST(PaperFuser, YawAveragesOnTheCircle) {
  PaperFuser fuser;
  std::vector<Detection> s = {Person(0, 0.0, {1.0, 1.0, 1.6}, 3.0),
                              Person(1, 0.0, {1.1, 1.0, 1.6}, -3.0)};
  const std::vector<Track> persons = Live(fuser.Update(s, 0.0), ObjectKind::kPerson);
  ASSERT_EQ(persons.size(), 1u);
  EXPECT_NEAR(std::abs(*persons[0].yaw), 3.14159265358979, 1e-9);  // not 0
}

TEST(PaperFuser, LeftoverHeadsStartNewTracksAndStaleOnesTimeOut) {
  PaperFuserOptions o;
  o.person_timeout_s = 1.0;
  PaperFuser fuser(o);
  std::vector<Detection> s1 = {Person(0, 0.0, {1.0, 1.0, 1.6}, 0.0)};
  fuser.Update(s1, 0.0);
  // A second person 2 m away: not within 0.5 m of the track, so a new track.
  std::vector<Detection> s2 = {Person(0, 0.5, {1.0, 1.0, 1.6}, 0.0),
                               Person(1, 0.5, {3.0, 1.0, 1.7}, 1.0),
                               Person(2, 0.5, {3.2, 1.0, 1.7}, 1.0)};
  std::vector<Track> persons = Live(fuser.Update(s2, 0.5), ObjectKind::kPerson);
  ASSERT_EQ(persons.size(), 2u);
  EXPECT_NEAR(persons[1].position_world.x(), 3.1, 1e-12);
  const int second = persons[1].id;
  // Only the second person is seen from now on; the first one's last update was
  // at 0.5 s and it goes when more than 1 s has passed.
  for (double t = 0.6; t <= 1.45; t += 0.1) {
    std::vector<Detection> s = {Person(1, t, {3.1, 1.0, 1.7}, 1.0)};
    EXPECT_EQ(Live(fuser.Update(s, t), ObjectKind::kPerson).size(), 2u) << t;
  }
  std::vector<Detection> s = {Person(1, 1.6, {3.1, 1.0, 1.7}, 1.0)};
  const std::vector<Track> out = fuser.Update(s, 1.6);
  persons = Live(out, ObjectKind::kPerson);
  ASSERT_EQ(persons.size(), 1u);
  EXPECT_EQ(persons[0].id, second);
  ASSERT_EQ(Deleted(out).size(), 1u);
  EXPECT_NE(Deleted(out)[0].id, second);
  // Reported once.
  EXPECT_TRUE(Deleted(fuser.Update(s, 1.7)).empty());
}

TEST(PaperFuser, QuadrotorConfirmedByTwoCamerasAndOneToOneAveraging) {
  PaperFuser fuser;
  std::vector<Detection> s1 = {Quad(0, 0.0, {0.0, 0.0, 1.0}),
                               Quad(1, 0.0, {0.1, 0.0, 1.0})};
  std::vector<Track> quads = Live(fuser.Update(s1, 0.0), ObjectKind::kQuadrotor);
  ASSERT_EQ(quads.size(), 1u);
  EXPECT_EQ(quads[0].state, TrackState::kConfirmed);
  EXPECT_NEAR(quads[0].position_world.x(), 0.05, 1e-12);
  std::vector<Detection> s2 = {Quad(0, 0.1, {0.25, 0.0, 1.0})};
  quads = Live(fuser.Update(s2, 0.1), ObjectKind::kQuadrotor);
  ASSERT_EQ(quads.size(), 1u);
  EXPECT_NEAR(quads[0].position_world.x(), 0.15, 1e-12);  // (0.05 + 0.25) / 2
  EXPECT_EQ(quads[0].state, TrackState::kConfirmed);      // stays confirmed
  EXPECT_EQ(quads[0].cameras_last_update, 1);
}

TEST(PaperFuser, QuadrotorSeenByOneCameraIsNotConfirmedUntilASecondSeesIt) {
  PaperFuser fuser;
  int id = -1;
  for (int i = 0; i < 30; ++i) {
    const double t = i / 30.0;
    std::vector<Detection> s = {Quad(0, t, {1.0, 1.0, 1.0})};
    const std::vector<Track> quads = Live(fuser.Update(s, t), ObjectKind::kQuadrotor);
    ASSERT_EQ(quads.size(), 1u);
    EXPECT_EQ(quads[0].state, TrackState::kTentative) << i;
    if (id < 0) id = quads[0].id;
    EXPECT_EQ(quads[0].id, id);
  }
  std::vector<Detection> s = {Quad(0, 1.0, {1.0, 1.0, 1.0}),
                              Quad(3, 1.0, {1.05, 1.0, 1.0})};
  const std::vector<Track> quads = Live(fuser.Update(s, 1.0), ObjectKind::kQuadrotor);
  ASSERT_EQ(quads.size(), 1u);
  EXPECT_EQ(quads[0].state, TrackState::kConfirmed);
  EXPECT_EQ(quads[0].id, id);
}

// Camera dropout mid-run: two cameras watch a walking person (0.8 m/s) and a
// confirmed quadrotor; camera 1 dies at t = 1 s, camera 0 goes blank at t = 2 s
// and comes back. The paper's fuser has no motion model: the person's track
// waits where it was last seen, so it survives a blank of 0.4 s (walked 0.32 m
// + the 3:1 blend's lag of 3 x 0.8 / 30 = 0.08 m, inside the 0.5 m gate) but
// not one of 0.6 s (0.56 m: a new track starts; `--fusion kalman` predicts
// and keeps the id, KalmanFuser.CameraDropoutKeepsTheTrackAlive). The
// quadrotor, seen by one camera after the dropout, stays confirmed (the
// paper's flag stays true) with its id.
struct DropoutRun {
  std::vector<int> person_ids;  // distinct, in order of appearance
  int quad_ids = 0;
  bool quad_always_confirmed = true;
  double max_person_error_m = 0.0;  // while camera 0 sees, away from the gap
};

DropoutRun RunDropout(double blank_s) {
  PaperFuser fuser;
  const Eigen::Vector3d p0(0.0, 1.0, 1.6), v(0.8, 0.0, 0.0);
  const Eigen::Vector3d quad(1.0, 2.0, 1.2);
  DropoutRun run;
  std::vector<int> quad_ids;
  for (int frame = 0; frame <= 120; ++frame) {
    const double t = frame / 30.0;
    const bool cam0 = t < 2.0 || t >= 2.0 + blank_s - 1e-9;
    const bool cam1 = t < 1.0;
    std::vector<Detection> s;
    for (int cam : {0, 1}) {
      if (!(cam == 0 ? cam0 : cam1)) continue;
      s.push_back(Person(cam, t, p0 + v * t, 0.0));
      s.push_back(Quad(cam, t, quad));
    }
    const std::vector<Track> out = fuser.Update(s, t);
    for (const Track& tr : Live(out, ObjectKind::kPerson)) {
      if (std::find(run.person_ids.begin(), run.person_ids.end(), tr.id) ==
          run.person_ids.end())
        run.person_ids.push_back(tr.id);
      if (cam0 && tr.id == run.person_ids.back() && (t < 1.9 || t > 3.5))
        run.max_person_error_m =
            std::max(run.max_person_error_m, (tr.position_world - (p0 + v * t)).norm());
    }
    for (const Track& tr : Live(out, ObjectKind::kQuadrotor)) {
      if (std::find(quad_ids.begin(), quad_ids.end(), tr.id) == quad_ids.end())
        quad_ids.push_back(tr.id);
      run.quad_always_confirmed &= tr.state == TrackState::kConfirmed;
    }
  }
  run.quad_ids = static_cast<int>(quad_ids.size());
  return run;
}

TEST(PaperFuser, CameraDropoutMidRunKeepsTheTracksWithinTheGate) {
  const DropoutRun run = RunDropout(0.4);
  EXPECT_EQ(run.person_ids.size(), 1u);
  EXPECT_EQ(run.quad_ids, 1);
  EXPECT_TRUE(run.quad_always_confirmed);
  EXPECT_LT(run.max_person_error_m, 0.1);  // the blend's lag, 0.08 m
}

TEST(PaperFuser, DropoutBeyondTheGateStartsANewPersonTrack) {
  const DropoutRun run = RunDropout(0.6);
  EXPECT_EQ(run.person_ids.size(), 2u);  // no prediction across the gap
  EXPECT_EQ(run.quad_ids, 1);            // the hovering quadrotor did not move
  EXPECT_TRUE(run.quad_always_confirmed);
  EXPECT_LT(run.max_person_error_m, 0.1);
}

// Longer than the timeout: the track goes and a new one starts with a new id.
TEST(PaperFuser, DropoutLongerThanTheTimeoutStartsANewTrack) {
  PaperFuser fuser;  // person_timeout_s = 1
  const Eigen::Vector3d p(1.0, 1.0, 1.6);
  std::vector<Detection> s = {Person(0, 0.0, p, 0.0)};
  const int first = Live(fuser.Update(s, 0.0), ObjectKind::kPerson)[0].id;
  const std::vector<Track> gone = fuser.Update({}, 1.5);
  ASSERT_EQ(Deleted(gone).size(), 1u);
  EXPECT_EQ(Deleted(gone)[0].id, first);
  s = {Person(0, 1.6, p, 0.0)};
  const std::vector<Track> again = Live(fuser.Update(s, 1.6), ObjectKind::kPerson);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_NE(again[0].id, first);
}

TEST(PaperFuser, UnconfirmedDetectionUnseenNextStepIsNoise) {
  PaperFuserOptions o;
  o.num_quadrotors = 2;
  PaperFuser fuser(o);
  std::vector<Detection> s1 = {Quad(0, 0.0, {0.0, 0.0, 1.0}),
                               Quad(1, 0.0, {0.02, 0.0, 1.0}),
                               Quad(2, 0.0, {2.0, 2.0, 1.0})};
  std::vector<Track> quads = Live(fuser.Update(s1, 0.0), ObjectKind::kQuadrotor);
  ASSERT_EQ(quads.size(), 2u);
  EXPECT_EQ(quads[0].state, TrackState::kConfirmed);  // ordered by camera count
  EXPECT_EQ(quads[1].state, TrackState::kTentative);
  const int noise = quads[1].id;
  std::vector<Detection> s2 = {Quad(0, 0.1, {0.0, 0.0, 1.0})};
  const std::vector<Track> out = fuser.Update(s2, 0.1);
  quads = Live(out, ObjectKind::kQuadrotor);
  ASSERT_EQ(quads.size(), 1u);
  EXPECT_EQ(quads[0].state, TrackState::kConfirmed);
  ASSERT_EQ(Deleted(out).size(), 1u);
  EXPECT_EQ(Deleted(out)[0].id, noise);
}

TEST(PaperFuser, InitialListIsOrderedByCamerasAndCappedAtNQuad) {
  PaperFuser fuser;  // n_quad = 1
  std::vector<Detection> s = {
      Quad(2, 0.0, {2.0, 2.0, 1.0}),  // single camera, listed first
      Quad(0, 0.0, {0.0, 0.0, 1.0}), Quad(1, 0.0, {0.1, 0.0, 1.0})};
  const std::vector<Track> quads = Live(fuser.Update(s, 0.0), ObjectKind::kQuadrotor);
  ASSERT_EQ(quads.size(), 1u);
  EXPECT_EQ(quads[0].state, TrackState::kConfirmed);
  EXPECT_NEAR(quads[0].position_world.x(), 0.05, 1e-12);
}

TEST(PaperFuser, ConfirmedExtraReplacesAFalseFlagTrackWhenTheListIsFull) {
  PaperFuser fuser;  // n_quad = 1
  std::vector<Detection> s1 = {Quad(0, 0.0, {2.0, 2.0, 1.0})};
  std::vector<Track> quads = Live(fuser.Update(s1, 0.0), ObjectKind::kQuadrotor);
  ASSERT_EQ(quads.size(), 1u);
  const int false_id = quads[0].id;
  // The false-flag object is seen again by one camera (so it is not noise), and
  // a two-camera object appears elsewhere: it goes to `extra` and replaces it.
  std::vector<Detection> s2 = {Quad(0, 0.1, {2.1, 2.0, 1.0}),
                               Quad(1, 0.1, {0.0, 0.0, 1.0}),
                               Quad(2, 0.1, {0.0, 0.1, 1.0})};
  const std::vector<Track> out = fuser.Update(s2, 0.1);
  quads = Live(out, ObjectKind::kQuadrotor);
  ASSERT_EQ(quads.size(), 1u);
  EXPECT_EQ(quads[0].state, TrackState::kConfirmed);
  EXPECT_NEAR(quads[0].position_world.y(), 0.05, 1e-12);
  ASSERT_EQ(Deleted(out).size(), 1u);
  EXPECT_EQ(Deleted(out)[0].id, false_id);
}

TEST(PaperFuser, ConfirmedExtraIsAppendedWhileRoomAndSingleCameraExtrasAreNot) {
  PaperFuserOptions o;
  o.num_quadrotors = 2;
  PaperFuser fuser(o);
  std::vector<Detection> s1 = {Quad(0, 0.0, {0.0, 0.0, 1.0}),
                               Quad(1, 0.0, {0.0, 0.0, 1.0})};
  fuser.Update(s1, 0.0);
  // A single-camera extra is dropped (false flag), even though there is room.
  std::vector<Detection> s2 = {Quad(0, 0.1, {0.0, 0.0, 1.0}),
                               Quad(1, 0.1, {0.0, 0.0, 1.0}),
                               Quad(2, 0.1, {2.0, 0.0, 1.0})};
  EXPECT_EQ(Live(fuser.Update(s2, 0.1), ObjectKind::kQuadrotor).size(), 1u);
  std::vector<Detection> s3 = {
      Quad(0, 0.2, {0.0, 0.0, 1.0}), Quad(1, 0.2, {0.0, 0.0, 1.0}),
      Quad(2, 0.2, {2.0, 0.0, 1.0}), Quad(3, 0.2, {2.0, 0.1, 1.0})};
  const std::vector<Track> quads = Live(fuser.Update(s3, 0.2), ObjectKind::kQuadrotor);
  ASSERT_EQ(quads.size(), 2u);
  EXPECT_EQ(quads[1].state, TrackState::kConfirmed);
  EXPECT_NEAR(quads[1].position_world.y(), 0.05, 1e-12);
}

TEST(PaperFuser, ConfirmedQuadrotorTimesOut) {
  PaperFuser fuser;
  std::vector<Detection> s1 = {Quad(0, 0.0, {0.0, 0.0, 1.0}),
                               Quad(1, 0.0, {0.0, 0.0, 1.0})};
  fuser.Update(s1, 0.0);
  // Unseen: kept (confirmed) up to the timeout, then deleted.
  EXPECT_EQ(Live(fuser.Update({}, 0.9), ObjectKind::kQuadrotor).size(), 1u);
  const std::vector<Track> out = fuser.Update({}, 1.1);
  EXPECT_TRUE(Live(out, ObjectKind::kQuadrotor).empty());
  EXPECT_EQ(Deleted(out).size(), 1u);
}

}  // namespace
}  // namespace vantage::runtime
