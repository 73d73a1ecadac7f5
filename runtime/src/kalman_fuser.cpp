#include "vantage/runtime/kalman_fuser.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "option_errors.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/runtime/assignment.hpp"

namespace vantage::runtime {

std::string KalmanFuserOptions::validate() const {
  detail::OptionErrors errors;
  errors.Positive("position_sigma_m", position_sigma_m);
  errors.NonNegative("position_sigma_per_m2", position_sigma_per_m2);
  errors.Positive("yaw_sigma_rad", yaw_sigma_rad);
  errors.Positive("person_accel_psd", person_accel_psd);
  errors.Positive("quadrotor_accel_psd", quadrotor_accel_psd);
  errors.Positive("yaw_accel_psd", yaw_accel_psd);
  errors.Positive("initial_velocity_sigma_mps", initial_velocity_sigma_mps);
  errors.Positive("initial_yaw_rate_sigma", initial_yaw_rate_sigma);
  errors.Positive("gate_chi2", gate_chi2);
  errors.NonNegative("gate_min_m", gate_min_m);
  errors.Positive("gate_max_m", gate_max_m);
  if (gate_min_m > gate_max_m)
    errors.stream() << "gate_min_m must be <= gate_max_m (got " << gate_min_m << " > "
                    << gate_max_m << "); ";
  errors.AtLeast("confirm_hits", confirm_hits, 1);
  errors.AtLeast("person_min_cameras", person_min_cameras, 1);
  errors.AtLeast("quadrotor_min_cameras", quadrotor_min_cameras, 1);
  errors.Positive("camera_window_s", camera_window_s);
  errors.AtLeast("num_quadrotors", num_quadrotors, 0);
  errors.Positive("tentative_timeout_s", tentative_timeout_s);
  errors.Positive("confirmed_timeout_s", confirmed_timeout_s);
  return errors.str();
}

KalmanFuser::KalmanFuser(const KalmanFuserOptions& options) : options_(options) {
  assert(options_.validate().empty());
}

void KalmanFuser::Reset() { tracks_.clear(); }

double KalmanFuser::PositionSigma(double depth_m) const {
  const double d = std::max(0.0, depth_m);
  return options_.position_sigma_m + options_.position_sigma_per_m2 * d * d;
}

int KalmanFuser::CamerasInWindow(const Internal& track, double now_s) const {
  int n = 0;
  for (const auto& [camera, t] : track.camera_last_seen)
    if (now_s - t <= options_.camera_window_s) ++n;
  return n;
}

void KalmanFuser::Apply(Internal& tr, const Detection& d, double t) {
  const double s = PositionSigma(d.depth_m);
  tr.position.Update(d.position_world, Eigen::Matrix3d::Identity() * (s * s));
  if (d.yaw) {
    const double ys = options_.yaw_sigma_rad;
    const Eigen::Matrix<double, 1, 1> z(*d.yaw);
    const Eigen::Matrix<double, 1, 1> r(ys * ys);
    if (tr.yaw)
      tr.yaw->Update(z, r);
    else
      tr.yaw.emplace(z, r,
                     options_.initial_yaw_rate_sigma * options_.initial_yaw_rate_sigma,
                     /*wrap_angles=*/true);
  }
  ++tr.hits;
  tr.track.last_update_s = std::max(tr.track.last_update_s, t);
  auto it = std::find_if(tr.camera_last_seen.begin(), tr.camera_last_seen.end(),
                         [&](const auto& c) { return c.first == d.camera_id; });
  if (it == tr.camera_last_seen.end())
    tr.camera_last_seen.emplace_back(d.camera_id, t);
  else
    it->second = std::max(it->second, t);
}

void KalmanFuser::Spawn(const Detection& d, double t) {
  const double s = PositionSigma(d.depth_m);
  const double v = options_.initial_velocity_sigma_mps;
  Internal tr{.track = {},
              .position = ConstantVelocityKalman<3>(
                  d.position_world, Eigen::Matrix3d::Identity() * (s * s), v * v),
              .yaw = std::nullopt,
              .filter_time_s = t,
              .hits = 0,
              .camera_last_seen = {}};
  tr.track.id = next_id_++;
  tr.track.kind = d.kind;
  tr.track.state = TrackState::kTentative;
  tr.track.last_update_s = t;
  if (d.yaw) {
    const double ys = options_.yaw_sigma_rad;
    tr.yaw.emplace(
        Eigen::Matrix<double, 1, 1>(*d.yaw), Eigen::Matrix<double, 1, 1>(ys * ys),
        options_.initial_yaw_rate_sigma * options_.initial_yaw_rate_sigma, true);
  }
  ++tr.hits;
  tr.camera_last_seen.emplace_back(d.camera_id, t);
  tracks_.push_back(std::move(tr));
}

// Gated GNN between `tracks` and `dets`; updates matched tracks and removes the
// used detections from `dets`.
void KalmanFuser::Associate(std::vector<Internal*>& tracks,
                            std::vector<const Detection*>& dets) {
  if (tracks.empty() || dets.empty()) return;
  const double kInf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd cost(tracks.size(), dets.size());
  for (size_t i = 0; i < tracks.size(); ++i)
    for (size_t j = 0; j < dets.size(); ++j) {
      const Detection& d = *dets[j];
      const double s = PositionSigma(d.depth_m);
      const ConstantVelocityKalman<3>& f = tracks[i]->position;
      const double dist = (d.position_world - f.position()).norm();
      const double d2 =
          f.MahalanobisSquared(d.position_world, Eigen::Matrix3d::Identity() * (s * s));
      const bool allowed = dist <= options_.gate_max_m &&
                           (d2 <= options_.gate_chi2 || dist <= options_.gate_min_m);
      cost(i, j) = allowed ? d2 : kInf;
    }
  const std::vector<int> match = SolveAssignment(cost);
  std::vector<char> used(dets.size(), 0);
  for (size_t i = 0; i < tracks.size(); ++i) {
    if (match[i] < 0) continue;
    Apply(*tracks[i], *dets[match[i]], tracks[i]->filter_time_s);
    used[match[i]] = 1;
  }
  std::vector<const Detection*> rest;
  for (size_t j = 0; j < dets.size(); ++j)
    if (!used[j]) rest.push_back(dets[j]);
  dets = std::move(rest);
}

void KalmanFuser::ProcessFrame(const std::vector<const Detection*>& frame,
                               ObjectKind kind, double t) {
  std::vector<const Detection*> dets;
  for (const Detection* d : frame)
    if (d->kind == kind) dets.push_back(d);
  if (dets.empty()) return;

  const double q = kind == ObjectKind::kPerson ? options_.person_accel_psd
                                               : options_.quadrotor_accel_psd;
  std::vector<Internal*> confirmed, tentative;
  for (Internal& tr : tracks_) {
    if (tr.track.kind != kind) continue;
    // Late frames are applied at the track's time rather than predicted backwards.
    if (t > tr.filter_time_s) {
      const double dt = t - tr.filter_time_s;
      tr.position.Predict(dt, q);
      if (tr.yaw) tr.yaw->Predict(dt, options_.yaw_accel_psd);
      tr.filter_time_s = t;
    }
    (tr.track.state == TrackState::kConfirmed ? confirmed : tentative).push_back(&tr);
  }
  Associate(confirmed, dets);
  Associate(tentative, dets);
  for (const Detection* d : dets) Spawn(*d, t);
}

std::vector<Track> KalmanFuser::Update(std::span<const Detection> detections,
                                       double now_s) {
  std::vector<const Detection*> sorted;
  sorted.reserve(detections.size());
  for (const Detection& d : detections) sorted.push_back(&d);
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Detection* a, const Detection* b) {
                     if (a->timestamp_s != b->timestamp_s)
                       return a->timestamp_s < b->timestamp_s;
                     return a->camera_id < b->camera_id;
                   });
  for (size_t begin = 0; begin < sorted.size();) {
    size_t end = begin + 1;
    while (end < sorted.size() &&
           sorted[end]->timestamp_s == sorted[begin]->timestamp_s &&
           sorted[end]->camera_id == sorted[begin]->camera_id)
      ++end;
    const std::vector<const Detection*> frame(sorted.begin() + begin,
                                              sorted.begin() + end);
    const double t = sorted[begin]->timestamp_s;
    ProcessFrame(frame, ObjectKind::kPerson, t);
    ProcessFrame(frame, ObjectKind::kQuadrotor, t);
    begin = end;
  }

  // Track management at now_s.
  int confirmed_quads = 0;
  for (const Internal& tr : tracks_)
    if (tr.track.kind == ObjectKind::kQuadrotor &&
        tr.track.state == TrackState::kConfirmed)
      ++confirmed_quads;
  std::vector<Track> out;
  std::vector<Internal> kept;
  kept.reserve(tracks_.size());
  for (Internal& tr : tracks_) {
    const bool confirmed = tr.track.state == TrackState::kConfirmed;
    const double timeout =
        confirmed ? options_.confirmed_timeout_s : options_.tentative_timeout_s;
    Track snapshot = tr.track;
    const double dt = now_s - tr.filter_time_s;
    snapshot.time_s = now_s;
    snapshot.position_world = tr.position.PredictedPosition(dt);
    snapshot.velocity_world = tr.position.velocity();
    if (tr.yaw) snapshot.yaw = tr.yaw->PredictedPosition(dt)(0);
    snapshot.cameras_last_update = CamerasInWindow(tr, now_s);
    if (now_s - tr.track.last_update_s > timeout) {
      snapshot.state = TrackState::kDeleted;
      out.push_back(snapshot);
      continue;
    }
    if (!confirmed) {
      const bool quad = tr.track.kind == ObjectKind::kQuadrotor;
      const int min_cams =
          quad ? options_.quadrotor_min_cameras : options_.person_min_cameras;
      const bool room = !quad || options_.num_quadrotors == 0 ||
                        confirmed_quads < options_.num_quadrotors;
      if (tr.hits >= options_.confirm_hits && snapshot.cameras_last_update >= min_cams &&
          room) {
        tr.track.state = snapshot.state = TrackState::kConfirmed;
        if (quad) ++confirmed_quads;
      }
    }
    out.push_back(snapshot);
    kept.push_back(std::move(tr));
  }
  tracks_ = std::move(kept);
  // Live tracks first, in creation order, then the deleted ones.
  std::stable_partition(out.begin(), out.end(),
                        [](const Track& t) { return t.state != TrackState::kDeleted; });
  return out;
}

}  // namespace vantage::runtime
