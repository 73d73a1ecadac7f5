#include "vantage/runtime/paper_fuser.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "option_errors.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::runtime {

using geometry::WrapAngle;

std::string PaperFuserOptions::validate() const {
  detail::OptionErrors errors;
  errors.Above("group_distance_m", group_distance_m, 0.0);
  errors.InRange("person_old_weight", person_old_weight, 0.0, 1.0, "[0, 1]");
  errors.InRange("quadrotor_old_weight", quadrotor_old_weight, 0.0, 1.0, "[0, 1]");
  errors.AtLeast("num_quadrotors", num_quadrotors, 0);
  errors.AtLeast("min_cameras_to_confirm", min_cameras_to_confirm, 1);
  errors.Above("person_timeout_s", person_timeout_s, 0.0);
  errors.Above("quadrotor_timeout_s", quadrotor_timeout_s, 0.0);
  return errors.str();
}

PaperFuser::PaperFuser(const PaperFuserOptions& options) : options_(options) {
  assert(options_.validate().empty());
}

void PaperFuser::Reset() {
  persons_.clear();
  quads_.clear();
}

void PaperFuser::Group::Add(const Detection& d) {
  sum += d.position_world;
  ++count;
  if (d.yaw) {
    sin_sum += std::sin(*d.yaw);
    cos_sum += std::cos(*d.yaw);
    ++yaw_count;
  }
  if (std::find(cameras.begin(), cameras.end(), d.camera_id) == cameras.end())
    cameras.push_back(d.camera_id);
  newest_s = std::max(newest_s, d.timestamp_s);
}

std::vector<PaperFuser::Group> PaperFuser::GroupByDistance(
    const std::vector<const Detection*>& dets) const {
  std::vector<Group> groups;
  for (const Detection* d : dets) {
    int best = -1;
    double best_dist = options_.group_distance_m;
    for (int g = 0; g < static_cast<int>(groups.size()); ++g) {
      const double dist = (groups[g].mean() - d->position_world).norm();
      if (dist <= best_dist) {
        best_dist = dist;
        best = g;
      }
    }
    if (best < 0) {
      groups.emplace_back();
      best = static_cast<int>(groups.size()) - 1;
    }
    groups[best].Add(*d);
  }
  return groups;
}

Track PaperFuser::NewTrack(ObjectKind kind, const Group& g, bool confirmed) {
  Track t;
  t.id = next_id_++;
  t.kind = kind;
  t.state = confirmed ? TrackState::kConfirmed : TrackState::kTentative;
  t.position_world = g.mean();
  if (g.yaw_count > 0) t.yaw = std::atan2(g.sin_sum, g.cos_sum);
  t.time_s = t.last_update_s = g.newest_s;
  t.cameras_last_update = static_cast<int>(g.cameras.size());
  return t;
}

void PaperFuser::Blend(Track& track, const Group& g, double old_weight) const {
  track.position_world =
      old_weight * track.position_world + (1.0 - old_weight) * g.mean();
  if (g.yaw_count > 0) {
    const double new_yaw = std::atan2(g.sin_sum, g.cos_sum);
    if (track.yaw)
      track.yaw =
          WrapAngle(*track.yaw + (1.0 - old_weight) * WrapAngle(new_yaw - *track.yaw));
    else
      track.yaw = new_yaw;
  }
  track.last_update_s = std::max(track.last_update_s, g.newest_s);
  track.cameras_last_update = static_cast<int>(g.cameras.size());
}

namespace {

// Index of the nearest entry within `gate`, or -1.
template <typename Entries>
int Nearest(const Entries& entries, const Eigen::Vector3d& p, double gate) {
  int best = -1;
  double best_dist = gate;
  for (int i = 0; i < static_cast<int>(entries.size()); ++i) {
    const double dist = (entries[i].track.position_world - p).norm();
    if (dist <= best_dist) {
      best_dist = dist;
      best = i;
    }
  }
  return best;
}

}  // namespace

