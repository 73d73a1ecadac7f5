#include "signals.hpp"

#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <mutex>
#include <thread>

namespace vantage::cli {
namespace {

std::atomic<layout::StopToken*> g_stop{nullptr};
std::atomic<int> g_count{0};

void Say(const char* text, size_t size) {
  [[maybe_unused]] ssize_t w = write(2, text, size);
}

// One SIGINT or SIGTERM (SIGTERM: kill, a service manager, a CI timeout; it
// stops as gracefully as SIGINT). Inside a scope the first asks it to stop and
// a second exits at once; outside any scope it ends the process the way the
// signal's default action would.
void Deliver(int signal) {
  layout::StopToken* stop = g_stop.load();
  const int n = g_count.fetch_add(1) + 1;
  if (stop != nullptr && n == 1) {
    stop->RequestStop();
    static const char msg[] =
        "\nvantage: stopping (keeping the best complete result); Ctrl-C again to "
        "quit now\n";
    Say(msg, sizeof msg - 1);
    return;
  }
  if (stop != nullptr) {
    static const char msg[] = "\nvantage: interrupted\n";
    Say(msg, sizeof msg - 1);
    _exit(128 + signal);
  }
  std::signal(signal, SIG_DFL);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, signal);
  pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  raise(signal);
  _exit(128 + signal);
}

sigset_t StopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

void InstallSignalThread() {
  static std::once_flag once;
  std::call_once(once, [] {
    const sigset_t set = StopSignals();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      for (;;) {
        int signal = 0;
        if (sigwait(&set, &signal) == 0) Deliver(signal);
      }
    }).detach();
  });
}

ScopedStopOnSigint::ScopedStopOnSigint(layout::StopToken* stop) {
  static_assert(std::atomic<layout::StopToken*>::is_always_lock_free);
  InstallSignalThread();
  g_count.store(0);
  g_stop.store(stop);
}

ScopedStopOnSigint::~ScopedStopOnSigint() { g_stop.store(nullptr); }

bool ScopedStopOnSigint::interrupted() { return g_count.load() > 0; }

}  // namespace vantage::cli
