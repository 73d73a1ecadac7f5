#pragma once
// Shared vocabulary of the layout optimisers: the problem they solve, how they
// report progress, how they are stopped, and what they return.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/layout/layout.hpp"

namespace vantage::coverage {
class CoverageEngine;
}

namespace vantage::layout {

// A cooperative stop request, shared between the caller (Ctrl-C handler, time
// limit) and an optimiser. Optimisers poll stop_requested() between evaluations
// and return their best *complete* result so far. Thread-safe.
class StopToken {
 public:
  StopToken() = default;
  explicit StopToken(std::chrono::steady_clock::time_point deadline)
      : deadline_(deadline), has_deadline_(true) {}
  void RequestStop() { flag_.store(true, std::memory_order_relaxed); }
  bool stop_requested() const {
    return flag_.load(std::memory_order_relaxed) ||
           (has_deadline_ && std::chrono::steady_clock::now() >= deadline_);
  }

 private:
  std::atomic<bool> flag_{false};
  std::chrono::steady_clock::time_point deadline_{};
  bool has_deadline_ = false;
};

// One progress event; optimisers call the sink from the calling thread only.
struct Progress {
  std::string phase;       // e.g. "candidates", "greedy", "ilp", "add", "readjust"
  int cameras = 0;         // cameras in the current best layout
  size_t uncovered = 0;    // elements the current best layout leaves uncovered
  int lower_bound = 0;     // best proven bound on the camera count (0 = none yet)
  double fraction = -1.0;  // progress of this phase in [0, 1]; < 0 = unknown
  double elapsed_s = 0.0;
};
using ProgressSink = std::function<void(const Progress&)>;

// Receives each new best complete layout of a long plan, from the planner's
// thread: a checkpoint to save, so that a killed run keeps its best result.
using LayoutSink = std::function<void(const Layout&)>;

// What every planner returns. `layout` is always a complete layout when
// `status == kComplete`; after a stop it is the best full layout found (or the
// best partial one, with uncovered > 0, when none covered everything yet).
struct PlanSummary {
  enum class Status { kComplete, kStopped, kIncomplete /* cannot cover everything */ };
  Status status = Status::kIncomplete;
  Layout layout;
  int cameras = 0;
  int lower_bound = 0;             // proven minimum over the candidate grid (0 = none)
  int continuous_lower_bound = 0;  // proven minimum for the continuous problem (0 = none)
  bool optimal_for_grid = false;   // cameras == lower_bound for the candidate grid
  size_t elements = 0;             // points (or face elements) required
  size_t uncovered = 0;            // required elements no camera covers (exact model)
  size_t uncoverable = 0;          // elements no candidate at all can cover
  uint64_t sum_n = 0;              // sum over points of n(P)
  double min_margin_m = 0.0;       // smallest inward margin of a covered point (m)
  double min_margin_deg = 0.0;     // the same as an angle at the binding point's depth
  double seconds = 0.0;
  std::string method;
  std::vector<std::string> notes;  // human-readable remarks for the summary
};

const char* ToString(PlanSummary::Status status);

}  // namespace vantage::layout
