// Built with -ffp-contract=off (coverage/CMakeLists.txt): every kernel below
// evaluates exactly the float operations of FovInsideFloat, in the same order.
#include "vantage/coverage/fov.hpp"

#include <cmath>

#include "fov_kernel.hpp"

#if defined(__x86_64__) || defined(_M_X64)
#define VANTAGE_X86 1
#include <immintrin.h>
#endif

namespace vantage::coverage {

const char* FovKernelName(FovKernel kernel) {
  switch (kernel) {
    case FovKernel::kAuto:
      return "auto";
    case FovKernel::kScalar:
      return "scalar";
    case FovKernel::kSse2:
      return "sse2";
    case FovKernel::kAvx2:
      return "avx2";
    case FovKernel::kAvx512:
      return "avx512";
  }
  return "?";
}

namespace detail {

bool KernelAvailable(FovKernel kernel) {
  switch (kernel) {
    case FovKernel::kAuto:
    case FovKernel::kScalar:
      return true;
#ifdef VANTAGE_X86
    case FovKernel::kSse2:
      return true;  // baseline of x86-64
    case FovKernel::kAvx2:
      return __builtin_cpu_supports("avx2");
    case FovKernel::kAvx512:
      return __builtin_cpu_supports("avx512f");
#else
    default:
      return false;
#endif
  }
  return false;
}

FovKernel ResolveKernel(FovKernel kernel) {
  if (kernel != FovKernel::kAuto) return kernel;
  for (FovKernel k : {FovKernel::kAvx512, FovKernel::kAvx2, FovKernel::kSse2})
    if (KernelAvailable(k)) return k;
  return FovKernel::kScalar;
}

}  // namespace detail

std::vector<FovKernel> AvailableFovKernels() {
  std::vector<FovKernel> out;
  for (FovKernel k :
       {FovKernel::kScalar, FovKernel::kSse2, FovKernel::kAvx2, FovKernel::kAvx512})
    if (detail::KernelAvailable(k)) out.push_back(k);
  return out;
}

FovKernel BestFovKernel() { return detail::ResolveKernel(FovKernel::kAuto); }

FovCoeffs MakeFovCoeffs(const geometry::FovLimits& fov,
                        const geometry::Pose& world_T_camera, double eps) {
  FovCoeffs k;
  const Eigen::Vector3d o = world_T_camera.translation();
  const Eigen::Matrix3d rt = world_T_camera.linear().transpose();
  k.ox = static_cast<float>(o.x());
  k.oy = static_cast<float>(o.y());
  k.oz = static_cast<float>(o.z());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) k.c[r][c] = static_cast<float>(rt(r, c));
  k.lo = static_cast<float>(fov.x_min + eps);
  k.hi = static_cast<float>(fov.x_max - eps);
  k.th = static_cast<float>(fov.tan_half_h);
  k.tv = static_cast<float>(fov.tan_half_v);
  k.cy = static_cast<float>(fov.margin_y + eps);
  k.cz = static_cast<float>(fov.margin_z + eps);
  return k;
}

bool FovInsideFloat(const FovCoeffs& k, float px, float py, float pz) {
  const float dx = px - k.ox;
  const float dy = py - k.oy;
  const float dz = pz - k.oz;
  const float x = (k.c[0][0] * dx + k.c[0][1] * dy) + k.c[0][2] * dz;
  const float y = (k.c[1][0] * dx + k.c[1][1] * dy) + k.c[1][2] * dz;
  const float z = (k.c[2][0] * dx + k.c[2][1] * dy) + k.c[2][2] * dz;
  return x >= k.lo && x <= k.hi && (k.th * x - std::fabs(y)) >= k.cy &&
         (k.tv * x - std::fabs(z)) >= k.cz;
}

bool FovInsideExact(const geometry::FovLimits& fov, const Eigen::Vector3d& p,
                    double eps) {
  const double x = p.x();
  return x - fov.x_min >= eps && fov.x_max - x >= eps &&
         (fov.tan_half_h * x - fov.margin_y) - std::abs(p.y()) >= eps &&
         (fov.tan_half_v * x - fov.margin_z) - std::abs(p.z()) >= eps;
}

