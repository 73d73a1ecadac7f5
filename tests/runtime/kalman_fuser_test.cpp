#include "vantage/runtime/kalman_fuser.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace vantage::runtime {
namespace {

Detection Make(ObjectKind kind, int cam, double t, const Eigen::Vector3d& p, double depth,
               std::optional<double> yaw = std::nullopt) {
  return Detection{cam, t, kind, p, yaw, depth};
}

std::vector<Track> Live(const std::vector<Track>& tracks, ObjectKind kind) {
  std::vector<Track> out;
  for (const Track& t : tracks)
    if (t.kind == kind && t.state != TrackState::kDeleted) out.push_back(t);
  return out;
}

const Track* Nearest(const std::vector<Track>& tracks, const Eigen::Vector3d& p) {
  const Track* best = nullptr;
  for (const Track& t : tracks)
    if (!best || (t.position_world - p).norm() < (best->position_world - p).norm())
      best = &t;
  return best;
}

TEST(KalmanFuser, OptionsValidate) {
  EXPECT_EQ(KalmanFuserOptions{}.validate(), "");
  KalmanFuserOptions o;
  o.gate_min_m = 2.0;  // > gate_max_m
  o.confirm_hits = 0;
  const std::string e = o.validate();
  EXPECT_NE(e.find("gate_min_m"), std::string::npos);
  EXPECT_NE(e.find("confirm_hits"), std::string::npos);
}

TEST(KalmanFuser, MeasurementNoiseGrowsWithDepthSquared) {
  KalmanFuserOptions o;
  o.position_sigma_m = 0.02;
  o.position_sigma_per_m2 = 0.004;
  KalmanFuser f(o);
  EXPECT_DOUBLE_EQ(f.PositionSigma(0.0), 0.02);
  EXPECT_DOUBLE_EQ(f.PositionSigma(3.0), 0.02 + 0.004 * 9.0);
}

// Two cameras see the same person at the same instant from 1 m and 4 m: the
// fused position is their inverse-variance average (computed by hand from
// sigma(d) = 0.03 + 0.005 d^2).
TEST(KalmanFuser, SimultaneousDetectionsFuseByInverseVariance) {
  KalmanFuser fuser;
  const Eigen::Vector3d near(1.0, 2.0, 1.6), far(1.1, 2.0, 1.6);
  std::vector<Detection> d = {Make(ObjectKind::kPerson, 0, 0.0, near, 1.0),
                              Make(ObjectKind::kPerson, 1, 0.0, far, 4.0)};
  const std::vector<Track> persons = Live(fuser.Update(d, 0.0), ObjectKind::kPerson);
  ASSERT_EQ(persons.size(), 1u);
  const double v0 = 0.035 * 0.035, v1 = 0.11 * 0.11;
  const double x = (1.0 / v0 + 1.1 / v1) / (1.0 / v0 + 1.0 / v1);
  EXPECT_NEAR(persons[0].position_world.x(), x, 1e-12);
  EXPECT_NEAR(persons[0].position_world.y(), 2.0, 1e-12);
  EXPECT_EQ(persons[0].state, TrackState::kTentative);  // 2 hits < confirm_hits
}

struct Walker {
  Eigen::Vector3d start, velocity;
  Eigen::Vector3d At(double t) const { return start + velocity * t; }
};

// Runs three cameras at 30 Hz (staggered by 10 ms) on persons walking in
// straight lines, with seeded noise; returns, for each walker, the track id
// nearest to it at `probe_times`.
std::vector<std::vector<int>> RunWalkers(const std::vector<Walker>& walkers,
                                         double duration,
                                         const std::vector<double>& probe_times,
                                         double noise_sigma) {
  KalmanFuser fuser;
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, noise_sigma);
  std::vector<std::vector<int>> ids(walkers.size());
  size_t probe = 0;
  for (int frame = 0; frame * (1.0 / 30.0) <= duration; ++frame) {
    std::vector<Detection> batch;
    for (int cam = 0; cam < 3; ++cam) {
      const double t = frame / 30.0 + cam * 0.01;
      for (const Walker& w : walkers)
        batch.push_back(Make(ObjectKind::kPerson, cam, t,
                             w.At(t) + Eigen::Vector3d(n(rng), n(rng), n(rng)), 3.0));
    }
    const double now = frame / 30.0 + 0.02;
    const std::vector<Track> tracks = Live(fuser.Update(batch, now), ObjectKind::kPerson);
    EXPECT_EQ(tracks.size(), walkers.size()) << "at " << now;
    if (probe < probe_times.size() && now >= probe_times[probe]) {
      for (size_t i = 0; i < walkers.size(); ++i) {
        const Track* tr = Nearest(tracks, walkers[i].At(now));
        ids[i].push_back(tr ? tr->id : -1);
        if (tr) {
          EXPECT_LT((tr->position_world - walkers[i].At(now)).norm(), 0.15);
        }
      }
      ++probe;
    }
  }
  return ids;
}

