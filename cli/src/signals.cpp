#include "signals.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace vantage::cli {
namespace {

std::atomic<layout::StopToken*> g_stop{nullptr};
std::atomic<int> g_count{0};
struct sigaction g_previous_int;
struct sigaction g_previous_term;

// Async-signal-safe: lock-free atomics, write(2) and _exit(2) only.
// SIGTERM (kill, a service manager, a CI timeout) stops as gracefully as SIGINT.
void OnSigint(int signal) {
  const int n = g_count.fetch_add(1) + 1;
  if (n == 1) {
    if (layout::StopToken* stop = g_stop.load()) stop->RequestStop();
    static const char msg[] =
        "\nvantage: stopping (keeping the best complete result); Ctrl-C again to "
        "quit now\n";
    [[maybe_unused]] ssize_t w = write(2, msg, sizeof msg - 1);
  } else {
    static const char msg[] = "\nvantage: interrupted\n";
    [[maybe_unused]] ssize_t w = write(2, msg, sizeof msg - 1);
    _exit(128 + signal);
  }
}

}  // namespace

ScopedStopOnSigint::ScopedStopOnSigint(layout::StopToken* stop) {
  static_assert(std::atomic<layout::StopToken*>::is_always_lock_free);
  g_count.store(0);
  g_stop.store(stop);
  struct sigaction action {};
  action.sa_handler = OnSigint;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

ScopedStopOnSigint::~ScopedStopOnSigint() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
  g_stop.store(nullptr);
}

bool ScopedStopOnSigint::interrupted() { return g_count.load() > 0; }

}  // namespace vantage::cli
