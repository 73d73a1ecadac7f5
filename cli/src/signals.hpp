#pragma once
// Ctrl-C handling for long verbs: the first SIGINT or SIGTERM asks the running
// optimiser to stop (StopToken::RequestStop, it then returns its best complete
// result), a second one exits at once (status 128 + the signal: 130 or 143).

#include "vantage/layout/progress.hpp"

namespace vantage::cli {

// SIGINT and SIGTERM are taken by one thread of their own (sigwait): main()
// calls this first, so that every thread started later inherits the blocked
// signals. A library that installs its own handler (COIN-OR Clp and CBC call
// signal(SIGINT, ...) around their solves, possibly on several threads at
// once) then cannot swallow a Ctrl-C or leave its handler behind. Idempotent;
// outside a ScopedStopOnSigint a signal ends the process as its default
// action would.
void InstallSignalThread();

// Forwards SIGINT and SIGTERM to `stop` (which must outlive it) for the lifetime of the
// object (installing the signal thread if main() did not). One at a time (a
// process-wide resource).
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