TEST(KalmanFuser, CrossingTracksKeepTheirIds) {
  // X-shaped crossing: both are at (2, 2) at t = 2 s.
  const std::vector<Walker> walkers = {{{0.0, 0.0, 1.6}, {1.0, 1.0, 0.0}},
                                       {{0.0, 4.0, 1.6}, {1.0, -1.0, 0.0}}};
  const auto ids = RunWalkers(walkers, 4.0, {1.0, 3.0, 4.0}, 0.03);
  for (size_t i = 0; i < walkers.size(); ++i) {
    ASSERT_EQ(ids[i].size(), 3u);
    EXPECT_EQ(ids[i][0], ids[i][1]) << "walker " << i << " swapped at the crossing";
    EXPECT_EQ(ids[i][1], ids[i][2]);
  }
  EXPECT_NE(ids[0][0], ids[1][0]);
}

TEST(KalmanFuser, PassingTracksKeepTheirIds) {
  // Head-on pass 0.3 m apart at 1 m/s each (closer than the paper's 0.5 m gate).
  const std::vector<Walker> walkers = {{{0.0, 1.0, 1.6}, {1.0, 0.0, 0.0}},
                                       {{4.0, 1.3, 1.6}, {-1.0, 0.0, 0.0}}};
  const auto ids = RunWalkers(walkers, 4.0, {1.0, 3.0, 4.0}, 0.03);
  for (size_t i = 0; i < walkers.size(); ++i) {
    EXPECT_EQ(ids[i][0], ids[i][2]) << "walker " << i;
  }
  EXPECT_NE(ids[0][0], ids[1][0]);
}

// Camera 1 stops at t = 1 s, camera 0 at t = 2 s for 0.6 s (all cameras out),
// then comes back: the walking person's track survives with one id.
TEST(KalmanFuser, CameraDropoutKeepsTheTrackAlive) {
  KalmanFuser fuser;
  const Walker w{{0.0, 1.0, 1.6}, {0.8, 0.2, 0.0}};
  int id = -1;
  for (int frame = 0; frame <= 120; ++frame) {
    const double t = frame / 30.0;
    std::vector<Detection> batch;
    const bool cam0 = t < 2.0 || t >= 2.6;
    const bool cam1 = t < 1.0;
    if (cam0) batch.push_back(Make(ObjectKind::kPerson, 0, t, w.At(t), 2.0));
    if (cam1)
      batch.push_back(Make(ObjectKind::kPerson, 1, t + 0.005, w.At(t + 0.005), 3.0));
    const double now = t + 0.01;
    const std::vector<Track> persons =
        Live(fuser.Update(batch, now), ObjectKind::kPerson);
    ASSERT_EQ(persons.size(), 1u) << "at " << now;
    if (frame >= 3) {
      EXPECT_EQ(persons[0].state, TrackState::kConfirmed) << now;
      if (id < 0) id = persons[0].id;
      EXPECT_EQ(persons[0].id, id) << now;
      // Coasting on the constant-velocity prediction stays close to the truth.
      EXPECT_LT((persons[0].position_world - w.At(now)).norm(), 0.05) << now;
    }
  }
}

TEST(KalmanFuser, LongDropoutDeletesAndANewTrackStarts) {
  KalmanFuser fuser;  // confirmed_timeout_s = 1
  int first = -1;
  for (int frame = 0; frame < 30; ++frame) {
    const double t = frame / 30.0;
    std::vector<Detection> b = {Make(ObjectKind::kPerson, 0, t, {1.0, 1.0, 1.6}, 2.0)};
    first = Live(fuser.Update(b, t), ObjectKind::kPerson)[0].id;
  }
  const std::vector<Track> gone = fuser.Update({}, 2.1);
  EXPECT_TRUE(Live(gone, ObjectKind::kPerson).empty());
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].state, TrackState::kDeleted);
  EXPECT_EQ(gone[0].id, first);
  std::vector<Detection> b = {Make(ObjectKind::kPerson, 0, 2.2, {1.0, 1.0, 1.6}, 2.0)};
  const std::vector<Track> again = Live(fuser.Update(b, 2.2), ObjectKind::kPerson);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_NE(again[0].id, first);
  EXPECT_EQ(again[0].state, TrackState::kTentative);
}

