#pragma once
// `--fusion paper`: the weighted-averaging fuser of paper 001 ("Person fusion
// and tracking", "Quadrotor fusion and tracking"), step by step:
//  - persons: if tracking_list is empty, group all heads by distance and add the
//    group means; else match each head to the nearest track within the gate,
//    blend old:new = 3:1 (new = mean of the matched heads), group the leftovers
//    and add them; drop tracks not updated for `person_timeout_s`.
//  - quadrotors: same grouping; a track's flag `tracking` is true when >= 2
//    cameras saw it; at initialisation the list is ordered by camera count and
//    truncated to n_quad; matched tracks blend 1:1; a false-flag track seen by
//    >= 2 cameras becomes true, seen by none is removed as noise; leftovers are
//    grouped into `extra`, whose true-flag entries are appended while the list is
//    shorter than n_quad, or replace false-flag entries while any exist; stale
//    tracks are removed.
// Choices the paper leaves open (documented here, tested): grouping is greedy in
// input order, a detection joins the nearest group whose running mean is within
// the gate; yaw is averaged on the circle; `extra` lives for one update; a track's
// update time is the newest detection timestamp it used; timeouts are ours.
// One Update() = one paper sample: pass every camera's detections of the sample
// in one batch (per-camera calls would never see two cameras at once).

#include <span>
#include <string>
#include <vector>

#include "vantage/runtime/fuser.hpp"

namespace vantage::runtime {

struct PaperFuserOptions {
  double group_distance_m = 0.5;      // paper: displacement threshold, heads and quads
  double person_old_weight = 0.75;    // paper: old:new = 3:1
  double quadrotor_old_weight = 0.5;  // paper: old:new = 1:1
  int num_quadrotors = 1;             // paper: n_quad, known beforehand
  int min_cameras_to_confirm = 2;     // paper: flag true when >= 2 Kinects see it
  double person_timeout_s = 1.0;      // not given in the paper
  double quadrotor_timeout_s = 1.0;   // not given in the paper
  std::string validate() const;
};

class PaperFuser final : public Fuser {
 public:
  // Precondition: options.validate() is empty.
  explicit PaperFuser(const PaperFuserOptions& options = {});
  std::vector<Track> Update(std::span<const Detection> detections, double now_s) override;
  void Reset() override;

 private:
  struct Group {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double sin_sum = 0.0, cos_sum = 0.0;
    int count = 0, yaw_count = 0;
    std::vector<int> cameras;  // distinct
    double newest_s = -1e300;
    Eigen::Vector3d mean() const { return sum / count; }
    void Add(const Detection& d);
  };
  struct Entry {
    Track track;
    bool tracking = true;  // the paper's quadrotor flag
  };

  std::vector<Group> GroupByDistance(const std::vector<const Detection*>& dets) const;
  Track NewTrack(ObjectKind kind, const Group& g, bool confirmed);
  void UpdatePersons(const std::vector<const Detection*>& dets,
                     std::vector<Track>& deleted);
  void UpdateQuadrotors(const std::vector<const Detection*>& dets,
                        std::vector<Track>& deleted);
  void Blend(Track& track, const Group& g, double old_weight) const;

  PaperFuserOptions options_;
  std::vector<Entry> persons_;
  std::vector<Entry> quads_;  // the paper's tracking_list for quadrotors
  int next_id_ = 1;
};

}  // namespace vantage::runtime
