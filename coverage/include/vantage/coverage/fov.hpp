#pragma once
// The FOV test shared by the scalar reference and the SIMD kernels, and its
// boundary rule.
//
// Boundary rule: a point is inside only if it is inside every plane of the FOV
// by at least kFovInwardTolerance, measured on the plane functions
//   x - x_min >= eps,  x_max - x >= eps,
//   (tan_half_h * x - margin_y) - |y| >= eps,  (tan_half_v * x - margin_z) - |z| >= eps
// (p = p_camera, m). Points exactly on a plane (the seed-lab grid has many) are
// therefore outside, and robustly so: the float error of p_camera (~1e-6 m for
// rooms up to ~20 m) is far below eps, so neither FMA contraction, the ISA nor
// the thread count can flip them.
//
// Float evaluation (FovCoeffs; identical operations, in this order, in the
// scalar reference and every SIMD kernel; the kernel TU is built with
// -ffp-contract=off, so they agree bit for bit on any ISA):
//   d = p_world - O                                  (float O)
//   x = (c00*dx + c01*dy) + c02*dz, same for y (c1*), z (c2*)   (c = R^T, float)
//   inside = x >= lo && x <= hi && (th*x - |y|) >= cy && (tv*x - |z|) >= cz
// with lo = x_min + eps, hi = x_max - eps, cy = margin_y + eps,
// cz = margin_z + eps, th/tv the tangents, each computed in double and rounded
// to float once per camera.

#include <string>
#include <vector>

#include "vantage/geometry/camera_model.hpp"
#include "vantage/geometry/pose.hpp"

namespace vantage::coverage {

inline constexpr double kFovInwardTolerance = 1e-5;  // m (on the plane functions)

// Which implementation of the FOV kernel to run. kAuto picks the widest the CPU
// supports (AVX-512F > AVX2 > SSE2 on x86-64; scalar elsewhere). All give
// identical bitsets.
enum class FovKernel { kAuto, kScalar, kSse2, kAvx2, kAvx512 };

const char* FovKernelName(FovKernel kernel);
// Kernels this build and CPU can run (always includes kScalar), kAuto excluded.
std::vector<FovKernel> AvailableFovKernels();
// What kAuto resolves to here.
FovKernel BestFovKernel();

// Per-camera float constants of the test above.
struct FovCoeffs {
  float ox, oy, oz;  // camera position, world
  float c[3][3];     // R^T (row r = camera axis r in world coordinates)
  float lo, hi, th, tv, cy, cz;
};

FovCoeffs MakeFovCoeffs(const geometry::FovLimits& fov,
                        const geometry::Pose& world_T_camera,
                        double inward_tolerance = kFovInwardTolerance);

// The scalar float reference (one point, world frame).
bool FovInsideFloat(const FovCoeffs& k, float x, float y, float z);

// Double-precision test of p_camera with the same rule (tolerance 0 gives
// FovLimits::Contains). For tests and for non-hot paths (face mode).
bool FovInsideExact(const geometry::FovLimits& fov, const Eigen::Vector3d& p_camera,
                    double inward_tolerance = kFovInwardTolerance);

}  // namespace vantage::coverage
