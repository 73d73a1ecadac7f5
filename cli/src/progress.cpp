#include "progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace vantage::cli {

ProgressLine::ProgressLine(bool enabled, std::FILE* out) : enabled_(enabled), out_(out) {}

ProgressLine::~ProgressLine() { Finish(); }

bool ProgressLine::StderrIsTerminal() { return isatty(2) == 1; }

std::string ProgressLine::Format(const layout::Progress& p) {
  char buf[256];
  std::string fraction;
  if (p.fraction >= 0.0) {
    char f[16];
    std::snprintf(f, sizeof f, " %3.0f%%", 100.0 * std::clamp(p.fraction, 0.0, 1.0));
    fraction = f;
  }
  std::snprintf(buf, sizeof buf, "[%s%s] cameras %d | uncovered %zu | bound %s | %.1f s",
                p.phase.c_str(), fraction.c_str(), p.cameras, p.uncovered,
                p.lower_bound > 0 ? std::to_string(p.lower_bound).c_str() : "-",
                p.elapsed_s);
  return buf;
}

layout::ProgressSink ProgressLine::Sink() {
  return [this](const layout::Progress& p) { Update(p); };
}

void ProgressLine::Update(const layout::Progress& p) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const std::string line = Format(p);
  const size_t pad = last_width_ > line.size() ? last_width_ - line.size() : 0;
  std::fprintf(out_, "\r%s%*s", line.c_str(), static_cast<int>(pad), "");
  std::fflush(out_);
  last_width_ = line.size();
  drawn_ = true;
}

void ProgressLine::Finish() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(out_, "\r%*s\r", static_cast<int>(last_width_), "");
  std::fflush(out_);
  drawn_ = false;
  last_width_ = 0;
}

}  // namespace vantage::cli