void PaperFuser::UpdatePersons(const std::vector<const Detection*>& dets,
                               std::vector<Track>& /*deleted*/) {
  if (persons_.empty()) {
    for (const Group& g : GroupByDistance(dets))
      persons_.push_back({NewTrack(ObjectKind::kPerson, g, true), true});
    return;
  }
  std::vector<Group> matched(persons_.size());
  std::vector<const Detection*> leftovers;
  for (const Detection* d : dets) {
    const int i = Nearest(persons_, d->position_world, options_.group_distance_m);
    if (i < 0)
      leftovers.push_back(d);
    else
      matched[i].Add(*d);
  }
  for (size_t i = 0; i < persons_.size(); ++i)
    if (matched[i].count > 0)
      Blend(persons_[i].track, matched[i], options_.person_old_weight);
  for (const Group& g : GroupByDistance(leftovers))
    persons_.push_back({NewTrack(ObjectKind::kPerson, g, true), true});
}

void PaperFuser::UpdateQuadrotors(const std::vector<const Detection*>& dets,
                                  std::vector<Track>& deleted) {
  const int min_cams = options_.min_cameras_to_confirm;
  const auto by_cameras_desc = [](const Group& a, const Group& b) {
    return a.cameras.size() > b.cameras.size();
  };
  auto make_entry = [&](const Group& g) {
    const bool flag = static_cast<int>(g.cameras.size()) >= min_cams;
    return Entry{NewTrack(ObjectKind::kQuadrotor, g, flag), flag};
  };

  if (quads_.empty()) {
    std::vector<Group> groups = GroupByDistance(dets);
    std::stable_sort(groups.begin(), groups.end(), by_cameras_desc);
    for (const Group& g : groups) {
      if (static_cast<int>(quads_.size()) >= options_.num_quadrotors) break;
      quads_.push_back(make_entry(g));
    }
    return;
  }

  std::vector<Group> matched(quads_.size());
  std::vector<const Detection*> leftovers;
  for (const Detection* d : dets) {
    const int i = Nearest(quads_, d->position_world, options_.group_distance_m);
    if (i < 0)
      leftovers.push_back(d);
    else
      matched[i].Add(*d);
  }
  std::vector<Entry> kept;
  for (size_t i = 0; i < quads_.size(); ++i) {
    Entry& e = quads_[i];
    if (matched[i].count > 0) {
      Blend(e.track, matched[i], options_.quadrotor_old_weight);
      if (!e.tracking && static_cast<int>(matched[i].cameras.size()) >= min_cams)
        e.tracking = true;
      kept.push_back(e);
    } else if (!e.tracking) {
      deleted.push_back(e.track);  // seen once by one camera, then never: noise
    } else {
      kept.push_back(e);
    }
  }
  quads_ = std::move(kept);

  std::vector<Group> extra_groups = GroupByDistance(leftovers);
  std::stable_sort(extra_groups.begin(), extra_groups.end(), by_cameras_desc);
  for (const Group& g : extra_groups) {
    if (static_cast<int>(g.cameras.size()) < min_cams) continue;  // false flag: unused
    if (static_cast<int>(quads_.size()) < options_.num_quadrotors) {
      quads_.push_back(make_entry(g));
      continue;
    }
    auto false_entry = std::find_if(quads_.begin(), quads_.end(),
                                    [](const Entry& e) { return !e.tracking; });
    if (false_entry == quads_.end()) break;  // no room and nothing to replace
    deleted.push_back(false_entry->track);
    *false_entry = make_entry(g);
  }
}

std::vector<Track> PaperFuser::Update(std::span<const Detection> detections,
                                      double now_s) {
  std::vector<const Detection*> persons, quads;
  for (const Detection& d : detections)
    (d.kind == ObjectKind::kPerson ? persons : quads).push_back(&d);

  std::vector<Track> deleted;
  UpdatePersons(persons, deleted);
  UpdateQuadrotors(quads, deleted);

  auto expire = [&](std::vector<Entry>& entries, double timeout) {
    std::erase_if(entries, [&](const Entry& e) {
      if (now_s - e.track.last_update_s <= timeout) return false;
      deleted.push_back(e.track);
      return true;
    });
  };
  expire(persons_, options_.person_timeout_s);
  expire(quads_, options_.quadrotor_timeout_s);

  std::vector<Track> out;
  for (const std::vector<Entry>* list : {&persons_, &quads_})
    for (const Entry& e : *list) {
      Track t = e.track;
      t.state = e.tracking ? TrackState::kConfirmed : TrackState::kTentative;
      t.time_s = now_s;  // the paper holds the last fused value
      out.push_back(t);
    }
  for (Track& t : deleted) {
    t.state = TrackState::kDeleted;
    t.time_s = now_s;
    out.push_back(t);
  }
  return out;
}

}  // namespace vantage::runtime
