#pragma once
// Ctrl-C handling for long verbs: the first SIGINT or SIGTERM asks the running
// optimiser to stop (StopToken::RequestStop, it then returns its best complete
// result), a second one exits at once (status 128 + the signal: 130 or 143).

#include "vantage/layout/progress.hpp"

namespace vantage::cli {

// Installs the SIGINT and SIGTERM handler for the lifetime of the object, forwarding to
// `stop` (which must outlive it); restores the previous handler afterwards.
// One at a time (a process-wide resource).
class ScopedStopOnSigint {
 public:
  explicit ScopedStopOnSigint(layout::StopToken* stop);
  ~ScopedStopOnSigint();
  ScopedStopOnSigint(const ScopedStopOnSigint&) = delete;
  ScopedStopOnSigint& operator=(const ScopedStopOnSigint&) = delete;

  // True once a SIGINT or SIGTERM arrived.
  static bool interrupted();
};

}  // namespace vantage::cli
