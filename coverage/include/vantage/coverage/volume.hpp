#pragma once
// Coverage of the ROI volume, not only its sample points: a cell (the cube of
// side step around a grid sample) is certified by a camera when every point of
// it that lies outside the room's solids and the ROI exclusions is inside the
// camera's FOV and unoccluded. The rule, decided once (proof: docs/coverage.md,
// "Volume coverage"):
//
//  FOV: the cell's centre passes the ordinary float FOV test (fov.hpp) of the FOV
//   eroded by the ball of radius rho = sqrt(3) * step / 2 + kCellSlack around it
//   (ErodeFov): every plane of the FOV moved inwards by rho. The ball holds the
//   cube, and kCellSlack (1e-4 m) is far above the float error of the test
//   (~1e-6 m), so every point of the cell is inside the FOV by at least
//   kFovInwardTolerance, exactly.
//  Occlusion: with O the camera position rounded to float (as the ray test
//   uses it) and eps = kSegmentEpsilon, the point p is occluded when the segment
//   O -> p trimmed to t in [eps, 1 - eps] meets a triangle, i.e. when p lies in
//   the shadow Sh(T) = {O + s (x - O) : x in T, s in [1 / (1 - eps), 1 / eps]} of
//   some triangle T. Sh(T) is a convex polytope with 6 vertices (known faces and
//   edges), the cell an axis-aligned box: the cell is unoccluded when a
//   separating axis (25 candidates: the box's 3 normals, Sh's 5 face normals, and
//   the 3 x 6 edge cross products) proves every shadow disjoint from it. Two
//   exact reductions keep cells next to solids certifiable:
//   - Convex solids (room boxes, convex prisms): only faces with O on their inner
//     side (or plane) need a test, with their shadow from s = 1: a segment that
//     ends outside the solid leaves it through such a face.
//   - Axis-aligned removed boxes (exclusions, unrotated room boxes; their points
//     are not in the ROI): the cell minus them is split into disjoint boxes and
//     each must be unoccluded; the part inside them needs nothing.
//  Mesh triangles and non-convex prisms count in full (every triangle).
//
// The certified sets come from an ordinary CoverageEngine whose FOV is the eroded
// one and whose RayCaster answers "may some point of the cell around this target
// be occluded" (CellRayCaster), so every consumer of an engine (check, verify,
// every planner) works on cells unchanged.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/ray_caster.hpp"
#include "vantage/coverage/roi.hpp"
#include "vantage/geometry/camera_model.hpp"
#include "vantage/geometry/room.hpp"
#include "vantage/geometry/scene.hpp"

namespace vantage::coverage {

inline constexpr double kCellSlack = 1e-4;  // m, added to the cell's ball radius

// sqrt(3) * step_m / 2 + kCellSlack: the ball around a cell's centre that holds it.
double CellBallRadius(double step_m);

// The FOV eroded by a ball of radius radius_m: x_min + r, x_max - r, and the side
// planes |y| <= tan_h x - margin_y moved in by r (margin_y + r sqrt(1 + tan_h^2),
// same for z). A point whose ball lies inside `fov` is exactly a point inside the
// result. The result may be empty (validate() fails) when r is too large.
geometry::FovLimits ErodeFov(const geometry::FovLimits& fov, double radius_m);

// The room's triangles as the cell occlusion test needs them (world frame, m).
struct CellOccluders {
  struct Triangle {
    Eigen::Vector3d a, b, c;
  };
  struct ConvexSolid {
    std::vector<Triangle> faces;
    std::vector<Eigen::Vector3d> outward;  // per face, unit outward normal
  };
  std::vector<Triangle> general;    // every triangle counts (meshes, other prisms)
  std::vector<ConvexSolid> convex;  // room boxes and convex prisms
  std::vector<Eigen::AlignedBox3d> removed;  // closed boxes outside the ROI
  size_t num_triangles() const;
};

// Boxes -> convex solids (and removed when unrotated), prisms -> convex solids
// when their polygon is convex else general triangles, meshes -> general;
// `exclusions` (the ROI's) -> removed when unrotated.
CellOccluders MakeCellOccluders(const geometry::Room& room,
                                const std::vector<geometry::Box>& exclusions = {});

// The reference of the rule above for one cell: true when some point of the
// axis-aligned cell of half side half_m around centre_world (outside the removed
// boxes) may be occluded from origin_world. Double precision.
bool CellMayBeOccluded(const CellOccluders& occluders,
                       const Eigen::Vector3d& origin_world,
                       const Eigen::Vector3d& centre_world, double half_m);

// The cells of a grid as RayCaster targets: occluded[i] = CellMayBeOccluded(
// occluders, origin, target i, half_m). Triangles are culled per call to those
// whose shadow reaches the targets' bounding box. const => thread-safe.
class CellRayCaster : public RayCaster {
 public:
  CellRayCaster(std::shared_ptr<const CellOccluders> occluders, double half_m);
  void Occluded(const Eigen::Vector3f& origin, const float* tx, const float* ty,
                const float* tz, size_t n, uint8_t* occluded) const override;
  size_t num_triangles() const override;

 private:
  std::shared_ptr<const CellOccluders> occluders_;
  double half_m_;
};

// An engine whose Visible(pose) is the set of cells the pose certifies: ROI
// `roi` (a grid: step_m > 0), FOV ErodeFov(fov, CellBallRadius(roi.step_m)),
// occluder a CellRayCaster over `occluders` (null or options.occlusion false:
// FOV only). Throws vantage::InputError(source, 0, "roi.step", ...) when the ROI
// is not a grid or the eroded FOV is empty.
CoverageEngine MakeCellEngine(const RoiSamples& roi, const geometry::FovLimits& fov,
                              std::shared_ptr<const CellOccluders> occluders,
                              const CoverageOptions& options = {},
                              const std::string& source = "");

// MakeEngine's volume counterpart: SampleRoi(scene), scene.camera.ReducedFov(),
// MakeCellOccluders(scene.room, scene.roi.exclusions) when options.occlusion,
// scene.requirements.occlusion and the room is not empty.
CoverageEngine MakeVolumeEngine(const geometry::Scene& scene,
                                const CoverageOptions& options = {});

// Volume figures of a layout: per cell, covered (certified by >= k cameras),
// uncertain (centre sample k-covered, cell not certified), uncovered (centre
// sample not k-covered).
struct VolumeCounts {
  size_t cells = 0;
  size_t covered = 0;
  size_t uncertain = 0;
  size_t uncovered = 0;
};
// sample_sets / cell_sets: per camera, from the sample engine and the cell engine
// over the same ROI. uncertain (optional) receives the uncertain cells.
VolumeCounts CountVolume(const std::vector<Bitset>& sample_sets,
                         const std::vector<Bitset>& cell_sets, size_t cells, int k,
                         Bitset* uncertain = nullptr);

}  // namespace vantage::coverage
