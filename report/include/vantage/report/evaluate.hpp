#pragma once
// Coverage of a given layout in its scene (what `vantage check` reports), and the
// report as text or JSON.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/report.hpp"
#include "vantage/coverage/roi.hpp"
#include "vantage/coverage/volume.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/layout/layout.hpp"

namespace vantage::report {

struct EvaluateOptions {
  int k = 0;              // required coverage; 0 = scene.requirements.k
  bool occlusion = true;  // false: FOV only even when the scene asks for occlusion
  int threads = 0;        // TBB threads: 0 = all, 1 = serial
  // Also certify the volume: each point's cell (coverage/volume.hpp), and audit
  // the layout on the 2x finer grid and the half-cell-shifted grid.
  bool volume = false;
  std::string validate() const;  // empty = OK
};

// The volume figures of a layout (EvaluateOptions::volume).
struct VolumeEvaluation {
  coverage::VolumeCounts cells;    // covered / uncertain / uncovered cells
  std::vector<uint8_t> uncertain;  // per ROI point: 1 = its cell is uncertain
  // The sample rule on the grid of half the step (same origin; empty for an
  // OctoMap ROI) and on its points with odd indices in x, y and z: the cell
  // corners, i.e. the grid shifted by half a cell. Points with n < k.
  size_t fine_points = 0;
  size_t fine_uncovered = 0;
  size_t shifted_points = 0;
  size_t shifted_uncovered = 0;
};

struct Evaluation {
  coverage::RoiSamples roi;         // the points the report counts, in its order
  coverage::CoverageReport report;  // n per point, k-coverage, per-camera share
  bool occlusion_used = false;      // rays were cast (option, scene and room agree)
  size_t occluder_triangles = 0;    // triangles of the room mesh when used
  std::optional<VolumeEvaluation> volume;  // when EvaluateOptions::volume
  // Cameras outside their rail's or surface's bounds (layout::OutOfBounds):
  // reported as warnings; the bounds are the planners' search space, not a
  // coverage requirement, so they do not change complete().
  std::vector<std::string> out_of_bounds;
  bool all_k_covered() const { return report.k_covered == report.points; }
  // Every cell certified (volume evaluated), else all_k_covered().
  bool complete() const {
    return volume ? volume->cells.covered == volume->cells.cells : all_k_covered();
  }
};

// Reduced FOV of scene.camera, ROI = coverage::SampleRoi(scene), occlusion by
// Embree over scene.room.Triangulate() when options.occlusion and
// scene.requirements.occlusion and the room is not empty. Deterministic. With
// options.volume also the cell certificate (coverage::MakeVolumeEngine) and the
// finer-grid audit; throws InputError when the ROI is not a grid.
// Throws vantage::InputError (bad ROI) or std::invalid_argument
// (options.validate()).
Evaluation EvaluateLayout(const geometry::Scene& scene, const layout::Layout& layout,
                          const EvaluateOptions& options = {});

// Where a report came from, for its header.
struct ReportSource {
  std::string scene_path;
  std::string layout_path;
};

// A human-readable table: totals, then one row per camera (id, rail, visible
// points, share), then a one-line verdict. Ends with a newline.
std::string FormatReportText(const Evaluation& evaluation, const layout::Layout& layout,
                             const ReportSource& source);

// The same numbers as a JSON document (keys in docs/layout-format.md, "Coverage
// report"), ending with a newline.
std::string FormatReportJson(const Evaluation& evaluation, const layout::Layout& layout,
                             const ReportSource& source);

}  // namespace vantage::report
