#pragma once
// Multi-camera fusion and tracking: the common interface of the paper's
// weighted-averaging fuser and the Kalman/GNN tracker (see fusion.hpp for the
// factory and the `--fusion` names).

#include <span>
#include <vector>

#include "vantage/runtime/types.hpp"

namespace vantage::runtime {

class Fuser {
 public:
  virtual ~Fuser() = default;

  // Feeds detections (one camera frame, or a batch from several cameras) and
  // advances the tracker to `now_s` (>= every timestamp given so far). Returns
  // every live track at `now_s`, plus tracks removed by this call with state
  // kDeleted (reported exactly once). Not thread-safe.
  virtual std::vector<Track> Update(std::span<const Detection> detections,
                                    double now_s) = 0;

  // Forgets every track (ids keep increasing).
  virtual void Reset() = 0;
};

}  // namespace vantage::runtime
