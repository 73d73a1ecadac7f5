#pragma once
// `--fusion paper|kalman`: choosing and building a Fuser.

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "vantage/runtime/fuser.hpp"
#include "vantage/runtime/kalman_fuser.hpp"
#include "vantage/runtime/paper_fuser.hpp"

namespace vantage::runtime {

enum class FusionMode { kPaper, kKalman };

std::string_view ToString(FusionMode mode);
// "paper" or "kalman" (exact, lower case); nullopt otherwise.
std::optional<FusionMode> ParseFusionMode(std::string_view name);

struct FusionOptions {
  FusionMode mode = FusionMode::kKalman;  // the default of `--fusion`
  PaperFuserOptions paper;
  KalmanFuserOptions kalman;
  // Validates the options of the selected mode only.
  std::string validate() const;
};

// Precondition: options.validate() is empty.
std::unique_ptr<Fuser> MakeFuser(const FusionOptions& options);

}  // namespace vantage::runtime
