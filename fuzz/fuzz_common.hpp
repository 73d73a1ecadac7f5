#pragma once
// Shared by the libFuzzer targets: a budget small enough that a size check,
// not the fuzzer's RSS limit, stops large inputs; the one exception every parser
// may throw on bad input.

#include <cstddef>
#include <cstdint>
#include <string>

#include "vantage/limits.hpp"

namespace vantage::fuzz {

inline std::string Text(const uint8_t* data, size_t size) {
  static const bool budget = [] {
    SetMemoryBudgetBytes(size_t{256} << 20);
    return true;
  }();
  (void)budget;
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace vantage::fuzz
