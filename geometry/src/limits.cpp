#include "vantage/limits.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>

namespace vantage {
namespace {

// SIZE_MAX = not set yet (use the default).
std::atomic<size_t> g_budget{SIZE_MAX};

size_t Rlimit(int resource) {
  struct rlimit r {};
  if (getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return SIZE_MAX;
  return static_cast<size_t>(r.rlim_cur);
}

}  // namespace

size_t DefaultMemoryBudgetBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  size_t budget = pages > 0 && page > 0
                      ? static_cast<size_t>(pages) * static_cast<size_t>(page) / 2
                      : size_t{4} << 30;
  for (int resource : {RLIMIT_AS, RLIMIT_DATA})
    if (const size_t cap = Rlimit(resource); cap != SIZE_MAX)
      budget = std::min(budget, cap / 2);
  return budget;
}

size_t MemoryBudgetBytes() {
  const size_t b = g_budget.load();
  return b == SIZE_MAX ? DefaultMemoryBudgetBytes() : b;
}

void SetMemoryBudgetBytes(size_t bytes) { g_budget.store(bytes); }

size_t BudgetCount(size_t bytes_each) {
  const size_t budget = MemoryBudgetBytes();
  if (budget == 0 || bytes_each == 0) return SIZE_MAX;
  return budget / bytes_each;
}

std::string FormatBytes(double bytes) {
  static const char* const kUnits[] = {"B", "kiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit < 6) {
    bytes /= 1024.0;
    ++unit;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, unit == 0 ? "%.0f %s" : "%.1f %s", bytes, kUnits[unit]);
  return buf;
}

size_t MaxInputFileBytes() {
  const size_t budget = MemoryBudgetBytes();
  const size_t cap = size_t{1} << 30;
  return budget == 0 ? cap : std::min(cap, budget / 8);
}

}  // namespace vantage