namespace detail {
namespace {

void MaskScalar(const FovCoeffs& k, const float* x, const float* y, const float* z,
                size_t num_words, uint64_t* words) {
  for (size_t w = 0; w < num_words; ++w) {
    uint64_t bits = 0;
    const size_t base = w * 64;
    for (size_t b = 0; b < 64; ++b)
      bits |=
          static_cast<uint64_t>(FovInsideFloat(k, x[base + b], y[base + b], z[base + b]))
          << b;
    words[w] = bits;
  }
}

#ifdef VANTAGE_X86

// One macro body per ISA keeps the operation order visibly identical to
// FovInsideFloat: sub, (mul, mul, add), mul, add, abs, mul, sub, compares.
__attribute__((target("sse2"))) void MaskSse2(const FovCoeffs& k, const float* px,
                                              const float* py, const float* pz,
                                              size_t num_words, uint64_t* words) {
  const __m128 ox = _mm_set1_ps(k.ox), oy = _mm_set1_ps(k.oy), oz = _mm_set1_ps(k.oz);
  const __m128 c00 = _mm_set1_ps(k.c[0][0]), c01 = _mm_set1_ps(k.c[0][1]),
               c02 = _mm_set1_ps(k.c[0][2]);
  const __m128 c10 = _mm_set1_ps(k.c[1][0]), c11 = _mm_set1_ps(k.c[1][1]),
               c12 = _mm_set1_ps(k.c[1][2]);
  const __m128 c20 = _mm_set1_ps(k.c[2][0]), c21 = _mm_set1_ps(k.c[2][1]),
               c22 = _mm_set1_ps(k.c[2][2]);
  const __m128 lo = _mm_set1_ps(k.lo), hi = _mm_set1_ps(k.hi), th = _mm_set1_ps(k.th),
               tv = _mm_set1_ps(k.tv), cy = _mm_set1_ps(k.cy), cz = _mm_set1_ps(k.cz);
  const __m128 sign = _mm_set1_ps(-0.0f);
  for (size_t w = 0; w < num_words; ++w) {
    uint64_t bits = 0;
    for (size_t j = 0; j < 16; ++j) {
      const size_t i = w * 64 + j * 4;
      const __m128 dx = _mm_sub_ps(_mm_loadu_ps(px + i), ox);
      const __m128 dy = _mm_sub_ps(_mm_loadu_ps(py + i), oy);
      const __m128 dz = _mm_sub_ps(_mm_loadu_ps(pz + i), oz);
      const __m128 x = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c00, dx), _mm_mul_ps(c01, dy)),
                                  _mm_mul_ps(c02, dz));
      const __m128 y = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c10, dx), _mm_mul_ps(c11, dy)),
                                  _mm_mul_ps(c12, dz));
      const __m128 z = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c20, dx), _mm_mul_ps(c21, dy)),
                                  _mm_mul_ps(c22, dz));
      const __m128 fy = _mm_sub_ps(_mm_mul_ps(th, x), _mm_andnot_ps(sign, y));
      const __m128 fz = _mm_sub_ps(_mm_mul_ps(tv, x), _mm_andnot_ps(sign, z));
      const __m128 m = _mm_and_ps(_mm_and_ps(_mm_cmpge_ps(x, lo), _mm_cmple_ps(x, hi)),
                                  _mm_and_ps(_mm_cmpge_ps(fy, cy), _mm_cmpge_ps(fz, cz)));
      bits |= static_cast<uint64_t>(_mm_movemask_ps(m)) << (j * 4);
    }
    words[w] = bits;
  }
}

__attribute__((target("avx2"))) void MaskAvx2(const FovCoeffs& k, const float* px,
                                              const float* py, const float* pz,
                                              size_t num_words, uint64_t* words) {
  const __m256 ox = _mm256_set1_ps(k.ox), oy = _mm256_set1_ps(k.oy),
               oz = _mm256_set1_ps(k.oz);
  const __m256 c00 = _mm256_set1_ps(k.c[0][0]), c01 = _mm256_set1_ps(k.c[0][1]),
               c02 = _mm256_set1_ps(k.c[0][2]);
  const __m256 c10 = _mm256_set1_ps(k.c[1][0]), c11 = _mm256_set1_ps(k.c[1][1]),
               c12 = _mm256_set1_ps(k.c[1][2]);
  const __m256 c20 = _mm256_set1_ps(k.c[2][0]), c21 = _mm256_set1_ps(k.c[2][1]),
               c22 = _mm256_set1_ps(k.c[2][2]);
  const __m256 lo = _mm256_set1_ps(k.lo), hi = _mm256_set1_ps(k.hi),
               th = _mm256_set1_ps(k.th), tv = _mm256_set1_ps(k.tv),
               cy = _mm256_set1_ps(k.cy), cz = _mm256_set1_ps(k.cz);
  const __m256 sign = _mm256_set1_ps(-0.0f);
  for (size_t w = 0; w < num_words; ++w) {
    uint64_t bits = 0;
    for (size_t j = 0; j < 8; ++j) {
      const size_t i = w * 64 + j * 8;
      const __m256 dx = _mm256_sub_ps(_mm256_loadu_ps(px + i), ox);
      const __m256 dy = _mm256_sub_ps(_mm256_loadu_ps(py + i), oy);
      const __m256 dz = _mm256_sub_ps(_mm256_loadu_ps(pz + i), oz);
      const __m256 x =
          _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(c00, dx), _mm256_mul_ps(c01, dy)),
                        _mm256_mul_ps(c02, dz));
      const __m256 y =
          _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(c10, dx), _mm256_mul_ps(c11, dy)),
                        _mm256_mul_ps(c12, dz));
      const __m256 z =
          _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(c20, dx), _mm256_mul_ps(c21, dy)),
                        _mm256_mul_ps(c22, dz));
      const __m256 fy = _mm256_sub_ps(_mm256_mul_ps(th, x), _mm256_andnot_ps(sign, y));
      const __m256 fz = _mm256_sub_ps(_mm256_mul_ps(tv, x), _mm256_andnot_ps(sign, z));
      const __m256 m = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(x, lo, _CMP_GE_OQ),
                                                   _mm256_cmp_ps(x, hi, _CMP_LE_OQ)),
                                     _mm256_and_ps(_mm256_cmp_ps(fy, cy, _CMP_GE_OQ),
                                                   _mm256_cmp_ps(fz, cz, _CMP_GE_OQ)));
      bits |= static_cast<uint64_t>(static_cast<uint32_t>(_mm256_movemask_ps(m)))
              << (j * 8);
    }
    words[w] = bits;
  }
}

