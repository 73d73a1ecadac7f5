#pragma once
// Region-of-interest sampling: the scene's RoiSpec as a grid of points in the
// world frame (m), stored structure-of-arrays in float for the SIMD FOV test.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "vantage/geometry/scene.hpp"

namespace vantage::coverage {

// x, y, z are padded to a multiple of kRoiPadding (64 = one bitset word, a
// multiple of every SIMD width) with quiet NaN: every comparison with NaN is
// false, so no camera sees a padding point; engines also clear bits >= size().
inline constexpr size_t kRoiPadding = 64;

// Grid indices are floor(extent / step + kGridIndexEpsilon): 0.7..2.5 m at
// 0.1 m gives 19 levels although (2.5 - 0.7) / 0.1 = 17.999999999999996.
inline constexpr double kGridIndexEpsilon = 1e-6;

// Shape-membership tolerance in units of step: grid points within
// kShapeTolerance * step of a boundary count as on it (boundaries included for
// ROI shapes; exclusions and room solids are closed, so their surface points are
// removed).
inline constexpr double kShapeTolerance = 1e-6;

struct RoiSamples {
  std::vector<float> x, y, z;  // world frame, m; padded (see kRoiPadding)
  size_t count = 0;            // real points; x.size() is the padded size
  double step_m = 0.0;         // grid step; 0 when not a grid (MakeSamples)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // grid index (0,0,0), world
  // Grid index per real point (point = origin + ijk * step, up to float
  // rounding); empty when not a grid. Point order: z-major, then y, then x
  // (x fastest), i.e. sorted by (k, j, i).
  std::vector<Eigen::Vector3i> ijk;

  size_t size() const { return count; }
  size_t padded_size() const { return x.size(); }
  bool is_grid() const { return !ijk.empty(); }
  // World coordinates of point i (the stored floats widened), i < size().
  Eigen::Vector3d point(size_t i) const {
    return {static_cast<double>(x[i]), static_cast<double>(y[i]),
            static_cast<double>(z[i])};
  }
};

// Grid points of scene.roi: lattice points (roi.origin_mode, scene.hpp) in the
// shapes' bounding box and inside (boundary included) any box, polygon (xy, z in
// [z_min, z_max]) or from_room region, minus points inside exclusions and room
// solids (boxes and prisms of scene.room, closed: as Room::InsideSolid, with the
// kShapeTolerance rule). With roi.points: those points (not a grid), same removal.
// With roi.octomap_file: the free (or occupied, per roi.octomap_cells) leaf cells
// of the OctoMap .bt/.ot file, expanded to the tree resolution, as cell centres;
// step_m = resolution, origin = the smallest cell centre. If boxes/polygons are
// given too they clip the cells (a centre must lie in one of them). Exclusions
// and room solids are removed as above.
// Throws vantage::InputError(scene.source_path, 0, "roi", ...) when the result
// is empty, the step is not positive, the grid is absurdly large (> 1e8
// points) or the OctoMap file cannot be read.
RoiSamples SampleRoi(const geometry::Scene& scene);

// Arbitrary points (tests, face mode, callers' own samples); not a grid.
RoiSamples MakeSamples(const std::vector<Eigen::Vector3d>& points_world);

}  // namespace vantage::coverage
