#pragma once
// Private: the FOV kernels over SoA points (fov.cpp, built with -ffp-contract=off).

#include <cstddef>
#include <cstdint>

#include "vantage/coverage/fov.hpp"

namespace vantage::coverage::detail {

// kAuto -> the widest available kernel; others unchanged (callers check
// KernelAvailable first, see CoverageOptions::validate).
FovKernel ResolveKernel(FovKernel kernel);
bool KernelAvailable(FovKernel kernel);

// words[w] bit b = FovInsideFloat(k, x[i], y[i], z[i]) for i = 64 w + b, for
// w < num_words. Preconditions: x, y, z hold num_words * 64 floats; kernel
// resolved and available.
void FovMaskWords(FovKernel kernel, const FovCoeffs& k, const float* x, const float* y,
                  const float* z, size_t num_words, uint64_t* words);

}  // namespace vantage::coverage::detail