__attribute__((target("avx512f"))) void MaskAvx512(const FovCoeffs& k, const float* px,
                                                   const float* py, const float* pz,
                                                   size_t num_words, uint64_t* words) {
  const __m512 ox = _mm512_set1_ps(k.ox), oy = _mm512_set1_ps(k.oy),
               oz = _mm512_set1_ps(k.oz);
  const __m512 c00 = _mm512_set1_ps(k.c[0][0]), c01 = _mm512_set1_ps(k.c[0][1]),
               c02 = _mm512_set1_ps(k.c[0][2]);
  const __m512 c10 = _mm512_set1_ps(k.c[1][0]), c11 = _mm512_set1_ps(k.c[1][1]),
               c12 = _mm512_set1_ps(k.c[1][2]);
  const __m512 c20 = _mm512_set1_ps(k.c[2][0]), c21 = _mm512_set1_ps(k.c[2][1]),
               c22 = _mm512_set1_ps(k.c[2][2]);
  const __m512 lo = _mm512_set1_ps(k.lo), hi = _mm512_set1_ps(k.hi),
               th = _mm512_set1_ps(k.th), tv = _mm512_set1_ps(k.tv),
               cy = _mm512_set1_ps(k.cy), cz = _mm512_set1_ps(k.cz);
  for (size_t w = 0; w < num_words; ++w) {
    uint64_t bits = 0;
    for (size_t j = 0; j < 4; ++j) {
      const size_t i = w * 64 + j * 16;
      const __m512 dx = _mm512_sub_ps(_mm512_loadu_ps(px + i), ox);
      const __m512 dy = _mm512_sub_ps(_mm512_loadu_ps(py + i), oy);
      const __m512 dz = _mm512_sub_ps(_mm512_loadu_ps(pz + i), oz);
      const __m512 x =
          _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(c00, dx), _mm512_mul_ps(c01, dy)),
                        _mm512_mul_ps(c02, dz));
      const __m512 y =
          _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(c10, dx), _mm512_mul_ps(c11, dy)),
                        _mm512_mul_ps(c12, dz));
      const __m512 z =
          _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(c20, dx), _mm512_mul_ps(c21, dy)),
                        _mm512_mul_ps(c22, dz));
      const __m512 fy = _mm512_sub_ps(_mm512_mul_ps(th, x), _mm512_abs_ps(y));
      const __m512 fz = _mm512_sub_ps(_mm512_mul_ps(tv, x), _mm512_abs_ps(z));
      __mmask16 m = _mm512_cmp_ps_mask(x, lo, _CMP_GE_OQ);
      m = _mm512_mask_cmp_ps_mask(m, x, hi, _CMP_LE_OQ);
      m = _mm512_mask_cmp_ps_mask(m, fy, cy, _CMP_GE_OQ);
      m = _mm512_mask_cmp_ps_mask(m, fz, cz, _CMP_GE_OQ);
      bits |= static_cast<uint64_t>(m) << (j * 16);
    }
    words[w] = bits;
  }
}

#endif  // VANTAGE_X86

}  // namespace

void FovMaskWords(FovKernel kernel, const FovCoeffs& k, const float* x, const float* y,
                  const float* z, size_t num_words, uint64_t* words) {
  switch (kernel) {
#ifdef VANTAGE_X86
    case FovKernel::kSse2:
      return MaskSse2(k, x, y, z, num_words, words);
    case FovKernel::kAvx2:
      return MaskAvx2(k, x, y, z, num_words, words);
    case FovKernel::kAvx512:
      return MaskAvx512(k, x, y, z, num_words, words);
#endif
    default:
      return MaskScalar(k, x, y, z, num_words, words);
  }
}

}  // namespace detail
}  // namespace vantage::coverage
