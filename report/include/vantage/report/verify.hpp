#pragma once
// As-built verification: compares measured camera poses (asbuilt.hpp) with the
// planned layout against the placement tolerances, says how to correct each
// camera that is off, and recomputes coverage with the as-built poses using the
// full and the reduced FOV. Units: metres and radians (world frame).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/volume.hpp"
#include "vantage/geometry/camera_model.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/layout/asbuilt.hpp"
#include "vantage/layout/layout.hpp"

namespace vantage::report {

struct VerifyOptions {
  // The tolerances to check against; default (nullopt): scene.camera.tolerances,
  // the ones the layout was planned for.
  std::optional<geometry::Tolerances> tolerances;
  bool occlusion = true;         // cast rays (and scene.requirements.occlusion)
  size_t max_regions = 20;       // uncovered regions listed in the report (>= 1)
  bool volume = false;           // also certify each point's cell (coverage/volume.hpp)
  std::string validate() const;  // empty = OK
};

enum class CameraVerdict {
  kPass,       // every error within its tolerance
  kAdjust,     // some error beyond its tolerance: see corrections
  kMissing,    // planned, not in the as-built file (left out of the coverage)
  kUnplanned,  // measured, not in the plan (counted in the coverage)
};
const char* ToString(CameraVerdict verdict);  // "PASS", "ADJUST", "MISSING", "UNPLANNED"

struct CameraCheck {
  std::string id;
  CameraVerdict verdict = CameraVerdict::kPass;
  std::string rail_id;     // the planned rail; empty for free cameras
  std::string surface_id;  // the planned surface; empty unless on one
  Eigen::Vector3d planned_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d built_position = Eigen::Vector3d::Zero();
  geometry::YawPitchRoll planned, built;
  // as-built minus planned. Mounting frame: x along the rail (direction of
  // increasing s; free cameras: the planned horizontal viewing direction),
  // y towards the room (the edge's inward normal; free cameras: left of x),
  // z up.
  Eigen::Vector3d error_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_mount = Eigen::Vector3d::Zero();
  double position_error_m = 0.0;  // |error_world|
  // Wrapped differences of yaw/pitch/roll (pose.hpp convention): yaw > 0 the
  // camera is turned further counter-clockwise (seen from above) than planned;
  // pitch > 0 it looks further down; roll > 0 it is rolled further about its
  // viewing axis (left side up).
  double yaw_error_rad = 0.0;
  double pitch_error_rad = 0.0;
  double roll_error_rad = 0.0;
  bool position_ok = true, yaw_ok = true, pitch_ok = true, roll_ok = true;
  // What to do, one instruction per line ("turn 1.8 deg right (clockwise seen
  // from above)"); empty for PASS.
  std::vector<std::string> corrections;
  size_t visible_full = 0;     // ROI points this camera sees as built, full FOV
  size_t visible_reduced = 0;  // same, reduced FOV
};

// A connected group (26-neighbourhood on the ROI grid) of points covered by
// fewer than k cameras.
struct UncoveredRegion {
  size_t points = 0;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // bounding box of the points, m
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

struct CoverageCheck {
  size_t points = 0;
  size_t uncovered = 0;  // points with n < k
  uint64_t sum_n = 0;
  int min_n = 0;
  double mean_n = 0.0;
  size_t regions_total = 0;              // all regions found
  std::vector<UncoveredRegion> regions;  // the largest first, at most max_regions
};

struct VerifyReport {
  geometry::Tolerances tolerances;  // what was checked against
  int k = 1;
  bool occlusion = false;            // whether occlusion was tested
  std::vector<CameraCheck> cameras;  // planned order, then the unplanned ones
  CoverageCheck full;                // as-built poses, full FOV
  CoverageCheck reduced;             // as-built poses, reduced FOV
  // VerifyOptions::volume: cells certified / uncertain / uncovered with the
  // as-built poses, full and reduced FOV.
  std::optional<coverage::VolumeCounts> volume_full, volume_reduced;
  // Planned cameras outside their rail's or surface's bounds (layout::OutOfBounds):
  // warnings, the verdicts and exit code do not depend on them.
  std::vector<std::string> out_of_bounds;

  // Every planned camera measured and PASS, none unplanned.
  bool all_pass() const;
  // The full-FOV coverage with the as-built poses leaves nothing below k (with
  // the volume checked: every cell certified with the full FOV).
  bool coverage_complete() const {
    if (volume_full) return volume_full->covered == volume_full->cells;
    return full.uncovered == 0;
  }
  // 0 when all_pass() and coverage_complete(), else 1.
  int exit_code() const { return all_pass() && coverage_complete() ? 0 : 1; }
};

// Compares and recomputes coverage (SampleRoi(scene); Embree occlusion when
// options.occlusion, scene.requirements.occlusion and the room is not empty).
// Preconditions: `layout` valid for `scene` (LoadLayout with the scene).
// Throws std::invalid_argument when options.validate() fails, InputError for
// an invalid ROI.
VerifyReport Verify(const geometry::Scene& scene, const layout::Layout& layout,
                    const layout::AsBuilt& as_built, const VerifyOptions& options = {});

// The deviations and corrections of one camera (no coverage); the part of
// Verify that tests and other callers can use on their own. `built` may be
// null (MISSING) as may `planned` (UNPLANNED), not both.
CameraCheck CheckCamera(const geometry::Scene& scene, const layout::PlacedCamera* planned,
                        const layout::AsBuiltCamera* built,
                        const geometry::Tolerances& tolerances);

// Human-readable report (plain text, one table and the corrections).
std::string FormatVerifyReport(const VerifyReport& report);
// Machine-readable report (JSON object, metres and degrees; see
// docs/asbuilt-format.md, "Report").
std::string VerifyReportToJson(const VerifyReport& report);

}  // namespace vantage::report
