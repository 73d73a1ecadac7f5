#include "vantage/runtime/fusion.hpp"

#include <cassert>

namespace vantage::runtime {

std::string_view ToString(FusionMode mode) {
  return mode == FusionMode::kPaper ? "paper" : "kalman";
}

std::optional<FusionMode> ParseFusionMode(std::string_view name) {
  if (name == "paper") return FusionMode::kPaper;
  if (name == "kalman") return FusionMode::kKalman;
  return std::nullopt;
}

std::string FusionOptions::validate() const {
  const std::string inner =
      mode == FusionMode::kPaper ? paper.validate() : kalman.validate();
  return inner.empty() ? inner : std::string(ToString(mode)) + ": " + inner;
}

std::unique_ptr<Fuser> MakeFuser(const FusionOptions& options) {
  assert(options.validate().empty());
  if (options.mode == FusionMode::kPaper)
    return std::make_unique<PaperFuser>(options.paper);
  return std::make_unique<KalmanFuser>(options.kalman);
}

}  // namespace vantage::runtime