TEST(KalmanFuser, QuadrotorSeenByOneCameraOnlyIsNotConfirmed) {
  KalmanFuser fuser;
  const Eigen::Vector3d p(1.0, 1.0, 1.2);
  for (int frame = 0; frame < 60; ++frame) {
    const double t = frame / 30.0;
    std::vector<Detection> b = {Make(ObjectKind::kQuadrotor, 0, t, p, 2.0)};
    const std::vector<Track> q = Live(fuser.Update(b, t), ObjectKind::kQuadrotor);
    ASSERT_EQ(q.size(), 1u);
    EXPECT_EQ(q[0].state, TrackState::kTentative) << t;
    EXPECT_EQ(q[0].cameras_last_update, 1);
  }
  // A second camera joins: confirmed on this update (hits long past 3).
  std::vector<Detection> b = {Make(ObjectKind::kQuadrotor, 0, 2.0, p, 2.0),
                              Make(ObjectKind::kQuadrotor, 1, 2.01, p, 2.5)};
  const std::vector<Track> q = Live(fuser.Update(b, 2.02), ObjectKind::kQuadrotor);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].state, TrackState::kConfirmed);
  EXPECT_EQ(q[0].cameras_last_update, 2);
}

TEST(KalmanFuser, ConfirmedQuadrotorsAreCappedAtTheKnownNumber) {
  KalmanFuser fuser;  // num_quadrotors = 1
  std::vector<Track> q;
  for (int frame = 0; frame < 10; ++frame) {
    const double t = frame / 30.0;
    std::vector<Detection> b;
    for (int cam = 0; cam < 2; ++cam) {
      b.push_back(Make(ObjectKind::kQuadrotor, cam, t, {0.0, 0.0, 1.0}, 2.0));
      b.push_back(Make(ObjectKind::kQuadrotor, cam, t, {2.0, 0.0, 1.0}, 2.0));
    }
    q = Live(fuser.Update(b, t), ObjectKind::kQuadrotor);
  }
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(
      std::count_if(q.begin(), q.end(),
                    [](const Track& t) { return t.state == TrackState::kConfirmed; }),
      1);
}

TEST(KalmanFuser, OneFrameFalseDetectionIsDroppedAfterTheTentativeTimeout) {
  KalmanFuser fuser;  // tentative_timeout_s = 0.3
  std::vector<Detection> b = {Make(ObjectKind::kQuadrotor, 0, 0.0, {2.0, 2.0, 1.0}, 2.0)};
  fuser.Update(b, 0.0);
  EXPECT_EQ(Live(fuser.Update({}, 0.25), ObjectKind::kQuadrotor).size(), 1u);
  const std::vector<Track> out = fuser.Update({}, 0.35);
  EXPECT_TRUE(Live(out, ObjectKind::kQuadrotor).empty());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].state, TrackState::kDeleted);
}

TEST(KalmanFuser, BatchOrderDoesNotMatterOnlyTimestamps) {
  std::vector<Detection> batch;
  for (int i = 0; i < 10; ++i) {
    const double t = i * 0.033;
    batch.push_back(
        Make(ObjectKind::kPerson, i % 2, t, {0.5 * t, 1.0, 1.6}, 2.0, 0.1 * t));
    batch.push_back(Make(ObjectKind::kQuadrotor, i % 2, t, {1.0, 0.2 * t, 1.0}, 2.0));
  }
  std::vector<Detection> reversed(batch.rbegin(), batch.rend());
  KalmanFuser a, b;
  const std::vector<Track> ta = a.Update(batch, 0.4);
  const std::vector<Track> tb = b.Update(reversed, 0.4);
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].kind, tb[i].kind);
    EXPECT_TRUE(ta[i].position_world.isApprox(tb[i].position_world, 1e-12));
    EXPECT_EQ(ta[i].yaw.has_value(), tb[i].yaw.has_value());
  }
}

TEST(KalmanFuser, PersonYawIsFilteredAcrossTheCut) {
  KalmanFuser fuser;
  std::vector<Track> p;
  for (int frame = 0; frame < 30; ++frame) {
    const double t = frame / 30.0;
    const double yaw = frame % 2 == 0 ? 3.1 : -3.1;  // +-0.0416 rad around pi
    std::vector<Detection> b = {
        Make(ObjectKind::kPerson, 0, t, {1.0, 1.0, 1.6}, 2.0, yaw)};
    p = Live(fuser.Update(b, t), ObjectKind::kPerson);
  }
  ASSERT_EQ(p.size(), 1u);
  ASSERT_TRUE(p[0].yaw);
  EXPECT_GT(std::abs(*p[0].yaw), 3.05);  // near pi, not the naive mean 0
}

}  // namespace
}  // namespace vantage::runtime
